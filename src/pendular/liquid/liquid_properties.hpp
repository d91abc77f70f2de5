#pragma once
// The interstitial liquid, one per simulation (SI; the contact angle in radians).
namespace pendular {

struct LiquidProperties {
  double viscosity = 3.0;          ///< mu, Pa s
  double surface_tension = 0.021;  ///< gamma, N/m
  double contact_angle = 0.0;      ///< theta, rad (pair value: both particles share it)
};

}  // namespace pendular
