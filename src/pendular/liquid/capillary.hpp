#pragma once
// Capillary bridge forces and the rupture distance (docs/physics.md §3.1, §3.2; the laws and
// their sources: docs/capillary-laws.md). Forces are returned repulsive-positive, so attraction
// is negative; every law is finite and continuous at gap 0 and holds its gap-0 value in overlap
// unless its source defines the overlap branch (Rabinovich).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string_view>

#include "pendular/core/constants.hpp"
#include "pendular/liquid/capillary_series.hpp"
#include "pendular/liquid/liquid_laws.hpp"

namespace pendular {

/// Lian et al.: d_rup = (1 + theta/2) V_b^(1/3).
inline double lian_rupture_distance(double bridge_volume, double contact_angle) noexcept {
  return (1.0 + 0.5 * contact_angle) * std::cbrt(bridge_volume);
}

/// Soulie et al. (LIGGGHTS easo): -pi gamma sqrt(r_i r_j) [exp(A h/R2 + B) + C], h := 0 in overlap.
inline double soulie_capillary_force(double gap, double r_i, double r_j, double bridge_volume,
                                     double surface_tension, double contact_angle) noexcept {
  const double r2 = std::max(r_i, r_j);
  const double v_star = bridge_volume / (r2 * r2 * r2);
  const double log_v = std::log(v_star);
  const double a = -1.1 * std::exp(-0.53 * log_v);  // v*^-0.53, sharing the logarithm
  const double b = (-0.148 * log_v - 0.96) * contact_angle * contact_angle - 0.0082 * log_v + 0.48;
  const double c = 0.0018 * log_v + 0.078;
  const double h = std::max(gap, 0.0);
  return -pi * surface_tension * std::sqrt(r_i * r_j) * (std::exp(a * h / r2 + b) + c);
}

/// sin(x)/x and cos(x) from x^2 = `y`.
inline double series_sine_over_angle(double y) noexcept {
  return scalar_lanes::estrin_series(sine_series, y);
}
inline double series_cosine(double y) noexcept {
  return scalar_lanes::estrin_series(cosine_series, y);
}

struct SinCos {
  double sin = 0.0;
  double cos = 1.0;
};

/// sin x and cos x for 0 <= x <= series_angle_limit, within two ulp of libm (tested).
inline SinCos series_sin_cos(double x) noexcept {
  const double x2 = x * x;
  return {x * series_sine_over_angle(x2), series_cosine(x2)};
}

/// Rabinovich et al. (LIGGGHTS washino), liquid/liquid_laws.inc. Solids apart: -2 pi r_eff
/// gamma [cos theta / (1 + h/(2 d_sp)) + sin alpha sin(alpha + theta)]; in overlap -2 pi r_eff
/// gamma cos theta [1 - h sqrt(pi r_eff / (2 V_b))] with h < 0.
/// The solids-apart branch (gap > 0) with cos theta and sin theta given: the pair loop's models
/// compute them once.
inline double rabinovich_capillary_force_apart(double gap, double effective_radius,
                                               double bridge_volume, double surface_tension,
                                               double cos_theta, double sin_theta) noexcept {
  return scalar_lanes::rabinovich_capillary_apart(
      gap, effective_radius, bridge_volume,
      scalar_lanes::rabinovich_scale(effective_radius, surface_tension),
      scalar_lanes::ContactAngleLanes{cos_theta, sin_theta, cos_theta, sin_theta}, 1);
}

inline double rabinovich_capillary_force(double gap, double effective_radius, double bridge_volume,
                                         double surface_tension, double contact_angle) noexcept {
  if (gap <= 0.0) {
    return scalar_lanes::rabinovich_capillary_in_overlap(
        scalar_lanes::rabinovich_scale(effective_radius, surface_tension), std::cos(contact_angle),
        gap, std::sqrt(pi * effective_radius / (2.0 * bridge_volume)));
  }
  return rabinovich_capillary_force_apart(gap, effective_radius, bridge_volume, surface_tension,
                                          std::cos(contact_angle), std::sin(contact_angle));
}

inline constexpr double willett_min_half_separation = 1e-4;
inline constexpr double willett_min_volume = 1e-5;  ///< V/R^3 at which the f_k are held

/// Willett et al. (2000), closed-form fit for equal spheres with the Derjaguin radius
/// R = 2 r_eff: F = -2 pi R gamma exp(f1 - f2 exp(f3 ln S+ + f4 ln^2 S+)), S+ = (h/2) sqrt(R/V),
/// f_k polynomials in ln(V/R^3) and theta. Below V/R^3 = willett_min_volume the f_k keep their
/// values there: the fit leaves its range (f4 turns positive near 2e-7 and the contact force
/// vanishes), while the small-bridge limit is 2 pi R gamma cos theta, which the fit reaches at
/// 1e-5; S+ still scales with the true volume. S+ is floored at willett_min_half_separation, the
/// gap-0 and overlap value: within 1e-6 of the limit exp(f1) for theta <= 0.9 rad and
/// V/R^3 <= 0.1.
inline double willett_capillary_force(double gap, double effective_radius, double bridge_volume,
                                      double surface_tension, double contact_angle) noexcept {
  const double r = 2.0 * effective_radius;
  const double lv = std::log(std::max(bridge_volume / (r * r * r), willett_min_volume));
  const double t = contact_angle;
  const double t2 = t * t;
  // Coefficient of (ln V*)^k: a + b theta + c theta^2 (Willett et al. 2000, appendix).
  const auto poly = [&](const auto& rows) {
    double sum = 0.0;
    double power = 1.0;
    for (const std::array<double, 3>& row : rows) {
      sum += (row[0] + row[1] * t + row[2] * t2) * power;
      power *= lv;
    }
    return sum;
  };
  using Row = std::array<double, 3>;
  const double f1 =
      poly(std::array{Row{-0.44507, 0.050832, -1.1466}, Row{-0.1119, -0.000411, -0.1490},
                      Row{-0.012101, -0.0036456, -0.01255}, Row{-0.0005, -0.0003505, -0.00029076}});
  const double f2 = poly(std::array{Row{1.9222, -0.57473, -1.2918}, Row{-0.0668, -0.1201, -0.22574},
                                    Row{-0.0013375, -0.0068988, -0.01137}});
  const double f3 =
      poly(std::array{Row{1.268, -0.01396, -0.23566}, Row{0.198, 0.092, -0.06418},
                      Row{0.02232, 0.02238, -0.009853}, Row{0.0008585, 0.001318, -0.00053}});
  const double f4 =
      poly(std::array{Row{-0.010703, 0.073776, -0.34742}, Row{0.03345, 0.04543, -0.09056},
                      Row{0.0018574, 0.004456, -0.006257}});
  const double half_separation = 0.5 * gap * std::sqrt(r / bridge_volume);
  const double ls = std::log(std::max(half_separation, willett_min_half_separation));
  const double log_force = f1 - f2 * std::exp(f3 * ls + f4 * ls * ls);
  return -2.0 * pi * r * surface_tension * std::exp(log_force);
}

/// Lian-Seville closed form (Derjaguin radius R = 2 r_eff): -2 pi R gamma cos theta
/// [1 - 1/sqrt(1 + 2V/(pi R h^2))]; gap <= 0 gives the contact value -2 pi R gamma cos theta.
inline double lian_seville_capillary_force(double gap, double effective_radius,
                                           double bridge_volume, double surface_tension,
                                           double contact_angle) noexcept {
  const double r = 2.0 * effective_radius;
  const double contact = -2.0 * pi * r * surface_tension * std::cos(contact_angle);
  if (gap <= 0.0) return contact;
  // With u = h sqrt(pi R/(2V)): 1 - 1/sqrt(1 + 1/u^2) = 1/(w (w + u)), w = sqrt(1 + u^2); no
  // overflow as h -> 0 and no cancellation at large gaps.
  const double u = gap * std::sqrt(pi * r / (2.0 * bridge_volume));
  const double w = std::sqrt(1.0 + u * u);
  return contact / (w * (w + u));
}

}  // namespace pendular
