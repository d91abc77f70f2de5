// Staged runs ([[stage]] tables): a stage's changes keep every bridge, history and film they do
// not end; the liquid balance stays exact through removed walls and deleted particles; a
// restart inside or across stages reproduces the uninterrupted run byte for byte; bad stages
// are refused naming the key.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>

#include "pendular/core/error.hpp"
#include "pendular/io/plot_support.hpp"
#include "pendular/scenario/scenario_run.hpp"
#include "pendular/scenario/scenario_setup.hpp"
#include "pendular/scenario/scenario_spec.hpp"
#include "pendular/scenario/stage_change.hpp"
#include "run_until.hpp"
#include "test_support.hpp"

namespace pendular {
namespace {

using testing::run_until;
using testing::slurp;
using testing::TempFile;

/// A wet column of 4 x 3 x 10 spheres behind a gate (a plane at x = 4.4 mm that the last
/// column touches), on a floor, periodic along y.
std::string column(const std::string& stages, const std::string& output = "out") {
  return R"(name = "column"
[domain]
lo = [0.0, 0.0, 0.0]
hi = [0.03, 0.004, 0.02]
periodic = [false, true, false]
[particles]
density = 2500.0
youngs_modulus = 1e7
friction = 0.5
[model]
name = "washino"
[liquid]
viscosity = 0.01
surface_tension = 0.02
[simulation]
time_step = 4e-6
steps = 3000
threads = 1
[output]
directory = ")" +
         output + R"("
vtk_interval = 0.004
series_interval = 0.0008
checkpoint_interval = 0.004
progress = false
[[wall]]
name = "floor"
type = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
[[wall]]
name = "back"
type = "plane"
point = [0.0, 0.0, 0.0]
normal = [1.0, 0.0, 0.0]
[[wall]]
name = "gate"
type = "plane"
point = [0.0044, 0.0, 0.0]
normal = [-1.0, 0.0, 0.0]
[[wall]]
name = "end"
type = "plane"
point = [0.03, 0.0, 0.0]
normal = [-1.0, 0.0, 0.0]
[[insert]]
method = "lattice"
lo = [0.0001, 0.0, 0.0001]
hi = [0.0044, 0.004, 0.012]
radius = 0.0005
gap_fraction = 0.1
jitter = 0.0
liquid_content = 0.01
)" + stages;
}

const std::string lift_gate = R"(
[[stage]]
name = "collapse"
steps = 6000
remove_walls = ["gate"]
)";

/// Every pair history of the run by its particles' ids, as bytes.
std::map<std::pair<ParticleId, ParticleId>, std::string> histories(const FlowSimulation& sim) {
  std::map<std::pair<ParticleId, ParticleId>, std::string> out;
  const VerletList& list = sim.neighbors();
  const ParticleStore& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t k = list.pairs_from(i); k < list.pairs_from(i + 1); ++k) {
      const PairState s = list.state(k);
      if (!s.active) continue;
      const ParticleId a = p.id[i];
      const ParticleId b = p.id[list.second(k)];
      out[{std::min(a, b), std::max(a, b)}] =
          std::string(reinterpret_cast<const char*>(&s), sizeof s);
    }
  }
  return out;
}

double conserved(const FlowStatistics& s) {
  return s.film_liquid + s.bridge_liquid + s.wall_bridge_liquid - s.wall_film_taken +
         s.removed_liquid;
}

// The stage changes gravity, the model's viscosity and the output, and removes a wall no
// particle reaches: every bridge, history, wall link and film is the same after the changes.
TEST(Stages, AStageChangeKeepsEveryBridgeAndHistory) {
  TempFile file("column.toml", column(R"(
[[stage]]
steps = 100
remove_walls = ["end"]
gravity = [0.0, 0.0, -5.0]
[stage.liquid]
viscosity = 0.02
[stage.output]
series_interval = 0.0004
)"));
  const ScenarioSpec spec = load_scenario(file.path());
  ASSERT_EQ(spec.stages.size(), 1u);
  EXPECT_EQ(spec.stages[0].first_step, 3000u);
  EXPECT_EQ(spec.steps, 3100u);
  FlowSimulation sim = make_flow_simulation(spec);
  while (sim.step_count() < spec.stages[0].first_step) sim.step();
  const FlowStatistics before = sim.statistics();
  const auto histories_before = histories(sim);
  const auto films = [](const FlowSimulation& run) {
    std::map<ParticleId, double> by_id;
    for (std::size_t k = 0; k < run.particles().size(); ++k)
      by_id[run.particles().id[k]] = run.particles().liquid_volume[k];
    return by_id;
  };
  const std::map<ParticleId, double> films_before = films(sim);
  ASSERT_GT(before.bridges, 50u);
  ASSERT_GT(before.wall_bridges, 0u);
  apply_stage(sim, spec, spec.stages[0], true);
  const FlowStatistics after = sim.statistics();
  EXPECT_EQ(after.bridges, before.bridges);
  EXPECT_EQ(after.contacts, before.contacts);
  EXPECT_EQ(after.wall_bridges, before.wall_bridges);
  EXPECT_EQ(after.wall_contacts, before.wall_contacts);
  EXPECT_EQ(after.bridge_liquid, before.bridge_liquid);
  EXPECT_EQ(after.wall_bridge_liquid, before.wall_bridge_liquid);
  EXPECT_EQ(after.film_liquid, before.film_liquid);
  EXPECT_EQ(after.wall_film_taken, before.wall_film_taken);
  EXPECT_EQ(histories(sim), histories_before);
  // The list was rebuilt (sorted) for the new model's reach: the films by id are the same.
  EXPECT_EQ(films(sim), films_before);
  EXPECT_EQ(sim.walls().size(), 3u);
  EXPECT_EQ(sim.settings().gravity.z, -5.0);
}

// Removing the gate ruptures its bridges (their liquid back to the particles and the gate's
// film): films + bridges - taken from the walls stays the same to 1e-12 through the collapse.
TEST(Stages, LiftingTheGateKeepsTheLiquidBalance) {
  TempFile file("column.toml", column(lift_gate));
  const ScenarioSpec spec = load_scenario(file.path());
  FlowSimulation sim = make_flow_simulation(spec);
  const double total = conserved(sim.statistics());
  while (sim.step_count() < spec.stages[0].first_step) sim.step();
  const FlowStatistics before = sim.statistics();
  apply_stage(sim, spec, spec.stages[0], true);
  const FlowStatistics after = sim.statistics();
  EXPECT_LT(after.wall_bridges, before.wall_bridges);  // the gate's are gone
  EXPECT_EQ(after.bridges, before.bridges);
  EXPECT_NEAR(conserved(after) / total, 1.0, 1e-12);
  double front_before = 0.0;
  for (const Vec3& x : sim.particles().position) front_before = std::max(front_before, x.x);
  while (sim.step_count() < spec.steps) sim.step();
  EXPECT_NEAR(conserved(sim.statistics()) / total, 1.0, 1e-12);
  double front = 0.0;
  for (const Vec3& x : sim.particles().position) front = std::max(front, x.x);
  EXPECT_GT(front, front_before + 0.001) << "the column spreads once the gate is gone";
}

TEST(Stages, DeletedParticlesTakeTheirLiquidIntoTheBalance) {
  TempFile file("column.toml", column(R"(
[[stage]]
steps = 200
[[stage.delete]]
region = "box"
lo = [0.0, 0.0, 0.006]
hi = [0.03, 0.004, 0.02]
)"));
  const ScenarioSpec spec = load_scenario(file.path());
  FlowSimulation sim = make_flow_simulation(spec);
  const double total = conserved(sim.statistics());
  while (sim.step_count() < spec.stages[0].first_step) sim.step();
  std::size_t above = 0;
  for (const Vec3& x : sim.particles().position) above += x.z >= 0.006 ? 1 : 0;
  const std::size_t n = sim.particles().size();
  ASSERT_GT(above, 10u);
  const StageChange change = apply_stage(sim, spec, spec.stages[0], true);
  EXPECT_EQ(change.deleted, above);
  EXPECT_EQ(sim.particles().size(), n - above);
  for (const Vec3& x : sim.particles().position) EXPECT_LT(x.z, 0.006);
  EXPECT_GT(sim.statistics().removed_liquid, 0.0);
  EXPECT_NEAR(conserved(sim.statistics()) / total, 1.0, 1e-12);
  while (sim.step_count() < spec.steps) sim.step();
  EXPECT_NEAR(conserved(sim.statistics()) / total, 1.0, 1e-12);
}

TEST(Stages, InsertedParticlesGetNewIdsAndKeepClearOfTheBed) {
  TempFile file("column.toml", column(R"(
[[stage]]
steps = 200
[[stage.insert]]
method = "random"
lo = [0.0, 0.0, 0.002]
hi = [0.0044, 0.004, 0.02]
radius = 0.0004
count = 20
liquid_content = 0.01
)"));
  const ScenarioSpec spec = load_scenario(file.path());
  FlowSimulation sim = make_flow_simulation(spec);
  while (sim.step_count() < spec.stages[0].first_step) sim.step();
  const std::size_t n = sim.particles().size();
  const ParticleId next = sim.particles().next_id();
  const double total = conserved(sim.statistics());
  const StageChange change = apply_stage(sim, spec, spec.stages[0], true);
  EXPECT_EQ(change.inserted, 20u);
  EXPECT_EQ(sim.particles().size(), n + 20);
  std::size_t fresh = 0;
  for (std::size_t k = 0; k < sim.particles().size(); ++k) {
    if (sim.particles().id[k] < next) continue;
    ++fresh;
    EXPECT_EQ(sim.particles().radius[k], 0.0004);
  }
  EXPECT_EQ(fresh, 20u);
  const double added = conserved(sim.statistics()) - total;
  EXPECT_NEAR(added / (20 * 0.01 * 4.0 / 3.0 * 3.141592653589793 * 0.0004 * 0.0004 * 0.0004), 1.0,
              1e-9);
  while (sim.step_count() < spec.steps) sim.step();
}

// A wall given a new velocity continues from where it was.
TEST(Stages, ANewWallMotionContinuesFromWhereTheWallIs) {
  TempFile file("column.toml", column(R"(
[[stage]]
steps = 500
[[stage.move]]
wall = "end"
velocity = [-0.01, 0.0, 0.0]
)"));
  const ScenarioSpec spec = load_scenario(file.path());
  FlowSimulation sim = make_flow_simulation(spec);
  while (sim.step_count() < spec.stages[0].first_step) sim.step();
  apply_stage(sim, spec, spec.stages[0], true);
  const auto& end = std::get<PlaneWall>(sim.walls()[3].shape);
  const double t0 = sim.time();
  EXPECT_NEAR(plane_point_at(end, t0).x, 0.03, 1e-15);
  EXPECT_NEAR(plane_point_at(end, t0 + 0.1).x, 0.03 - 0.001, 1e-15);
}

// Stopped inside the first stage, at a stage's end, and inside the second, the restarts write
// what the uninterrupted run writes, byte for byte.
TEST(Stages, RestartsInsideAndAcrossStagesReproduceTheUninterruptedRun) {
  TempFile file("column.toml", column(lift_gate + R"(
[[stage]]
steps = 400
gravity = [0.0, 0.0, -12.0]
[stage.output]
series_interval = 0.0004
[[stage.delete]]
region = "box"
lo = [0.02, 0.0, 0.0]
hi = [0.03, 0.004, 0.02]
)"));
  const auto straight_dir = file.dir() / "straight";
  ScenarioSpec straight =
      load_scenario(file.path(), {"output.directory=\"" + straight_dir.string() + "\""});
  ASSERT_FALSE(run_until(straight, 0, false).interrupted);
  for (const std::uint64_t stop : {1700ULL, 3000ULL, 4200ULL, 9000ULL}) {
    const auto dir = file.dir() / ("split-" + std::to_string(stop));
    const ScenarioSpec split =
        load_scenario(file.path(), {"output.directory=\"" + dir.string() + "\""});
    ASSERT_TRUE(run_until(split, stop, false).interrupted) << stop;
    ASSERT_FALSE(run_until(split, 0, true).interrupted) << stop;
    for (const char* name : {"checkpoint.bin", "series.csv", "particles.pvd",
                             "particles_0000009400.vtp", "particles_0000003000.vtp"}) {
      EXPECT_EQ(slurp(straight_dir / name), slurp(dir / name)) << name << " after stop " << stop;
    }
  }
  const auto summary = nlohmann::json::parse(slurp(straight_dir / "summary.json"));
  ASSERT_EQ(summary["stages"].size(), 3u);
  EXPECT_EQ(summary["stages"][2]["first_step"], 9000);
  EXPECT_EQ(summary["step_count"], 9400);
}

// The run length of the last stage may grow between a run and its restart; an earlier stage's
// may not (it places the later stages' starts).
TEST(Stages, OnlyTheLastStageMayBeLengthenedOnRestart) {
  TempFile file("column.toml", column(lift_gate));
  const ScenarioSpec spec = load_scenario(file.path());
  const ScenarioSpec longer = load_scenario(file.path(), {"stage[0].steps=6500"});
  const ScenarioSpec moved = load_scenario(file.path(), {"simulation.steps=2000"});
  EXPECT_EQ(spec.fingerprint, longer.fingerprint);
  EXPECT_NE(spec.fingerprint, moved.fingerprint);
}

// The console: a thermo line every output.thermo_interval (here 500 steps) from the start to
// the end, the stage's start announced, in a run that has no terminal for its bar.
TEST(Stages, TheConsoleShowsThermoLinesAndTheStagesStart) {
  TempFile file("column.toml", column(lift_gate));
  const auto r = testing::run_pendular(
      "run " + testing::quoted(file.path()) + " --set 'output.directory=\"" +
      (file.dir() / "out").string() + "\"' --set output.thermo_interval=0.002");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("step       time_s particles      kinetic_J  contacts   bridges"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("stage 'collapse' from step 3000: 0 particles inserted, 0 deleted"),
            std::string::npos)
      << r.output;
  std::size_t lines = 0;
  std::istringstream out(r.output);
  for (std::string line; std::getline(out, line);) {
    std::istringstream cells(line);
    std::uint64_t step = 0;
    if (cells >> step && step % 500 == 0) ++lines;
  }
  EXPECT_EQ(lines, 9000 / 500 + 1) << r.output;
  const auto quiet = testing::run_pendular("run " + testing::quoted(file.path()) +
                                           " --quiet --overwrite --set 'output.directory=\"" +
                                           (file.dir() / "out").string() + "\"'");
  EXPECT_EQ(quiet.output, "") << quiet.output;
}

// output.fields picks what the frames hold; by default the walls go beside them, as they are at
// each frame (the gate gone after the stage's start).
TEST(Stages, FramesHoldTheFieldsAskedForAndTheWallsAsTheyAre) {
  TempFile file("column.toml", column(lift_gate));
  const auto out = file.dir() / "out";
  const auto all = testing::run_pendular("run " + testing::quoted(file.path()) + " --quiet" +
                                         " --set 'output.directory=\"" + out.string() + "\"'");
  ASSERT_EQ(all.exit_code, 0) << all.output;
  const auto count_walls = [&](const std::string& frame) {
    const auto r = testing::run_command(
        "/usr/bin/python3 " PENDULAR_SOURCE_DIR "/tests/read_vtp.py " + (out / frame).string());
    EXPECT_EQ(r.exit_code, 0) << r.output;
    const auto j = nlohmann::json::parse(r.output);
    std::set<int> walls;
    for (const auto& w : j["cell_data"]["wall"]) walls.insert(w.get<int>());
    return walls.size();
  };
  EXPECT_EQ(count_walls("walls_0000000000.vtp"), 4U);
  EXPECT_EQ(count_walls("walls_0000009000.vtp"), 3U);
  const auto some = testing::run_pendular(
      "run " + testing::quoted(file.path()) + " --quiet --overwrite --set 'output.directory=\"" +
      out.string() + R"("' --set 'output.fields=["velocity", "capillary_force"]')");
  ASSERT_EQ(some.exit_code, 0) << some.output;
  EXPECT_FALSE(std::filesystem::exists(out / "walls_0000000000.vtp"));
  const auto frame =
      testing::run_command("/usr/bin/python3 " PENDULAR_SOURCE_DIR "/tests/read_vtp.py " +
                           (out / "particles_0000009000.vtp").string());
  const auto j = nlohmann::json::parse(frame.output);
  EXPECT_TRUE(j["point_data"].contains("velocity"));
  EXPECT_FALSE(j["point_data"].contains("force"));
  EXPECT_TRUE(j["cell_data"].contains("capillary_force"));
  EXPECT_FALSE(j["cell_data"].contains("bridge_volume"));
  const auto bad = testing::run_pendular("check " + testing::quoted(file.path()) +
                                         " --set 'output.fields=[\"colour\"]'");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("key 'output.fields': unknown field 'colour'"), std::string::npos)
      << bad.output;
}

// `run --help` lists the scenario keys as the readers ask for them, stages and pours included.
TEST(Stages, RunHelpListsTheScenarioKeys) {
  const auto r = testing::run_pendular("run --help");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* key : {"domain.periodic", "stage[].remove_walls", "stage[].move[].velocity",
                          "pour[].rate", "material_pair[].restitution", "wall[].velocity_table",
                          "wall[].oscillation_frequency", "output.fields", "output.thermo_interval",
                          "analysis.front_quantile", "insert[].striker_speed", "study.values"}) {
    EXPECT_NE(r.output.find(std::string{"  "} + key + " "), std::string::npos) << key;
  }
  EXPECT_NE(r.output.find("simulation.time_step                     real     default 1e-06        "
                          "valid (0, 1] s"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("pour[].method"), std::string::npos);
}

// --plot-size sets the analysis figure's size in px (the PNG's header says so).
TEST(Stages, PlotSizeSetsTheAnalysisFiguresSize) {
  if (!gnuplot_available()) GTEST_SKIP() << "no gnuplot";
  TempFile file("column.toml", column(lift_gate + "[analysis]\nkind = \"runout\"\n"));
  const auto out = file.dir() / "out";
  const auto r = testing::run_pendular("run " + testing::quoted(file.path()) +
                                       " --quiet --plot-size 1000x400 --set 'output.directory=\"" +
                                       out.string() + "\"'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string png = slurp(out / "runout.png");
  ASSERT_GT(png.size(), 24U);
  const auto be32 = [&](std::size_t at) {
    return (static_cast<std::uint32_t>(static_cast<unsigned char>(png[at])) << 24U) |
           (static_cast<std::uint32_t>(static_cast<unsigned char>(png[at + 1])) << 16U) |
           (static_cast<std::uint32_t>(static_cast<unsigned char>(png[at + 2])) << 8U) |
           static_cast<std::uint32_t>(static_cast<unsigned char>(png[at + 3]));
  };
  EXPECT_EQ(be32(16), 1000U);  // IHDR width
  EXPECT_EQ(be32(20), 400U);   // and height
  const auto bad =
      testing::run_pendular("run " + testing::quoted(file.path()) + " --plot-size 1000by400");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.output.find("expected WxH"), std::string::npos) << bad.output;
}

std::string error_of(const std::string& stages) {
  TempFile file("column.toml", column(stages));
  try {
    (void)load_scenario(file.path());
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Stages, BadStagesAreRefusedNamingTheKey) {
  EXPECT_NE(error_of("[[stage]]\nsteps = 10\nremove_walls = [\"door\"]\n")
                .find("key 'stage[0].remove_walls': no wall 'door' is there"),
            std::string::npos)
      << error_of("[[stage]]\nsteps = 10\nremove_walls = [\"door\"]\n");
  EXPECT_NE(error_of("[[stage]]\nsteps = 10\nduration = 0.1\n").find("give exactly one"),
            std::string::npos);
  EXPECT_NE(error_of("[[stage]]\nsteps = 10\n[stage.model]\nname = \"dry\"\n")
                .find("not the parts that decide what a pair remembers"),
            std::string::npos)
      << error_of("[[stage]]\nsteps = 10\n[stage.model]\nname = \"dry\"\n");
  EXPECT_NE(error_of("[[stage]]\nsteps = 10\n[stage.contact]\nrestitution = 0.9\n")
                .find("stage[0].contact.restitution"),
            std::string::npos);
  EXPECT_NE(error_of("[[stage]]\nsteps = 10\nshake = 1\n").find("shake"), std::string::npos);
  EXPECT_NE(error_of("[[stage]]\nsteps = 10\n[[stage.move]]\nwall = \"gate\"\n")
                .find("needs velocity or angular_velocity"),
            std::string::npos);
  // Removing the floor under gravity leaves nothing to stop the fall: refused before the run.
  TempFile file("column.toml", column("[[stage]]\nsteps = 10\nremove_walls = [\"floor\"]\n"));
  const ScenarioSpec spec = load_scenario(file.path());
  FlowSimulation sim = make_flow_simulation(spec);
  try {
    check_stage(spec, spec.stages[0], sim, false);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string{e.what()}.find("no wall covers"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pendular
