#pragma once
// Each particle's film thickness, kept between force evaluations. A film changes only when a
// bridge forms or ruptures, so most steps of a wet bed take no cube root; the film parts (the
// Davis lubrication, the gap rebounds, an easo bridge forming where the films touch) otherwise
// took two per candidate pair and one per particle and wall in every step.
#include <algorithm>
#include <cstddef>
#include <cstring>
#include <span>
#include <vector>

#include "pendular/liquid/film.hpp"

namespace pendular {

class FilmThicknessTable {
 public:
  /// Recomputes the thickness of every particle whose radius or film differs from the last
  /// refresh (a new order after a list rebuild differs too), and the largest thickness.
  void refresh(std::span<const double> radius, std::span<const double> film) {
    const std::size_t n = radius.size();
    if (radius_.size() != n) {
      radius_.assign(n, -1.0);  // no radius: every entry is recomputed
      film_.assign(n, 0.0);
      thickness_.assign(n, 0.0);
    }
    // Most steps nothing changed: the library's vectorised comparison of the bits says so.
    if (std::memcmp(film_.data(), film.data(), n * sizeof(double)) == 0 &&
        std::memcmp(radius_.data(), radius.data(), n * sizeof(double)) == 0) {
      return;
    }
    double largest = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      if (radius_[k] != radius[k] || film_[k] != film[k]) {
        radius_[k] = radius[k];
        film_[k] = film[k];
        thickness_[k] = film_thickness_of(radius[k], film[k]);
      }
      largest = std::max(largest, thickness_[k]);
    }
    largest_ = largest;
  }

  [[nodiscard]] KnownFilmThickness operator[](std::size_t k) const noexcept {
    return {radius_[k], film_[k], thickness_[k]};
  }
  [[nodiscard]] std::size_t size() const noexcept { return radius_.size(); }
  /// Largest film thickness at the last refresh (m); 0 for no film.
  [[nodiscard]] double largest() const noexcept { return largest_; }

 private:
  std::vector<double> radius_;  // SoA: the pass over unchanged entries vectorises
  std::vector<double> film_;
  std::vector<double> thickness_;
  double largest_ = 0.0;
};

}  // namespace pendular
