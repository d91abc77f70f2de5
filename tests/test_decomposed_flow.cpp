// The decomposed engine on one process (engine/flow_distributed.cpp): its region is the whole
// domain and the periodic images are ghosts, so every pair across a periodic face goes through the
// ghost routes, the once-per-pair evaluation by the lower id and the return of the ghost's force,
// film change and rebound. It must follow the undivided engine to round-off (the sums run in
// another order), keep the liquid to 1e-12 and the momentum of a periodic gas to round-off. The
// same on several processes is tests/mpi_flow_test.cpp's.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "decomposed_run_checks.hpp"
#include "pendular/engine/flow_simulation.hpp"
#include "sheared_wet_bed.hpp"

namespace pendular {
namespace {

using namespace wet_bed;
using namespace decomposed_checks;

TEST(DecomposedFlow, OneProcessFollowsTheUndividedEngineDry) {
  const ModelSelection m = wet("dry", 0.0);
  FlowSimulation undivided = sheared_bed(m, 1);
  FlowSimulation decomposed = sheared_bed(m, 1, 1.02, &ProcessGroup::world());
  ASSERT_TRUE(decomposed.decomposed());
  ASSERT_GT(decomposed.particles().size(), decomposed.own_count());  // periodic images
  expect_same_run(undivided, decomposed, 1000);
}

// Bridges form and rupture across the periodic faces; with f = 0.9 and gaps beyond the bridge
// range, same-step formations over-draw films (shortages) during the run.
TEST(DecomposedFlow, OneProcessFollowsTheUndividedEngineWashinoWithShortages) {
  expect_bed_follows_the_undivided_engine(wet("washino", 0.9), 1, 1.12, 2000, true);
}

TEST(DecomposedFlow, OneProcessFollowsTheUndividedEngineEasoOnTwoThreads) {
  expect_bed_follows_the_undivided_engine(wet("easo", 0.05), 2, 1.02, 1000);
}

// The Davis rebound's impulses on a ghost travel back to its owner. (This bed is too violent
// for the model at this time step beyond ~600 steps, on either engine, and round-off grows
// fast in it: 300 steps, past the first rebounds.)
TEST(DecomposedFlow, OneProcessFollowsTheUndividedEngineDavisPgt) {
  expect_bed_follows_the_undivided_engine(wet("davis-pgt", 0.0), 1, 1.02, 300);
}

// A decomposed run's checkpoint holds the whole run in the one-process format: it continues
// a decomposed run and an undivided one alike, to round-off of the uninterrupted run (the list
// is rebuilt at the restart, so the pairs' order, and the sums', change).
// Spheres in the corner of one mesh hold a link per face: they follow the undivided engine.
TEST(DecomposedFlow, OneProcessFollowsTheUndividedEngineInAMeshCorner) {
  FlowSimulation undivided = corner_bed(wet("washino", 0.05), 1);
  FlowSimulation decomposed = corner_bed(wet("washino", 0.05), 1, &ProcessGroup::world());
  expect_same_run(undivided, decomposed, 3000);
  // The row along the corner touches both faces: links beside contact 0 with the mesh.
  std::size_t second_faces = 0;
  for (const auto& [key, state] : decomposed.wall_links(0))
    if (key.contact != 0 && state.in_contact) ++second_faces;
  EXPECT_GE(second_faces, 5U);
}

TEST(DecomposedFlow, CheckpointContinuesOnEitherEngine) {
  const ModelSelection m = wet("washino", 0.4);
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("pendular-decomposed-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / "checkpoint.bin";
  FlowSimulation uninterrupted = sheared_bed(m, 1);
  FlowSimulation writer = sheared_bed(m, 1, 1.02, &ProcessGroup::world());
  for (int k = 0; k < 700; ++k) {
    uninterrupted.step();
    writer.step();
  }
  writer.save_checkpoint(file, "tag");
  FlowSimulation decomposed = sheared_bed(m, 1, 1.02, &ProcessGroup::world());
  FlowSimulation undivided = sheared_bed(m, 1);
  EXPECT_EQ(decomposed.load_checkpoint(file), "tag");
  EXPECT_EQ(undivided.load_checkpoint(file), "tag");
  EXPECT_EQ(decomposed.step_count(), 700U);
  for (int k = 0; k < 700; ++k) {
    uninterrupted.step();
    decomposed.step();
    undivided.step();
  }
  const FlowStatistics a = uninterrupted.statistics();
  for (const FlowSimulation* sim : {&decomposed, &undivided}) {
    const FlowStatistics b = sim->statistics();
    EXPECT_LE(relative_difference(a.translational_energy, b.translational_energy), 1e-9);
    EXPECT_LE(relative_difference(a.bridge_liquid, b.bridge_liquid), 1e-9);
    EXPECT_LE(relative_difference(liquid(a), liquid(b)), 1e-12);
    EXPECT_EQ(a.contacts, b.contacts);
    EXPECT_EQ(a.bridges, b.bridges);
    EXPECT_EQ(a.wall_bridges, b.wall_bridges);
    EXPECT_EQ(sim->dropped_states(), 0U);
  }
  std::filesystem::remove_all(dir);
}

// The periodic gas of decomposed_run_checks.hpp, its periodic images as ghosts.
TEST(DecomposedFlow, PeriodicGasKeepsItsMomentum) {
  expect_periodic_gas_keeps_its_momentum();
}

}  // namespace
}  // namespace pendular
