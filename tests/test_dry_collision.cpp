// Dry head-on collisions against closed-form theory (docs/physics.md §2).
#include <gtest/gtest.h>

#include <cmath>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "pendular/core/constants.hpp"
#include "pendular/experiments/collision.hpp"
#include "pendular/setup/time_step_safety.hpp"

namespace pendular {
namespace {

CollisionSpec stainless_pair() {
  CollisionSpec s;
  s.striker.radius = 0.0127;
  s.striker.material = {7960.0, 2e11, 0.35};
  s.target = s.striker;
  s.impact_speed = 0.18;
  s.restitution = 0.9;
  return s;
}

struct RestitutionCase {
  const char* law;
  double restitution;
  double speed;
};

// How GoogleTest prints a case (in a failure and in --gtest_list_tests), not as its bytes.
void PrintTo(const RestitutionCase& c, std::ostream* os) {
  *os << c.law << " e=" << c.restitution << " v=" << c.speed << " m/s";
}

class DryRestitution : public ::testing::TestWithParam<RestitutionCase> {};

// dt = 1e-8: at the default 1e-7 the contact onset inside a step (the damping force jumps, or
// for Hertz rises as delta^(1/4)) costs up to 1.7e-4 in e; at 1e-8 every case is below 2.5e-5.
TEST_P(DryRestitution, MeasuredRestitutionMatchesInputWithin1e4) {
  const RestitutionCase c = GetParam();
  CollisionSpec s = stainless_pair();
  s.contact_law = c.law;
  s.restitution = c.restitution;
  s.impact_speed = c.speed;
  s.time_step = 1e-8;
  const CollisionResult r = run_collision(s);
  EXPECT_EQ(r.outcome, CollisionOutcome::rebound);
  EXPECT_NEAR(r.restitution, c.restitution, 1e-4);
}

std::vector<RestitutionCase> restitution_grid() {
  std::vector<RestitutionCase> cases;
  for (const char* law : {"hertz", "hooke"})
    for (double e : {0.5, 0.9, 0.95})
      for (double v : {0.05, 0.3, 2.0}) cases.push_back({law, e, v});
  return cases;
}
INSTANTIATE_TEST_SUITE_P(HertzAndHooke, DryRestitution, ::testing::ValuesIn(restitution_grid()),
                         [](const ::testing::TestParamInfo<RestitutionCase>& param_info) {
                           const RestitutionCase& c = param_info.param;
                           return std::string{c.law} + "_e" +
                                  std::to_string(static_cast<int>(c.restitution * 100)) + "_v" +
                                  std::to_string(static_cast<int>(c.speed * 100)) + "cm_s";
                         });

TEST(DryCollision, SwappingStrikerAndTargetKeepsRestitution) {
  CollisionSpec a = stainless_pair();
  a.target.radius = 0.006;
  a.target.material = {2500.0, 7e10, 0.25};
  CollisionSpec b = a;
  std::swap(b.striker, b.target);
  const CollisionResult ra = run_collision(a);
  const CollisionResult rb = run_collision(b);
  EXPECT_NEAR(ra.restitution, rb.restitution, 1e-5);
  EXPECT_NEAR(ra.contact_time, rb.contact_time, 1e-3 * ra.contact_time);
}

TEST(DryCollision, DefaultTimeStepMatchesLiggghtsFormWithin2e4) {
  for (double e : {0.5, 0.9, 0.95}) {
    CollisionSpec s = stainless_pair();
    s.restitution = e;
    EXPECT_NEAR(run_collision(s).restitution, e, 2e-4) << "e = " << e;
  }
}

double effective_modulus_of(const CollisionSpec& s) {
  const auto inv = [](const Material& m) {
    return (1.0 - m.poisson_ratio * m.poisson_ratio) / m.youngs_modulus;
  };
  return 1.0 / (inv(s.striker.material) + inv(s.target.material));
}

TEST(DryCollision, UndampedHertzContactTimeWithin1Percent) {
  for (double v : {0.05, 0.18, 2.0}) {
    CollisionSpec s = stainless_pair();
    s.restitution = 1.0;
    s.impact_speed = v;
    const CollisionResult r = run_collision(s);
    const double expected =
        hertz_contact_time(r.effective_mass, r.effective_radius, effective_modulus_of(s), v);
    EXPECT_NEAR(r.contact_time / expected, 1.0, 0.01) << "v = " << v;
  }
}

TEST(DryCollision, DampingLengthensContactAsDocumented) {
  CollisionSpec s = stainless_pair();
  s.restitution = 1.0;
  const double undamped = run_collision(s).contact_time;
  s.restitution = 0.9;
  const double damped = run_collision(s).contact_time;
  // docs/physics.md §2: about 1.1% longer at e = 0.9.
  EXPECT_NEAR(damped / undamped - 1.0, 0.011, 0.003);
}

double momentum(const CollisionResult& r, double m1, double m2, bool initial) {
  return initial ? m1 * r.v1_initial : m1 * r.v1_final + m2 * r.v2_final;
}

TEST(DryCollision, UnequalSpheresConserveMomentumAndKeepRestitution) {
  CollisionSpec s = stainless_pair();
  s.target.radius = 0.005;
  s.target.material = {2500.0, 7e10, 0.25};
  s.time_step = 1e-8;
  for (const char* law : {"hertz", "hooke"}) {
    s.contact_law = law;
    const CollisionResult r = run_collision(s);
    const double m1 = sphere_volume(s.striker.radius) * s.striker.material.density;
    const double m2 = sphere_volume(s.target.radius) * s.target.material.density;
    EXPECT_NEAR(momentum(r, m1, m2, false) / momentum(r, m1, m2, true), 1.0, 1e-12) << law;
    EXPECT_NEAR(r.restitution, 0.9, 1e-4) << law;
    EXPECT_NEAR(r.effective_mass, m1 * m2 / (m1 + m2), 1e-15);
  }
}

TEST(DryCollision, ElasticCollisionConservesEnergyTo1e6) {
  CollisionSpec s = stainless_pair();
  s.restitution = 1.0;
  s.target.radius = 0.008;
  s.time_step = 1e-8;  // the Hooke force has a kink at delta = 0: 1.3e-6 at 1e-7
  for (const char* law : {"hertz", "hooke"}) {
    s.contact_law = law;
    const CollisionResult r = run_collision(s);
    const double m1 = sphere_volume(s.striker.radius) * s.striker.material.density;
    const double m2 = sphere_volume(s.target.radius) * s.target.material.density;
    const double before = 0.5 * m1 * r.v1_initial * r.v1_initial;
    const double after = 0.5 * m1 * r.v1_final * r.v1_final + 0.5 * m2 * r.v2_final * r.v2_final;
    EXPECT_NEAR(after / before, 1.0, 1e-6) << law;
  }
}

TEST(DryCollision, RejectsTimeStepThatCannotResolveTheContact) {
  CollisionSpec s = stainless_pair();
  s.time_step = 1e-5;
  EXPECT_TRUE(time_step_problem(s).has_value());
  EXPECT_THROW(run_collision(s), std::exception);
}

}  // namespace
}  // namespace pendular
