// The four capillary laws of easo/washino (docs/capillary-laws.md) against the limits of their
// sources, and their selection through `model.capillary_law`.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "pendular/core/error.hpp"
#include "pendular/experiments/collision.hpp"
#include "pendular/liquid/capillary.hpp"
#include "pendular/liquid/nase_models.hpp"
#include "pendular/liquid/parts/capillary_mikami.hpp"
#include "pendular/setup/model_setup.hpp"
#include "test_support.hpp"

namespace pendular {
namespace {

constexpr double gamma_liquid = 0.021;  // N/m
constexpr double radius = 1e-3;         // equal spheres: r_eff = radius/2, Derjaguin R = radius

/// Bridge volume of a given V* = V/R^3.
double volume_of(double v_star) {
  return v_star * radius * radius * radius;
}

/// Willett's S+ = (h/2) sqrt(R/V) back to a gap.
double gap_of(double half_separation, double volume) {
  return 2.0 * half_separation * std::sqrt(volume / radius);
}

double willett_star(double gap, double volume, double theta) {
  return -willett_capillary_force(gap, radius / 2.0, volume, gamma_liquid, theta) /
         (2.0 * pi * radius * gamma_liquid);
}

TEST(CapillaryLaws, SeriesSineAndCosineAreWithinTwoUlpOfLibm) {
  // Rabinovich's filling angle takes them up to pi/4 (wider angles take libm's own, so the force
  // jumps by at most two ulp of the sine and cosine where the series hands over).
  const auto ulps = [](double value, double reference) {
    return std::abs(value - reference) / (std::nextafter(reference, 2.0) - reference);
  };
  double worst_sin = 0.0;
  double worst_cos = 0.0;
  for (int k = 1; k <= 100000; ++k) {
    const double x = series_angle_limit * k / 100000.0;
    const SinCos s = series_sin_cos(x);
    worst_sin = std::max(worst_sin, ulps(s.sin, std::sin(x)));
    worst_cos = std::max(worst_cos, ulps(s.cos, std::cos(x)));
  }
  EXPECT_LE(worst_sin, 2.0);
  EXPECT_LE(worst_cos, 2.0);
  EXPECT_EQ(series_sin_cos(0.0).sin, 0.0);
  EXPECT_EQ(series_sin_cos(0.0).cos, 1.0);
}

TEST(CapillaryLaws, LianSevilleContactValueIsDerjaguin) {
  for (double theta : {0.0, 0.3, 0.7}) {
    const double contact = -2.0 * pi * radius * gamma_liquid * std::cos(theta);
    for (double gap : {0.0, -1e-6}) {
      EXPECT_DOUBLE_EQ(
          lian_seville_capillary_force(gap, radius / 2.0, volume_of(1e-3), gamma_liquid, theta),
          contact);
    }
    // Continuous at contact: 1 nm outside differs by ~h sqrt(pi R/(2V)) = 4e-5 relative.
    EXPECT_NEAR(
        lian_seville_capillary_force(1e-9, radius / 2.0, volume_of(1e-3), gamma_liquid, theta) /
            contact,
        1.0, 1e-4);
  }
}

// The closed form is Rabinovich's first term, cos theta/(1 + h/(2 d_sp)) with
// d_sp = (h/2)(-1 + sqrt(1 + 2V/(pi R h^2))), evaluated here independently at R = 2 r_eff.
TEST(CapillaryLaws, LianSevilleEqualsRabinovichFirstTermAndFarFieldLimit) {
  const double v = volume_of(1e-3);
  const double theta = 0.4;
  for (double gap : {1e-7, 1e-6, 1e-5, 5e-5}) {
    const double d_sp = 0.5 * gap * (-1.0 + std::sqrt(1.0 + 2.0 * v / (pi * radius * gap * gap)));
    const double expected =
        -2.0 * pi * radius * gamma_liquid * std::cos(theta) / (1.0 + gap / (2.0 * d_sp));
    EXPECT_NEAR(lian_seville_capillary_force(gap, radius / 2.0, v, gamma_liquid, theta) / expected,
                1.0, 1e-12)
        << gap;
  }
  // Far field, 2V/(pi R h^2) = x << 1: F -> -2 gamma cos theta V / h^2 (relative error 3x/4).
  const double x = 1e-3;
  const double gap = std::sqrt(2.0 * v / (pi * radius * x));
  EXPECT_NEAR(lian_seville_capillary_force(gap, radius / 2.0, v, gamma_liquid, theta) /
                  (-2.0 * gamma_liquid * std::cos(theta) * v / (gap * gap)),
              1.0, 1e-3);
}

// Small bridges at contact: the filling angle beta of a pendular ring (theta = 0) holds
// V = (pi/2) R^3 beta^4, and Fisher's toroidal force is 2 pi R gamma/(1 + tan(beta/2)).
TEST(CapillaryLaws, WillettContactForceMatchesToroidalWithin1Point5Percent) {
  for (double v_star : {1e-4, 1e-3, 1e-2}) {
    const double beta = std::pow(2.0 * v_star / pi, 0.25);
    const double fisher = 1.0 / (1.0 + std::tan(0.5 * beta));
    EXPECT_NEAR(willett_star(0.0, volume_of(v_star), 0.0) / fisher, 1.0, 0.015) << v_star;
  }
}

// Willett et al.'s simple small-volume form F* = 1/(1 + 2.1 S+ + 10 S+^2) (their Eq. 12); the
// full fit agrees with it within 2.5% at V* = 1e-4 over S+ <= 0.3 (measured worst 1.9%).
TEST(CapillaryLaws, WillettMatchesPublishedSmallVolumeFormWithin2Point5Percent) {
  const double v = volume_of(1e-4);
  for (double s_plus : {0.02, 0.05, 0.1, 0.2, 0.3}) {
    const double simple = 1.0 / (1.0 + 2.1 * s_plus + 10.0 * s_plus * s_plus);
    EXPECT_NEAR(willett_star(gap_of(s_plus, v), v, 0.0) / simple, 1.0, 0.025) << s_plus;
  }
}

// For small bridges the contact force tends to 2 pi R gamma cos theta: at V* = 1e-4 the fit's
// ratio F(theta)/F(0) is within 2.5% of cos theta (measured worst 1.7%, theta = 0.6).
TEST(CapillaryLaws, WillettContactAngleDependenceIsCosTheta) {
  const double v = volume_of(1e-4);
  for (double theta : {0.3, 0.6, 0.9}) {
    EXPECT_NEAR(willett_star(0.0, v, theta) / willett_star(0.0, v, 0.0) / std::cos(theta), 1.0,
                0.025)
        << theta;
  }
}

// Gap 0 and overlap hold the value at the S+ floor, finite and continuous for every volume, on
// the fit's S+ -> 0 plateau: within 1e-3 of the value at S+ = 1e-3 (offline: the floor value is
// within 1e-6 of exp(f1)). Below V* = 1e-5 (coefficients held) the contact force stays at the
// small-bridge limit 2 pi R gamma cos theta (within 2.5%) instead of vanishing.
TEST(CapillaryLaws, WillettFiniteAndContinuousAtContact) {
  for (double v_star : {1e-8, 1e-6, 1e-4, 1e-2, 0.1}) {
    const double v = volume_of(v_star);
    const double at_zero = willett_star(0.0, v, 0.2);
    EXPECT_TRUE(std::isfinite(at_zero) && at_zero > 0.0) << v_star;
    EXPECT_EQ(willett_star(-1e-5, v, 0.2), at_zero);
    EXPECT_NEAR(willett_star(gap_of(1e-9, v), v, 0.2) / at_zero, 1.0, 1e-12) << v_star;
    if (v_star < 1e-5) {
      EXPECT_NEAR(at_zero / std::cos(0.2), 1.0, 0.025) << v_star;  // measured 1.8%
    }
  }
  for (double v_star : {1e-5, 1e-4, 1e-2, 0.1}) {
    for (double theta : {0.0, 0.5, 0.9}) {
      const double v = volume_of(v_star);
      const double plateau = willett_star(gap_of(1e-3, v), v, theta);
      EXPECT_NEAR(willett_star(0.0, v, theta) / plateau, 1.0, 1e-3) << v_star << " " << theta;
      EXPECT_GT(willett_star(0.0, v, theta), plateau);
    }
  }
}

// The laws are attractive and weaken monotonically from contact to the Lian rupture distance
// (Rabinovich is attractive but not monotone: its sin(alpha) sin(alpha + theta) term grows at
// small gaps, so it is checked for sign only).
TEST(CapillaryLaws, LawsAttractiveAndMonotoneUpToRupture) {
  for (CapillaryLaw law : {CapillaryLaw::soulie, CapillaryLaw::rabinovich, CapillaryLaw::willett,
                           CapillaryLaw::lian_seville}) {
    const bool monotone = law != CapillaryLaw::rabinovich;
    NaseParameters params;
    params.capillary_law = law;
    params.liquid.surface_tension = gamma_liquid;
    params.liquid.contact_angle = 0.3;
    params.max_separation_ratio = 10.0;
    const WashinoModel model{{params}};
    for (double v_star : {1e-4, 1e-3, 1e-2}) {
      const double v = volume_of(v_star);
      PairGeometry g;
      g.radius_i = g.radius_j = radius;
      g.effective_radius = radius / 2.0;
      const double rupture = model.rupture_distance(g, v);
      double previous = -1e300;
      for (int k = 0; k <= 200; ++k) {
        g.gap = rupture * k / 200.0;
        const double f = model.capillary_force(g, v);
        ASSERT_LT(f, 0.0) << static_cast<int>(law) << " " << v_star << " " << g.gap;
        if (monotone) {
          ASSERT_GE(f, previous) << static_cast<int>(law) << " " << v_star << " " << g.gap;
        }
        previous = f;
      }
    }
  }
}

// The exact toroid-free bridge force F/(pi R gamma) of two equal spheres (radius R, theta = 0),
// from a numerical solution of the Young-Laplace equation (shooting on the meridian profile,
// two independent integrators agreeing to 4 digits), and the regression's own published values
// at the same points (F^ = exp(A h/R + B) + C, natural logarithms).
struct ExactBridge {
  double volume;  ///< V/R^3
  double gap;     ///< h/R (the full gap)
  double exact;   ///< F/(pi R gamma), Young-Laplace
  double mikami;  ///< F/(pi R gamma), the regression by an independent implementation
};
constexpr std::array<ExactBridge, 13> exact_bridges{{
    {1e-3, 0.0, 1.8723, 1.8917},
    {1e-3, 0.001, 1.8057, 1.8145},
    {1e-3, 0.01, 1.2354, 1.2502},
    {1e-3, 0.05, 0.2567, 0.2658},
    {1e-2, 0.0, 1.7688, 1.8225},
    {1e-2, 0.001, 1.7511, 1.8004},
    {1e-2, 0.01, 1.5891, 1.6132},
    {1e-2, 0.05, 0.9464, 0.9967},
    {1e-2, 0.1, 0.5029, 0.5575},
    {5e-2, 0.0, 1.6471, 1.7761},
    {5e-2, 0.01, 1.5846, 1.6865},
    {5e-2, 0.05, 1.3212, 1.3725},
    {5e-2, 0.1, 1.0140, 1.0641},
}};

TEST(CapillaryLaws, MikamiReproducesItsRegressionAndTheExactBridgeWithin11Percent) {
  const double r = 1e-3;  // equal spheres: R = 2 r_eff = r
  const double gamma = 0.02;
  for (const ExactBridge& b : exact_bridges) {
    const double f = -mikami_capillary_force(b.gap * r, 0.5 * r, b.volume * r * r * r, gamma, 0.0) /
                     (pi * r * gamma);
    EXPECT_NEAR(f, b.mikami, 5.01e-5) << "V " << b.volume << " h/R " << b.gap;  // 4 decimals
    EXPECT_NEAR(f, b.exact, 0.11 * b.exact) << "V " << b.volume << " h/R " << b.gap;
  }
}

TEST(CapillaryLaws, MikamiAgreesWithRabinovichWhereBothApply) {
  // Small bridges near contact (V/R^3 <= 1e-3, h/R <= 0.01, theta = 0), where both laws fit the
  // exact force within a few per cent; Rabinovich at the harmonic-mean radius R (its source's
  // form: the engine's rabinovich part takes r_eff, half the contact force, as LIGGGHTS washino).
  const double r = 1e-3;
  const double gamma = 0.02;
  for (const double volume : {1e-4, 1e-3}) {
    for (const double gap : {0.0, 1e-3, 1e-2}) {
      if (volume == 1e-4 && gap == 1e-2) continue;  // near rupture: both laws leave their fits
      const double v = volume * r * r * r;
      const double mikami = mikami_capillary_force(gap * r, 0.5 * r, v, gamma, 0.0);
      const double rabinovich = rabinovich_capillary_force(gap * r, r, v, gamma, 0.0);
      EXPECT_NEAR(mikami, rabinovich, 0.08 * std::abs(rabinovich))
          << "V " << volume << " h/R " << gap;
    }
  }
  // The small-bridge limit at contact is 2 pi R gamma cos(theta): within 2% at V/R^3 = 1e-4.
  EXPECT_NEAR(-mikami_capillary_force(0.0, 0.5 * r, 1e-4 * r * r * r, gamma, 0.0),
              2.0 * pi * r * gamma, 0.02 * 2.0 * pi * r * gamma);
}

TEST(CapillaryLaws, NamesRoundTripAndUnknownNameIsRefused) {
  const std::vector<std::string> names{"default", "soulie",       "rabinovich",
                                       "willett", "lian_seville", "mikami"};
  for (std::size_t k = 0; k < names.size(); ++k) {
    EXPECT_EQ(capillary_law_from_name(names[k]), static_cast<CapillaryLaw>(k));
  }
  EXPECT_THROW((void)capillary_law_from_name("laplace"), InputError);
}

CollisionSpec wet_collision(const std::string& model, CapillaryLaw law) {
  CollisionSpec s;
  s.striker.radius = 0.0127;
  s.striker.material = {7960.0, 2e11, 0.35};
  s.target = s.striker;
  s.target.film_thickness = 2e-4;
  s.pair_model = model;
  s.nase.liquid.viscosity = 0.3;
  s.nase.capillary_law = law;
  s.impact_speed = 0.05;
  return s;
}

// The default is each model's own law, bit for bit; another law changes the outcome.
TEST(CapillaryLaws, DefaultSelectionIsTheModelsOwnLaw) {
  const std::vector<std::pair<std::string, CapillaryLaw>> own = {
      {"easo", CapillaryLaw::soulie}, {"washino", CapillaryLaw::rabinovich}};
  for (const auto& [model, law] : own) {
    const CollisionResult by_default =
        run_collision(wet_collision(model, CapillaryLaw::model_default));
    const CollisionResult explicit_law = run_collision(wet_collision(model, law));
    EXPECT_EQ(by_default.restitution, explicit_law.restitution) << model;
    EXPECT_EQ(by_default.v1_final, explicit_law.v1_final) << model;
    EXPECT_EQ(by_default.steps, explicit_law.steps) << model;
    const CollisionResult other = run_collision(wet_collision(model, CapillaryLaw::lian_seville));
    EXPECT_NE(other.v1_final, by_default.v1_final) << model;
  }
}

TEST(CapillaryLaws, SelectedThroughConfigAndListed) {
  using testing::run_pendular;
  const auto ok = run_pendular(
      "collide --set model.name=easo --set model.capillary_law=willett --set sphere1.speed=0.05");
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  const auto bad = run_pendular("collide --set model.name=washino --set model.capillary_law=young");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("model.capillary_law"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("default, soulie, rabinovich, willett, lian_seville"),
            std::string::npos)
      << bad.output;
  const auto models = run_pendular("models");
  const auto help = run_pendular("collide --help");
  for (const char* name : {"soulie", "rabinovich", "willett", "lian_seville"}) {
    EXPECT_NE(models.output.find(name), std::string::npos) << name;
  }
  EXPECT_NE(models.output.find("model.capillary_law"), std::string::npos) << models.output;
  EXPECT_NE(help.output.find("model.capillary_law"), std::string::npos) << help.output;
}

}  // namespace
}  // namespace pendular
