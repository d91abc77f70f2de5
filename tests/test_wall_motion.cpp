// Walls moved by a function of time ([[wall]] velocity_table, oscillation_*): the profile's
// displacement and velocity against their closed forms, a sphere carried by a floor that ramps
// up, and the bouncing-ball threshold of a vibrated floor (a resting sphere leaves the floor
// only where the floor's peak acceleration A w^2 exceeds g).
#include <gtest/gtest.h>

#include <fmt/format.h>
#include <cmath>

#include <fstream>
#include <string>

#include "pendular/core/constants.hpp"
#include "pendular/core/error.hpp"
#include "pendular/scenario/scenario_setup.hpp"
#include "pendular/scenario/scenario_spec.hpp"
#include "test_support.hpp"

namespace pendular {
namespace {

using testing::TempFile;

TEST(WallMotion, ATableIntegratesItsPiecewiseLinearVelocity) {
  TranslationProfile p;
  p.times = {0.1, 0.3, 0.4};
  p.velocities = {{0, 0, 0}, {0, 0, 0.02}, {0, 0, -0.01}};
  // v = 0 to 0.1 s, up to 0.02 at 0.3 s, down to -0.01 at 0.4 s, then constant.
  EXPECT_DOUBLE_EQ(p.velocity(0.05).z, 0.0);
  EXPECT_DOUBLE_EQ(p.velocity(0.2).z, 0.01);
  EXPECT_NEAR(p.velocity(0.35).z, 0.005, 1e-15);
  EXPECT_DOUBLE_EQ(p.velocity(1.0).z, -0.01);
  EXPECT_DOUBLE_EQ(p.displacement(0.1).z, 0.0);
  EXPECT_NEAR(p.displacement(0.3).z, 0.5 * 0.2 * 0.02, 1e-15);
  EXPECT_NEAR(p.displacement(0.4).z, 0.002 + 0.5 * 0.1 * 0.01, 1e-15);
  EXPECT_NEAR(p.displacement(0.6).z, 0.0025 - 0.2 * 0.01, 1e-15);
  EXPECT_DOUBLE_EQ(p.max_speed(), 0.02);
}

TEST(WallMotion, AnOscillationStartsAtTheGivenPosition) {
  TranslationProfile p;
  p.kind = TranslationProfile::Kind::oscillation;
  p.amplitude = {0, 0, 0.001};
  p.frequency = 50.0;
  p.phase = 0.3;
  const double w = 2.0 * pi * 50.0;
  EXPECT_EQ(p.displacement(0.0).z, 0.0);
  for (const double t : {0.001, 0.0137, 0.5}) {
    EXPECT_NEAR(p.displacement(t).z, 0.001 * (std::sin(w * t + 0.3) - std::sin(0.3)), 1e-15);
    EXPECT_NEAR(p.velocity(t).z, 0.001 * w * std::cos(w * t + 0.3), 1e-12);
  }
  EXPECT_DOUBLE_EQ(p.max_speed(), 0.001 * w);
}

/// One sphere (r = 1 mm) resting on a floor that moves by `motion`.
std::string resting_sphere(const std::string& motion, double duration) {
  return R"(name = "resting"
[domain]
lo = [0.0, 0.0, -0.01]
hi = [0.01, 0.01, 0.03]
periodic = [true, true, false]
[particles]
density = 2500.0
youngs_modulus = 1e7
restitution = 0.3
[model]
name = "dry"
[simulation]
time_step = 2e-6
duration = )" +
         std::to_string(duration) +
         R"(
threads = 1
[output]
progress = false
[[wall]]
name = "floor"
type = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
)" + motion +
         R"(
[[insert]]
method = "file"
file = "sphere.csv"
)";
}

struct Resting {
  TempFile file;
  Resting(const std::string& motion, double duration)
      : file("resting.toml", resting_sphere(motion, duration)) {
    std::ofstream(file.dir() / "sphere.csv") << "x,y,z,radius\n0.005,0.005,0.000999,0.001\n";
  }
};

// The floor ramps from rest to 0.05 m/s up over 0.02 s and keeps that: the sphere rides on it.
TEST(WallMotion, ARampingFloorCarriesTheSphere) {
  const Resting r("velocity_table = [[0.02, 0.0, 0.0, 0.0], [0.04, 0.0, 0.0, 0.05]]", 0.08);
  const ScenarioSpec spec = load_scenario(r.file.path());
  FlowSimulation sim = make_flow_simulation(spec);
  while (sim.step_count() < spec.steps) sim.step();
  const double floor = spec.walls[0].translation->displacement(sim.time()).z;
  EXPECT_NEAR(floor, 0.5 * 0.02 * 0.05 + 0.04 * 0.05, 1e-12);
  EXPECT_NEAR(sim.particles().velocity[0].z, 0.05, 1e-3);
  // Resting on it: the centre one radius above the floor, less the weight's small overlap.
  EXPECT_NEAR(sim.particles().position[0].z - floor, 0.001, 2e-5);
}

/// The smallest gap between the sphere and the vibrating floor over the last half of the run,
/// and the largest.
std::pair<double, double> gaps_on_vibrating_floor(double amplitude, double frequency) {
  const Resting r(fmt::format("oscillation_amplitude = [0.0, 0.0, {}]\noscillation_frequency = {}",
                              amplitude, frequency),
                  0.2);
  const ScenarioSpec spec = load_scenario(r.file.path());
  FlowSimulation sim = make_flow_simulation(spec);
  double lowest = 1.0;
  double highest = -1.0;
  while (sim.step_count() < spec.steps) {
    sim.step();
    if (sim.step_count() < spec.steps / 2) continue;
    const double floor = spec.walls[0].translation->displacement(sim.time()).z;
    const double gap = sim.particles().position[0].z - sim.particles().radius[0] - floor;
    lowest = std::min(lowest, gap);
    highest = std::max(highest, gap);
  }
  return {lowest, highest};
}

// Gamma = A w^2 / g: 0.5 keeps the sphere on the floor (it never leaves by more than the
// contact's own compliance), 2 throws it off (it flies a good fraction of the amplitude).
TEST(WallMotion, AVibratedFloorThrowsTheSphereOnlyAboveOneG) {
  const double f = 30.0;
  const double w = 2.0 * pi * f;
  const auto amplitude_for = [&](double gamma) { return gamma * 9.81 / (w * w); };
  const auto [low_half, high_half] = gaps_on_vibrating_floor(amplitude_for(0.5), f);
  EXPECT_LT(high_half, 1e-6) << "stays on the floor at 0.5 g";
  const auto [low_two, high_two] = gaps_on_vibrating_floor(amplitude_for(2.0), f);
  EXPECT_GT(high_two, 0.5 * amplitude_for(2.0)) << "leaves the floor at 2 g";
  (void)low_half;
  (void)low_two;
}

std::string error_of(const std::string& motion) {
  const Resting r(motion, 0.01);
  try {
    (void)load_scenario(r.file.path());
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(WallMotion, BadProfilesAreRefusedNamingTheKey) {
  EXPECT_NE(error_of("velocity_table = [[0.1, 0, 0, 0], [0.05, 0, 0, 1]]")
                .find("key 'wall[0].velocity_table': the times do not increase"),
            std::string::npos)
      << error_of("velocity_table = [[0.1, 0, 0, 0], [0.05, 0, 0, 1]]");
  EXPECT_NE(error_of("velocity_table = [[0.1, 0, 0]]").find("not four numbers"), std::string::npos);
  EXPECT_NE(error_of("velocity_table = [[0.1, 0, 0, 0]]\nvelocity = [0, 0, 1]")
                .find("key 'wall[0].velocity'"),
            std::string::npos);
  EXPECT_NE(error_of("oscillation_amplitude = [0, 0, 0.001]").find("oscillation_frequency"),
            std::string::npos);
}

}  // namespace
}  // namespace pendular
