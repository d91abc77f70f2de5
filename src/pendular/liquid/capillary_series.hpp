#pragma once
// The series and the libm fallback of Rabinovich's filling term (liquid/liquid_laws.inc reads
// them in every lane set).
#include <array>
#include <cmath>

namespace pendular {

/// Filling angles up to which rabinovich_capillary_force_apart takes their sine and cosine from
/// the series below (pi/4); larger ones (bridges of V > ~0.3 R^3) from libm. The law compares
/// the angle's square with the square of the limit.
inline constexpr double series_angle_limit = 0.78539816339744830962;
inline constexpr double series_angle_limit_squared = series_angle_limit * series_angle_limit;

/// Taylor coefficients of sin(x)/x and cos(x) in powers of x^2, to x^16 and x^18: for
/// |x| <= pi/4 the first term left out is below 1e-19.
inline constexpr std::array<double, 9> sine_series = {1.0,
                                                      -1.0 / 6.0,
                                                      1.0 / 120.0,
                                                      -1.0 / 5040.0,
                                                      1.0 / 362880.0,
                                                      -1.0 / 39916800.0,
                                                      1.0 / 6227020800.0,
                                                      -1.0 / 1307674368000.0,
                                                      1.0 / 355687428096000.0};
inline constexpr std::array<double, 10> cosine_series = {1.0,
                                                         -1.0 / 2.0,
                                                         1.0 / 24.0,
                                                         -1.0 / 720.0,
                                                         1.0 / 40320.0,
                                                         -1.0 / 3628800.0,
                                                         1.0 / 479001600.0,
                                                         -1.0 / 87178291200.0,
                                                         1.0 / 20922789888000.0,
                                                         -1.0 / 6402373705728000.0};

/// Rabinovich's sin(alpha) sin(alpha + theta) = sin alpha (sin alpha cos theta + cos alpha sin
/// theta) from libm, for filling angles beyond the series (alpha^2 = `alpha_squared`).
inline double rabinovich_filling_term_libm(double alpha_squared, double cos_theta,
                                           double sin_theta) noexcept {
  const double alpha = std::sqrt(alpha_squared);
  const double sine = std::sin(alpha);
  return sine * (sine * cos_theta + std::cos(alpha) * sin_theta);
}

}  // namespace pendular
