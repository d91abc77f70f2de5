#pragma once
#include <numbers>

namespace pendular {

inline constexpr double pi = std::numbers::pi;

/// Volume of a sphere of radius r (m^3).
constexpr double sphere_volume(double r) noexcept {
  return 4.0 / 3.0 * pi * r * r * r;
}

}  // namespace pendular
