// Property tests over random valid parameters (seeded, so failures reproduce): bounds on e,
// monotonicity in St for the Davis models, and invariance under relabelling, reflection,
// rotation and translation of the set-up.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "pendular/experiments/collision.hpp"
#include "pendular/setup/time_step_safety.hpp"

namespace pendular {
namespace {

class RandomCases {
 public:
  explicit RandomCases(std::uint64_t seed) : rng_(seed) {}

  double uniform(double lo, double hi) { return std::uniform_real_distribution<>(lo, hi)(rng_); }
  double log_uniform(double lo, double hi) { return std::exp(uniform(std::log(lo), std::log(hi))); }

  CollisionSpec make(const std::string& model, double stokes) {
    CollisionSpec s;
    s.pair_model = model;
    for (SphereSpec* sp : {&s.striker, &s.target}) {
      sp->radius = uniform(2e-3, 15e-3);
      sp->material = {uniform(1000, 8000), log_uniform(1e9, 2e11), uniform(0.2, 0.45)};
    }
    s.target.film_thickness = uniform(0.05e-3, 0.5e-3);
    s.striker.film_thickness = uniform(0.0, 1.0) < 0.3 ? uniform(0.02e-3, 0.2e-3) : 0.0;
    s.restitution = uniform(0.5, 0.95);
    s.nase.liquid.viscosity = log_uniform(0.5, 20.0);
    s.nase.min_separation_ratio = log_uniform(1e-3, 1.01);
    s.nase.max_separation_ratio = uniform(1.05, 1.2);
    s.nase.capillary = uniform(0.0, 1.0) < 0.5;
    s.fixed_gap.min_gap_ratio = uniform(0.05, 0.5);
    s.glass_transition.glass_transition_pressure = log_uniform(1e6, 1e8);
    set_stokes(s, stokes);
    return s;
  }

  /// Sets the impact speed for St and a time step within every stability limit.
  static void set_stokes(CollisionSpec& s, double stokes) {
    const double m1 = sphere_volume(s.striker.radius) * s.striker.material.density;
    const double m2 = sphere_volume(s.target.radius) * s.target.material.density;
    const double r_eff = s.striker.radius * s.target.radius / (s.striker.radius + s.target.radius);
    const double m_eff = m1 * m2 / (m1 + m2);
    s.impact_speed = stokes * 6.0 * pi * s.nase.liquid.viscosity * r_eff * r_eff / m_eff;
    s.time_step = 1e-7;
    s.time_step = std::min(1e-7, 0.5 * time_step_report(s).stable_step());
  }

 private:
  std::mt19937_64 rng_;
};

const std::vector<std::string> wet_models = {"easo", "washino", "davis-og", "davis-pgt"};

TEST(Properties, RestitutionLiesBetweenZeroAndTheDryValue) {
  RandomCases random(20261213);
  int decided = 0;
  for (int k = 0; k < 200; ++k) {
    const std::string& model = wet_models[static_cast<std::size_t>(k) % wet_models.size()];
    const CollisionSpec s = random.make(model, random.log_uniform(0.3, 20.0));
    const CollisionResult r = run_collision(s);
    if (r.outcome == CollisionOutcome::undecided) continue;
    ++decided;
    EXPECT_GE(r.restitution, 0.0) << model << " case " << k;
    EXPECT_LE(r.restitution, s.restitution + 1e-3) << model << " case " << k;
  }
  EXPECT_GE(decided, 180);
}

TEST(Properties, DavisRestitutionDoesNotFallWithStokes) {
  RandomCases random(7);
  for (int k = 0; k < 40; ++k) {
    const std::string model = k % 2 == 0 ? "davis-og" : "davis-pgt";
    CollisionSpec s = random.make(model, 1.0);
    double previous = 0.0;
    for (double st = 0.3; st < 25.0; st *= 1.8) {
      RandomCases::set_stokes(s, st);
      const double e = run_collision(s).restitution;
      EXPECT_GE(e, previous - 1e-4) << model << " case " << k << " St " << st;
      previous = e;
    }
  }
}

TEST(Properties, SwappingTheSpheresGivesTheSameCollision) {
  RandomCases random(11);
  for (int k = 0; k < 100; ++k) {
    const std::string& model = wet_models[static_cast<std::size_t>(k) % wet_models.size()];
    const CollisionSpec a = random.make(model, random.log_uniform(0.5, 10.0));
    CollisionSpec b = a;
    std::swap(b.striker, b.target);
    const CollisionResult ra = run_collision(a);
    const CollisionResult rb = run_collision(b);
    EXPECT_EQ(ra.outcome, rb.outcome) << model << " case " << k;
    EXPECT_NEAR(ra.restitution, rb.restitution, 1e-6) << model << " case " << k;
  }
}

TEST(Properties, IndependentOfAxisDirectionAndTranslation) {
  RandomCases random(23);
  const std::vector<std::pair<Vec3, Vec3>> frames = {
      {{-1, 0, 0}, {}}, {{1, 2, -2}, {3.7, -12.0, 500.0}}, {{0, 0, 1}, {-40.0, 0.0, 0.0}}};
  for (int k = 0; k < 60; ++k) {
    const std::string& model = wet_models[static_cast<std::size_t>(k) % wet_models.size()];
    const CollisionSpec base = random.make(model, random.log_uniform(0.5, 10.0));
    const CollisionResult reference = run_collision(base);
    for (const auto& [axis, origin] : frames) {
      CollisionSpec moved = base;
      moved.axis = axis;
      moved.origin = origin;
      const CollisionResult r = run_collision(moved);
      EXPECT_EQ(r.outcome, reference.outcome) << model << " case " << k;
      EXPECT_NEAR(r.restitution, reference.restitution, 1e-6) << model << " case " << k;
    }
  }
}

}  // namespace
}  // namespace pendular
