// The wet models against the closed forms of docs/physics.md §5 and their defining properties.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "pendular/experiments/collision.hpp"
#include "pendular/liquid/nase_models.hpp"
#include "pendular/liquid/viscous.hpp"

namespace pendular {
namespace {

CollisionSpec wet_pair(const std::string& model, double viscosity, double film, double stokes) {
  CollisionSpec s;
  s.striker.radius = 0.0127;
  s.striker.material = {7960.0, 2e11, 0.35};
  s.target = s.striker;
  s.target.film_thickness = film;
  s.pair_model = model;
  s.nase.liquid.viscosity = viscosity;
  const double m = sphere_volume(0.0127) * 7960.0;
  const double m_eff = m / 2.0, r_eff = 0.0127 / 2.0;
  s.impact_speed = stokes * 6.0 * pi * viscosity * r_eff * r_eff / m_eff;
  return s;
}

double davis_integral(double h, double film) {
  return davis_phi_integral(h, film, film);
}

/// Closed-form e of the Davis models (docs/physics.md §5) for a given rebound gap.
double davis_closed_form(double e_dry, double stokes, double h_min, double film) {
  const double i = davis_integral(h_min, film) / stokes;
  if (i >= 1.0) return 0.0;
  return std::max(0.0, e_dry * (1.0 - i) - i);
}

/// davis-pgt: h_min solves h = sqrt(3 mu r_eff u(h) / P) with u(h) = u0 (1 - I(h)/St).
double pgt_rebound_gap(const CollisionSpec& s, double stokes, double film) {
  const double r_eff = 0.0127 / 2.0;
  const double p = s.glass_transition.glass_transition_pressure;
  double lo = 1e-12 * film, hi = film;  // f(h) = h - h_g(u(h)) is increasing in h
  for (int k = 0; k < 200; ++k) {
    const double h = 0.5 * (lo + hi);
    const double u = s.impact_speed * (1.0 - davis_integral(h, film) / stokes);
    const double f = u <= 0.0 ? -1.0 : h - std::sqrt(3.0 * s.nase.liquid.viscosity * r_eff * u / p);
    (f > 0.0 ? hi : lo) = h;
  }
  return 0.5 * (lo + hi);
}

TEST(DavisModels, RestitutionMatchesClosedFormWithin1e3) {
  const double film = 2e-4;
  for (double mu : {1.0, 3.0, 10.0}) {
    for (double st : {0.5, 1.2, 2.0, 5.0, 20.0}) {
      CollisionSpec og = wet_pair("davis-og", mu, film, st);
      EXPECT_NEAR(run_collision(og).restitution, davis_closed_form(0.9, st, 0.2 * film, film), 1e-3)
          << "davis-og mu " << mu << " St " << st;
      CollisionSpec pgt = wet_pair("davis-pgt", mu, film, st);
      const double h_g = pgt_rebound_gap(pgt, st, film);
      EXPECT_NEAR(run_collision(pgt).restitution, davis_closed_form(0.9, st, h_g, film), 1e-3)
          << "davis-pgt mu " << mu << " St " << st;
    }
  }
}

TEST(DavisModels, RestitutionIndependentOfTimeStep) {
  CollisionSpec s = wet_pair("davis-og", 3.0, 2e-4, 3.0);
  std::vector<double> e;
  for (double dt : {1e-8, 1e-7, 1e-6}) {
    s.time_step = dt;
    e.push_back(run_collision(s).restitution);
  }
  EXPECT_NEAR(e[0], e[1], 1e-3);
  EXPECT_NEAR(e[0], e[2], 1e-3);
}

TEST(DavisModels, ApproachSpeedFollowsClosedForm) {
  const double film = 2e-4, st = 4.0;
  CollisionSpec s = wet_pair("davis-og", 3.0, film, st);
  s.initial_gap = film;  // start where the force starts: h0 = H
  std::vector<TrajectorySample> traj;
  run_collision(s, &traj);
  int checked = 0;
  for (const TrajectorySample& row : traj) {
    const double u = row.v1 - row.v2;
    if (u <= 0.0 || row.gap < 0.25 * film || row.gap > 0.95 * film) continue;
    const double expected = s.impact_speed * (1.0 - davis_integral(row.gap, film) / st);
    ASSERT_NEAR(u / expected, 1.0, 1e-4) << "gap " << row.gap;
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

TEST(NaseModels, WashinoApproachSpeedFollowsClosedForm) {
  // S_min tiny: phi = 1/h everywhere the bridge exists; capillary off; u = u0 - (c/m) ln(h0/h).
  CollisionSpec s = wet_pair("washino", 3.0, 2e-4, 12.0);
  s.nase.min_separation_ratio = 1e-3;
  s.nase.capillary = false;
  std::vector<TrajectorySample> traj;
  const CollisionResult r = run_collision(s, &traj);
  const double h0 = 0.1 * 2 * 0.0127;  // (S_max - 1)(r1 + r2): the bridge onset
  const double c = viscous_prefactor(3.0, r.effective_radius) / r.effective_mass;
  int checked = 0;
  for (const TrajectorySample& row : traj) {
    const double u = row.v1 - row.v2;
    if (u <= 0.0 || row.gap < 2e-5 || row.gap > 0.99 * h0) continue;
    const double expected = s.impact_speed - c * std::log(h0 / row.gap);
    ASSERT_NEAR(u / expected, 1.0, 1e-4) << "gap " << row.gap;
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

TEST(NaseModels, ConstantDashpotClosedFormWithoutCapillary) {
  for (const std::string model : {"easo", "washino"}) {
    for (double st : {2.0, 5.0, 12.0}) {
      CollisionSpec s = wet_pair(model, 3.0, 2e-4, st);
      s.nase.capillary = false;
      const CollisionResult r = run_collision(s);
      // Dashpot c/S_min over the bridge travel L (in and out for washino) and the overlap.
      const double a = viscous_prefactor(3.0, r.effective_radius) /
                       (1.01 * r.effective_radius * r.effective_mass * s.impact_speed);
      const double length = 0.1 * 2 * 0.0127, overlap = -r.min_gap;
      const double in = model == "washino" ? a * length : 0.0;
      const double expected = 0.9 * (1.0 - in - a * overlap) - a * (overlap + length);
      EXPECT_NEAR(r.restitution, expected, 1e-3) << model << " St " << st;
    }
  }
}

double critical_stokes(const std::string& model, double mu, double film) {
  double lo = 0.3, hi = 6.0;
  for (int k = 0; k < 10; ++k) {
    const double mid = std::sqrt(lo * hi);
    CollisionSpec s = wet_pair(model, mu, film, mid);
    // Near St_c the pair creeps apart for a long time; still separating at max_time with only
    // the (dissipative) lubrication force left and not provably bound means it escapes.
    s.max_time = 0.05;
    const CollisionResult r = run_collision(s);
    const bool separates = r.outcome == CollisionOutcome::rebound ||
                           (r.outcome == CollisionOutcome::undecided && r.restitution > 0.0);
    (separates ? hi : lo) = mid;
  }
  return std::sqrt(lo * hi);
}

TEST(DavisModels, CriticalStokesFallsWithViscosityOnlyForPgt) {
  const double og_low = critical_stokes("davis-og", 1.0, 2e-4);
  const double og_high = critical_stokes("davis-og", 10.0, 2e-4);
  const double pgt_low = critical_stokes("davis-pgt", 1.0, 2e-4);
  const double pgt_high = critical_stokes("davis-pgt", 10.0, 2e-4);
  EXPECT_NEAR(og_low / og_high, 1.0, 0.01);
  EXPECT_LT(pgt_high, 0.9 * pgt_low);
}

TEST(Liquid, TotalLiquidConservedThroughBridgeRupture) {
  for (const std::string model : {"easo", "washino"}) {
    CollisionSpec s = wet_pair(model, 3.0, 2e-4, 5.0);
    s.striker.film_thickness = 1e-4;
    const CollisionResult r = run_collision(s);
    ASSERT_EQ(r.outcome, CollisionOutcome::rebound);
    EXPECT_NEAR(r.liquid_final / r.liquid_initial, 1.0, 1e-12) << model;
  }
}

TEST(Liquid, WashinoActsOnApproachEasoDoesNot) {
  for (const std::string model : {"easo", "washino"}) {
    CollisionSpec s = wet_pair(model, 3.0, 2e-4, 3.0);
    std::vector<TrajectorySample> traj;
    run_collision(s, &traj);
    bool slowed_before_contact = false;
    for (const TrajectorySample& row : traj) {
      if (row.gap <= 0.0) break;
      if (model == "easo") {
        ASSERT_EQ(row.v1, s.impact_speed) << "gap " << row.gap;
      }
      if (row.v1 < s.impact_speed * (1 - 1e-6)) slowed_before_contact = true;
    }
    EXPECT_EQ(slowed_before_contact, model == "washino");
  }
}

// The pair loop skips pairs without history beyond the model's onset reach: no new bridge may
// start there, for any radii and films up to the largest; and the bound is tight (washino) or
// contact (easo).
TEST(NaseModels, OnsetReachBoundsWhereEveryNewBridgeStarts) {
  NaseParameters params;
  params.liquid.contact_angle = 0.3;
  params.bridge_volume_fraction = 0.05;
  params.max_separation_ratio = 1.5;  // the cap beyond the rupture distances here
  const WashinoModel washino{params};
  const EasoModel easo{params};
  const double largest = 1e-11;  // m^3
  const double reach = washino.onset_reach(largest, 0.0);
  EXPECT_EQ(easo.onset_reach(largest, 0.0), 0.0);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int k = 0; k < 100000; ++k) {
    PairGeometry g;
    g.radius_i = 4e-4 + 2e-4 * unit(rng);
    g.radius_j = 4e-4 + 2e-4 * unit(rng);
    double film_i = largest * (k % 10 == 0 ? 1.0 : unit(rng));
    double film_j = largest * (k % 10 == 0 ? 1.0 : unit(rng));
    const PairLiquid liquid{film_i, film_j};
    g.gap = reach * (1.0 + 0.1 * unit(rng));
    ASSERT_FALSE(washino.within_interaction_range(g, liquid)) << g.gap;
    g.gap = reach * 0.1 * unit(rng);
    ASSERT_FALSE(easo.within_interaction_range(g, liquid));
  }
  PairGeometry g;
  g.radius_i = g.radius_j = 5e-4;
  double film = largest;
  g.gap = reach * (1.0 - 1e-6);
  EXPECT_TRUE(washino.within_interaction_range(g, PairLiquid{film, film}));
}

TEST(WetCollision, ReportsStokesAndCapillaryNumbers) {
  CollisionSpec s = wet_pair("davis-pgt", 3.0, 2e-4, 1.0);
  s.impact_speed = 0.18;
  const CollisionResult r = run_collision(s);
  ASSERT_TRUE(r.stokes.has_value());
  EXPECT_NEAR(*r.stokes, 2.70, 0.005);  // Danczyk et al.'s St for 0.18 m/s, 3 Pa s
  ASSERT_TRUE(r.capillary_number.has_value());
  EXPECT_NEAR(*r.capillary_number, 3 * 3.0 * 0.18 * 0.00635 / (0.021 * 2e-4),
              1e-6 * *r.capillary_number);
}

}  // namespace
}  // namespace pendular

namespace pendular {
namespace {

TEST(AdaptiveStepping, AgreesWithFixedStepWithin1e3) {
  for (const std::string model : {"easo", "washino", "davis-og", "davis-pgt"}) {
    for (const auto& [mu, film] : {std::pair{3.0, 2e-4}, std::pair{10.0, 2.8e-4}}) {
      for (double st : {0.8, 2.0, 5.0, 12.0}) {
        CollisionSpec fixed = wet_pair(model, mu, film, st);
        fixed.adaptive = false;
        CollisionSpec adaptive = fixed;
        adaptive.adaptive = true;
        const CollisionResult a = run_collision(adaptive);
        const CollisionResult f = run_collision(fixed);
        EXPECT_EQ(a.outcome, f.outcome) << model << " mu " << mu << " St " << st;
        EXPECT_NEAR(a.restitution, f.restitution, 1e-3) << model << " mu " << mu << " St " << st;
        EXPECT_LE(a.steps, f.steps);
      }
    }
  }
}

}  // namespace
}  // namespace pendular
