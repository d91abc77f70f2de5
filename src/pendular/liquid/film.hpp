#pragma once
// Uniform liquid films on spheres (docs/physics.md §1): LC = (1 + d/r)^3 - 1.
#include <cmath>
#include <limits>

#include "pendular/core/constants.hpp"

namespace pendular {

/// Film thickness d = r[(1 + LC)^(1/3) - 1] of liquid content LC (volume fraction of the solid).
inline double film_thickness_from_liquid_content(double radius, double liquid_content) noexcept {
  return radius * (std::cbrt(1.0 + liquid_content) - 1.0);
}

/// Film thickness of a sphere of radius r holding `film_volume` of liquid.
inline double film_thickness_of(double radius, double film_volume) noexcept {
  return film_thickness_from_liquid_content(radius, film_volume / sphere_volume(radius));
}

/// A film's thickness known for one film volume: the many-particle engine keeps each particle's
/// (liquid/film_thickness_table.hpp), and the laws reuse it instead of a cube root per use. It
/// holds only for that radius and while the film still holds that volume (a bridge forming in
/// the same evaluation changes it), so the result is always film_thickness_of's.
struct KnownFilmThickness {
  double radius = std::numeric_limits<double>::quiet_NaN();  ///< m; NaN: none known
  double film = 0.0;                                         ///< m^3
  double thickness = 0.0;                                    ///< m

  [[nodiscard]] double of(double radius_now, double film_now) const noexcept {
    return film_now == film && radius_now == radius ? thickness
                                                    : film_thickness_of(radius_now, film_now);
  }
};

/// LC = (1 + d/r)^3 - 1.
inline double liquid_content_from_film(double radius, double film_thickness) noexcept {
  const double s = 1.0 + film_thickness / radius;
  return s * s * s - 1.0;
}

/// Liquid volume of a film of thickness d on a sphere of radius r: LC (4/3) pi r^3.
inline double film_volume(double radius, double film_thickness) noexcept {
  return liquid_content_from_film(radius, film_thickness) * sphere_volume(radius);
}

}  // namespace pendular
