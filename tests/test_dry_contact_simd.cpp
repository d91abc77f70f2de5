// The vectorised dry Hertz-Mindlin kernel against the scalar pair loop it replaces: forces,
// torques and every pair state equal bit for bit over several evaluations of a dense random
// packing with sticking and sliding contacts, rolling resistance, spins at rest, pairs whose
// history ends, periodic images, one and two materials, and one and two threads; and a whole
// `pendular run` of the shipped settling bed (walls, insertion, output) gives the same files
// with the kernel and with PENDULAR_SIMD=0. Both instruction sets (AVX2, AVX-512) are compared
// where the processor has them, and so are a step's vectorised opening and closing passes
// (AVX-512), over a gas whose skin test triggers rebuilds.
#include <gtest/gtest.h>

#include <random>
#include <sstream>
#include <string>

#include "pendular/engine/flow_simulation.hpp"
#include "pendular/force/dry_contact_simd.hpp"
#include "pendular/neighbor/domain.hpp"
#include "pendular/neighbor/list_pair_loop.hpp"
#include "simd_test_support.hpp"
#include "test_support.hpp"

namespace pendular {
namespace {

using testing::processor_simd;
using testing::same_bytes;

constexpr double time_step = 1e-6;

struct Packing {
  ParticleStore particles;
  VerletList list;
  MaterialPairTable materials;
};

/// 1500 spheres of radius 0.4-0.6 mm placed at random in a periodic 10.3 mm cube (solid fraction
/// ~0.75, so most neighbours overlap; enough pairs for the loop to use two threads), random
/// velocities and spins, a fifth of them not spinning. Contacts start with random tangential
/// springs, a third of them past the Coulomb limit, and some pairs apart carry history that ends in
/// the first evaluation.
Packing make_packing(bool two_materials, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto symmetric = [&](double scale) { return scale * (2.0 * unit(rng) - 1.0); };
  Packing pk;
  const std::vector<Material> materials =
      two_materials ? std::vector<Material>{{2500.0, 1e7, 0.3}, {7800.0, 2e8, 0.28}}
                    : std::vector<Material>{{2500.0, 1e7, 0.3}};
  pk.materials = two_materials ? MaterialPairTable(materials, {{0.5, 0.7}, {0.7, 0.9}})
                               : MaterialPairTable(materials, {{0.5}});
  pk.materials.set_friction(0, 0, 0.5, 0.02);
  if (two_materials) {
    pk.materials.set_friction(0, 1, 0.0, 0.0);  // frictionless lanes beside frictional ones
    pk.materials.set_friction(1, 1, 0.3, 0.0);
  }
  constexpr double side = 10.3e-3;
  for (int k = 0; k < 1500; ++k) {
    ParticleInit init;
    init.position = {side * unit(rng), side * unit(rng), side * unit(rng)};
    init.velocity = {symmetric(0.1), symmetric(0.1), symmetric(0.1)};
    if (unit(rng) > 0.2)
      init.angular_velocity = {symmetric(50.0), symmetric(50.0), symmetric(50.0)};
    init.radius = 4e-4 + 2e-4 * unit(rng);
    init.material = two_materials && unit(rng) < 0.5 ? 1 : 0;
    init.density = materials[init.material].density;
    pk.particles.add(init);
  }
  const Domain domain{{0.0, 0.0, 0.0}, {side, side, side}, {true, true, true}};
  pk.list.build(pk.particles, domain, 0.0, 1e-4);
  for (std::size_t k = 0; k < pk.list.pair_count(); ++k) {
    const ParticleStore& p = pk.particles;
    const std::uint32_t i = pk.list.first(k);
    const std::uint32_t j = pk.list.second(k);
    const Vec3 d = p.position[j] + pk.list.shift(k) - p.position[i];
    const double gap = norm(d) - p.radius[i] - p.radius[j];
    PairState s = pk.list.state(k);
    if (gap < 0.0) {
      s.active = unit(rng) < 0.8;
      const double size = unit(rng) < 0.3 ? 1e-4 : 1e-7;  // the large ones slide
      if (s.active) s.tangential_spring = {symmetric(size), symmetric(size), symmetric(size)};
    } else if (unit(rng) < 0.3) {
      s.active = true;
      s.in_contact = true;
      s.ever_touched = true;
    }
    pk.list.set_state(k, s);
  }
  return pk;
}

/// `evaluations` force evaluations, moving the particles by v dt between them.
void evaluate(Packing& pk, DryContactSimd simd, int threads, int evaluations) {
  set_dry_contact_simd_limit(simd);
  ListLoopScratch scratch;
  ParticleStore& p = pk.particles;
  for (int e = 0; e < evaluations; ++e) {
    std::fill(p.force.begin(), p.force.end(), Vec3{});
    std::fill(p.torque.begin(), p.torque.end(), Vec3{});
    accumulate_list_pair_forces(DryModel{}, HertzContact{}, p, p.velocity, p.angular_velocity,
                                pk.list, pk.materials, time_step, 0.0, false, threads, scratch,
                                [](std::size_t, std::size_t, std::size_t) {});
    if (e + 1 < evaluations)
      for (std::size_t q = 0; q < p.size(); ++q) p.position[q] += p.velocity[q] * time_step;
  }
  set_dry_contact_simd_limit(DryContactSimd::avx512);
}

void expect_kernel_matches_scalar_loop(DryContactSimd simd, bool two_materials, int threads) {
  if (processor_simd() < simd) GTEST_SKIP() << "this processor lacks the instruction set";
  const Packing start = make_packing(two_materials, 42);
  Packing scalar = start;
  Packing vector = start;
  evaluate(scalar, DryContactSimd::none, threads, 3);
  evaluate(vector, simd, threads, 3);
  const ParticleStore& a = scalar.particles;
  const ParticleStore& b = vector.particles;
  EXPECT_TRUE(same_bytes(a.force, b.force));
  EXPECT_TRUE(same_bytes(a.torque, b.torque));
  EXPECT_TRUE(same_bytes(scalar.list.snapshot().state_values, vector.list.snapshot().state_values));
  EXPECT_TRUE(same_bytes(scalar.list.snapshot().state_flags, vector.list.snapshot().state_flags));
  // The packing exercises what it should: many contacts, sliding ones, ended histories.
  std::size_t contacts = 0;
  std::size_t sliding = 0;
  std::size_t ended = 0;
  for (std::size_t k = 0; k < scalar.list.pair_count(); ++k) {
    const PairState& s = scalar.list.state(k);
    contacts += s.in_contact ? 1 : 0;
    ended += !s.active && start.list.state(k).active ? 1 : 0;
    sliding += s.in_contact && norm(s.tangential_spring) > 1e-5 ? 1 : 0;
  }
  EXPECT_GT(scalar.list.pair_count(), 4096u);  // two threads take part
  EXPECT_GT(contacts, 1500u);
  EXPECT_GT(sliding, 30u);
  EXPECT_GT(ended, 10u);
}

TEST(DryContactSimd, Avx2EqualsTheScalarLoopBitForBitWithOneMaterial) {
  expect_kernel_matches_scalar_loop(DryContactSimd::avx2, false, 1);
}

TEST(DryContactSimd, Avx2EqualsTheScalarLoopBitForBitWithTwoMaterials) {
  expect_kernel_matches_scalar_loop(DryContactSimd::avx2, true, 1);
}

TEST(DryContactSimd, Avx2EqualsTheScalarLoopBitForBitOnTwoThreads) {
  expect_kernel_matches_scalar_loop(DryContactSimd::avx2, true, 2);
}

TEST(DryContactSimd, Avx512EqualsTheScalarLoopBitForBitWithOneMaterial) {
  expect_kernel_matches_scalar_loop(DryContactSimd::avx512, false, 1);
}

TEST(DryContactSimd, Avx512EqualsTheScalarLoopBitForBitWithTwoMaterials) {
  expect_kernel_matches_scalar_loop(DryContactSimd::avx512, true, 1);
}

TEST(DryContactSimd, Avx512EqualsTheScalarLoopBitForBitOnTwoThreads) {
  expect_kernel_matches_scalar_loop(DryContactSimd::avx512, true, 2);
}

/// `steps` steps of a dense frictional gas of 9^3 spheres (not a whole number of the vector
/// passes' blocks) in a periodic box, with the kernel and the passes capped at `simd`.
FlowSimulation run_gas(DryContactSimd simd, int steps) {
  set_dry_contact_simd_limit(simd);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal(0.0, 0.3);
  constexpr double diameter = 1e-3;
  constexpr double spacing = 1.05 * diameter;
  constexpr int side = 9;
  ParticleStore p;
  for (int z = 0; z < side; ++z) {
    for (int y = 0; y < side; ++y) {
      for (int x = 0; x < side; ++x) {
        ParticleInit init;
        init.position = {(x + 0.5) * spacing, (y + 0.5) * spacing, (z + 0.5) * spacing};
        init.velocity = {normal(rng), normal(rng), normal(rng)};
        init.angular_velocity = {1e3 * normal(rng), 1e3 * normal(rng), 1e3 * normal(rng)};
        init.radius = 0.5 * diameter * (1.0 + 0.05 * normal(rng));
        init.density = 2500.0;
        p.add(init);
      }
    }
  }
  MaterialPairTable materials({{2500.0, 1e7, 0.3}}, {{0.5}});
  materials.set_friction(0, 0, 0.5, 0.01);
  FlowSettings settings;
  settings.domain = {
      {0.0, 0.0, 0.0}, {side * spacing, side * spacing, side * spacing}, {true, true, true}};
  settings.gravity = {0.0, 0.0, -9.81};
  settings.time_step = 2e-7;
  settings.skin = 0.1 * diameter;
  FlowSimulation sim(std::move(p), materials, HertzContact{}, DryModel{}, {}, settings);
  for (int k = 0; k < steps; ++k) sim.step();
  set_dry_contact_simd_limit(DryContactSimd::avx512);
  return sim;
}

TEST(VerletPassesSimd, EqualTheScalarPassesBitForBit) {
  if (processor_simd() < DryContactSimd::avx512) GTEST_SKIP() << "no AVX-512F on this processor";
  const FlowSimulation scalar = run_gas(DryContactSimd::none, 3000);
  const FlowSimulation vector = run_gas(DryContactSimd::avx512, 3000);
  const ParticleStore& a = scalar.particles();
  const ParticleStore& b = vector.particles();
  ASSERT_EQ(a.size() % verlet_pass_block, 1u);  // the scalar tail runs too
  EXPECT_TRUE(same_bytes(a.position, b.position));
  EXPECT_TRUE(same_bytes(a.velocity, b.velocity));
  EXPECT_TRUE(same_bytes(a.angular_velocity, b.angular_velocity));
  EXPECT_TRUE(same_bytes(a.force, b.force));
  EXPECT_TRUE(same_bytes(a.torque, b.torque));
  // The skin test decided the same rebuilds, and there were several.
  EXPECT_EQ(scalar.neighbors().build_count(), vector.neighbors().build_count());
  EXPECT_GT(scalar.neighbors().build_count(), 3u);
  EXPECT_GT(scalar.statistics().contacts, 100u);
}

TEST(DryContactSimd, SettlingBedRunWritesTheSameFilesAsTheScalarLoop) {
  if (processor_simd() == DryContactSimd::none) GTEST_SKIP() << "no AVX2 on this processor";
  // 6000 steps of the shipped example: its 1200 spheres land on the floor and on each other.
  testing::TempFile marker("x", "");
  const auto run = [&](const std::string& environment, const std::string& name) {
    const auto out = marker.dir() / name;
    const auto r = testing::run_command(
        environment + std::string{PENDULAR_BINARY} + " run " + PENDULAR_SOURCE_DIR +
        "/examples/scenarios/settling-bed.toml --quiet --set simulation.steps=6000 --set "
        "'output.directory=\"" +
        out.string() + "\"'");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return out;
  };
  // The processor's best set, AVX2 at most (the same where AVX2 is the best) and none.
  const auto vector = run("", "vector");
  const auto avx2 = run("PENDULAR_SIMD=avx2 ", "avx2");
  const auto scalar = run("PENDULAR_SIMD=0 ", "scalar");
  for (const char* file : {"checkpoint.bin", "series.csv", "particles_0000006000.vtp"}) {
    const std::string a = testing::slurp(vector / file);
    EXPECT_FALSE(a.empty()) << file;
    EXPECT_TRUE(a == testing::slurp(scalar / file)) << file;
    EXPECT_TRUE(a == testing::slurp(avx2 / file)) << file;
  }
  // The run has contacts to compare: the last row's contact count (column 7) is in the hundreds.
  const std::string series = testing::slurp(vector / "series.csv");
  const std::string last = series.substr(series.rfind('\n', series.size() - 2) + 1);
  std::stringstream row(last);
  std::string cell;
  for (int column = 0; column < 7; ++column) std::getline(row, cell, ',');
  EXPECT_GT(std::stoi(cell), 200) << last;
}

}  // namespace
}  // namespace pendular
