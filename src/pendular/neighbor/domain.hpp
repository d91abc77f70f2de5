#pragma once
// The simulation box: its extent, which axes wrap around (periodic boundaries), and the image
// shifts a pair across a periodic face needs.
#include <array>
#include <cmath>
#include <cstddef>

#include "pendular/core/vec3.hpp"

namespace pendular {

struct Domain {
  Vec3 lo;                         ///< m, lower corner
  Vec3 hi;                         ///< m, upper corner
  std::array<bool, 3> periodic{};  ///< x, y, z wrap around
  [[nodiscard]] Vec3 length() const noexcept { return hi - lo; }
};

/// Component `axis` (0, 1, 2) of a vector.
inline double& component(Vec3& v, int axis) noexcept {
  return axis == 0 ? v.x : (axis == 1 ? v.y : v.z);
}
inline double component(const Vec3& v, int axis) noexcept {
  return axis == 0 ? v.x : (axis == 1 ? v.y : v.z);
}

/// Moves x into [lo, hi) along every periodic axis.
inline void wrap_into_domain(Vec3& x, const Domain& d) noexcept {
  for (int a = 0; a < 3; ++a) {
    if (!d.periodic[static_cast<std::size_t>(a)]) continue;
    const double lo = component(d.lo, a);
    const double length = component(d.hi, a) - lo;
    double& c = component(x, a);
    c -= length * std::floor((c - lo) / length);
    if (c >= lo + length) c = lo;  // floor round-off can land exactly on hi
  }
}

}  // namespace pendular
