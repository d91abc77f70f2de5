// The decomposed engine on several processes (engine/flow_distributed.cpp), run under the MPI
// launcher on 1 to 4 processes (tests/CMakeLists.txt, MPI.DecomposedFlow*): each process also
// runs the undivided engine on the whole bed, and the decomposed run must follow it to round-off
// (statistics within 1e-9 relative, the same contact and bridge counts, shortages and no lost
// history), keep the liquid to 1e-12 and the momentum of a periodic gas to round-off, and repeat
// itself bit for bit.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <vector>

#include "decomposed_run_checks.hpp"
#include "pendular/engine/flow_simulation.hpp"
#include "sheared_wet_bed.hpp"

namespace pendular {
namespace {

using namespace wet_bed;
using namespace decomposed_checks;

const ProcessGroup* world() {
  return &ProcessGroup::world();
}

TEST(DecomposedFlowMpi, FollowsTheUndividedEngineDry) {
  expect_bed_follows_the_undivided_engine(wet("dry", 0.0), 1, 1.02, 1000);
}

TEST(DecomposedFlowMpi, FollowsTheUndividedEngineWashinoWithShortages) {
  expect_bed_follows_the_undivided_engine(wet("washino", 0.9), 1, 1.12, 2000);
}

// Two threads in each process where the processes leave them a core.
TEST(DecomposedFlowMpi, FollowsTheUndividedEngineEasoOnTwoThreads) {
  const int threads = ProcessGroup::world().size() <= 2 ? 2 : 1;
  expect_bed_follows_the_undivided_engine(wet("easo", 0.05), threads, 1.02, 1000);
}

TEST(DecomposedFlowMpi, FollowsTheUndividedEngineDavisPgt) {
  expect_bed_follows_the_undivided_engine(wet("davis-pgt", 0.0), 1, 1.02, 300);
}

// A fixed process and thread count repeats itself bit for bit.
// Spheres in the corner of one mesh hold a link per face, which migrate with them.
TEST(DecomposedFlowMpi, FollowsTheUndividedEngineInAMeshCorner) {
  FlowSimulation undivided = corner_bed(wet("washino", 0.05), 1);
  FlowSimulation decomposed = corner_bed(wet("washino", 0.05), 1, world());
  expect_same_run(undivided, decomposed, 3000);
}

TEST(DecomposedFlowMpi, RepeatsItselfBitForBit) {
  const ModelSelection m = wet("washino", 0.4);
  FlowSimulation first = sheared_bed(m, 1, 1.02, world());
  FlowSimulation second = sheared_bed(m, 1, 1.02, world());
  for (int k = 0; k < 600; ++k) {
    first.step();
    second.step();
  }
  const FlowStatistics a = first.statistics();
  const FlowStatistics b = second.statistics();
  EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0);
}

// A stage's or a pour's change, made on the whole run (change_whole_run): particles deleted
// with their bridges and others added in the hole, and the decomposed run still follows the
// undivided engine, which makes the same change on itself.
TEST(DecomposedFlowMpi, FollowsTheUndividedEngineThroughAChangeOfTheWholeRun) {
  const ModelSelection m = wet("washino", 0.4);
  FlowSimulation undivided = sheared_bed(m, 1, 1.02);
  FlowSimulation decomposed = sheared_bed(m, 1, 1.02, world());
  expect_same_run(undivided, decomposed, 300);
  const double a = 1.02 * diameter;
  const auto change = [&](FlowSimulation& whole) {
    const ParticleStore& p = whole.particles();
    std::vector<bool> remove(p.size(), false);
    for (std::size_t k = 0; k < p.size(); ++k) {
      const Vec3& x = p.position[k];
      remove[k] = x.x < 3 * a && x.y < 3 * a && x.z > 7.5 * a && x.z < 12.5 * a;
    }
    const std::uint64_t removed = whole.remove_particles(remove);
    std::vector<ParticleInit> added;
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j)
        added.push_back(wet_sphere({(0.75 + 1.5 * i) * a, (0.75 + 1.5 * j) * a, 10 * a},
                                   0.01 * sphere_volume(radius)));
    whole.add_particles(added);
    return std::vector<std::uint64_t>{removed, added.size(), whole.particle_count()};
  };
  const std::vector<std::uint64_t> here = undivided.change_whole_run(change);
  const std::vector<std::uint64_t> there = decomposed.change_whole_run(change);
  EXPECT_EQ(here, there);
  EXPECT_GE(here.at(0), 30U);
  EXPECT_EQ(decomposed.particle_count(), here.at(2));
  // The statistics are collective: both engines' on every process.
  const FlowStatistics after_here = undivided.statistics();
  const FlowStatistics after_there = decomposed.statistics();
  EXPECT_GT(after_here.removed_liquid, 0.0);
  EXPECT_LE(relative_difference(after_here.removed_liquid, after_there.removed_liquid), 1e-12);
  expect_same_run(undivided, decomposed, 400);
}

// Regions cut by measured time: the cuts follow timing, the physics does not.
TEST(DecomposedFlowMpi, FollowsTheUndividedEngineWhenCutByMeasuredTime) {
  const ModelSelection m = wet("washino", 0.4);
  FlowSimulation undivided = sheared_bed(m, 1, 1.02);
  FlowSimulation decomposed = sheared_bed(m, 1, 1.02, world(), true);
  expect_same_run(undivided, decomposed, 1500);
}

TEST(DecomposedFlowMpi, PeriodicGasKeepsItsMomentum) {
  expect_periodic_gas_keeps_its_momentum();
}

}  // namespace
}  // namespace pendular
