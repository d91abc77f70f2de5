// Run-time invariants: a violated invariant stops the run with step, time, ids and the last good
// state written to a file.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "pendular/core/error.hpp"
#include "pendular/engine/invariant_monitor.hpp"
#include "pendular/engine/simulation.hpp"
#include "pendular/experiments/collision.hpp"
#include "test_support.hpp"

namespace pendular {
namespace {

Simulation wet_pair() {
  const Material steel{7960.0, 2e11, 0.35};
  WashinoModel model;
  ParticleStore p;
  p.add({.position = {0, 0, 0},
         .velocity = {0.2, 0, 0},
         .angular_velocity = {},
         .radius = 0.0127,
         .material = 0,
         .density = 7960,
         .liquid_volume = 1e-7});
  p.add({.position = {0.0254 + 1e-3, 0, 0},
         .velocity = {},
         .angular_velocity = {},
         .radius = 0.0127,
         .material = 0,
         .density = 7960,
         .liquid_volume = 4e-7});
  return Simulation(std::move(p), MaterialPairTable({steel}, {{0.9}}), HertzContact{}, model, 1e-7);
}

std::string failure_of(Simulation& sim, InvariantMonitor& monitor) {
  try {
    monitor.check(sim);
  } catch (const RuntimeFailure& e) {
    return e.what();
  }
  return {};
}

TEST(Invariants, PassOnAHealthyWetCollision) {
  Simulation sim = wet_pair();
  testing::TempFile dump("state.csv", "");
  InvariantMonitor monitor(sim, {.every = 100, .dump = dump.path()});
  for (int k = 0; k < 20000; ++k) {
    sim.step();
    monitor.after_step(sim);
  }
  EXPECT_EQ(monitor.checks_done(), 200U);
  EXPECT_GT(sim.pair_states().size(), 0U);  // a bridge formed and was accounted for
}

TEST(Invariants, NonFiniteStateNamesParticleAndWritesLastGoodState) {
  Simulation sim = wet_pair();
  testing::TempFile dir("unused", "");
  const auto dump = dir.dir() / "last-good.csv";
  InvariantMonitor monitor(sim, {.every = 10, .dump = dump});
  for (int k = 0; k < 50; ++k) {
    sim.step();
    monitor.after_step(sim);
  }
  const double good_x = sim.particles().position[1].x;
  sim.mutable_particles().velocity[1].y = std::numeric_limits<double>::quiet_NaN();
  const std::string msg = failure_of(sim, monitor);
  EXPECT_NE(msg.find("invariant check failed at step 50"), std::string::npos) << msg;
  EXPECT_NE(msg.find("non-finite"), std::string::npos) << msg;
  EXPECT_NE(msg.find("particle ids: 1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("last good state (step 50"), std::string::npos) << msg;
  std::ifstream in(dump);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("id,x,y,z,vx,vy,vz"), std::string::npos);
  EXPECT_EQ(text.str().find("nan"), std::string::npos) << "the dump must hold the good state";
  EXPECT_NE(text.str().find(fmt::format("{:.17g}", good_x)), std::string::npos);
}

TEST(Invariants, MomentumLiquidAndBlowUpAreDetected) {
  testing::TempFile dir("unused", "");
  {
    Simulation sim = wet_pair();
    InvariantMonitor monitor(sim, {.dump = dir.dir() / "a.csv"});
    sim.mutable_particles().velocity[0].x *= 1.001;
    EXPECT_NE(failure_of(sim, monitor).find("momentum drifted"), std::string::npos);
  }
  {
    Simulation sim = wet_pair();
    InvariantMonitor monitor(sim, {.dump = dir.dir() / "b.csv"});
    sim.mutable_particles().liquid_volume[1] *= 1.0 + 1e-9;
    EXPECT_NE(failure_of(sim, monitor).find("total liquid changed"), std::string::npos);
  }
  {
    Simulation sim = wet_pair();
    InvariantMonitor monitor(sim, {.closed_system = false, .dump = dir.dir() / "c.csv"});
    sim.mutable_particles().velocity[1].x = 50.0;
    const std::string msg = failure_of(sim, monitor);
    EXPECT_NE(msg.find("blow-up"), std::string::npos) << msg;
    EXPECT_NE(msg.find("particle ids: 1"), std::string::npos) << msg;
  }
}

TEST(Invariants, CollideCheckFlagRunsClean) {
  const std::string example =
      std::string{PENDULAR_SOURCE_DIR} + "/examples/stokes-cradle-ss-3000cp.toml";
  for (const char* model : {"easo", "washino", "davis-og", "davis-pgt"}) {
    const auto r = testing::run_pendular("collide " + example + " --check --check-every 1 " +
                                         "--set model.name=" + model);
    EXPECT_EQ(r.exit_code, 0) << model << "\n" << r.output;
  }
}

TEST(Invariants, CollideCheckFailsACollisionThatGainsEnergy) {
  // A fixed step 35x the limit makes the dry contact give e = 3.7: with --check the point fails
  // (exit 1) instead of reporting a rebound.
  const auto r = testing::run_pendular(
      "collide --check --force --set run.time_step=1e-4 --set run.adaptive_time_step=false");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("gained energy: e = 3.69"), std::string::npos) << r.output;
  // The same collision at the checked step passes.
  EXPECT_EQ(testing::run_pendular("collide --check").exit_code, 0);
}

TEST(Invariants, ARestitutionAboveOneIsNeverReportedEvenWithoutCheck) {
  // --force lets a step too long for the contact run; the energy it gains is the integration's
  // error, so the point fails instead of giving e > 1.
  const auto r = testing::run_pendular(
      "collide --force --set contact.model=hooke --set contact.restitution=1 --set "
      "run.time_step=5e-6 --set run.adaptive_time_step=false");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("the collision gained energy: e = 1.00"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace pendular
