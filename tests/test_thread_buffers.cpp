// The pair loop's threads: a thread after the first buffers only the particles that an earlier
// thread's pairs may touch as well and adds the rest of its pairs to the store directly
// (list_pair_loop.hpp). Against one thread, 2, 3 and 4 threads give the same bridges and springs
// and forces, torques, films and bridge volumes equal to round-off, on a packing closed in z (the
// buffers span a layer of particles) and on one periodic in every direction (pairs across the
// periodic faces join the first and the last slots, so a buffer spans most of a range).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "pendular/liquid/film.hpp"
#include "pendular/liquid/nase_models.hpp"
#include "pendular/neighbor/domain.hpp"
#include "pendular/neighbor/list_pair_loop.hpp"
#include "test_support.hpp"

namespace pendular {
namespace {

constexpr double time_step = 1e-6;
constexpr double side = 10.3e-3;

struct Packing {
  ParticleStore particles;
  VerletList list;
  MaterialPairTable materials{{{2500.0, 1e7, 0.3}}, {{0.5}}};
};

/// 1500 wet spheres of radius 0.4-0.6 mm at random in a 10.3 mm cube (solid fraction ~0.75:
/// most neighbours overlap), random velocities and spins.
Packing make_packing(bool periodic_z) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto symmetric = [&](double scale) { return scale * (2.0 * unit(rng) - 1.0); };
  Packing pk;
  pk.materials.set_friction(0, 0, 0.5, 0.02);
  for (int k = 0; k < 1500; ++k) {
    ParticleInit init;
    init.position = {side * unit(rng), side * unit(rng), side * unit(rng)};
    init.velocity = {symmetric(0.1), symmetric(0.1), symmetric(0.1)};
    init.angular_velocity = {symmetric(50.0), symmetric(50.0), symmetric(50.0)};
    init.radius = 4e-4 + 2e-4 * unit(rng);
    init.density = 2500.0;
    init.liquid_volume = 0.01 * sphere_volume(init.radius);
    pk.particles.add(init);
  }
  const Domain domain{{0.0, 0.0, 0.0}, {side, side, side}, {true, true, periodic_z}};
  pk.list.build(pk.particles, domain, 1e-4, 1e-4);
  return pk;
}

/// The packing after the evaluations, and the largest buffer a thread after the first used,
/// relative to the particle count.
struct Evaluated {
  Packing packing;
  double largest_buffer_fraction = 0.0;
};

/// Three washino force evaluations on `threads` threads, moving the particles by v dt between
/// them (bridges form and rupture).
Evaluated evaluate(bool periodic_z, int threads) {
  Evaluated out{make_packing(periodic_z)};
  Packing& pk = out.packing;
  ParticleStore& p = pk.particles;
  NaseParameters params;
  params.liquid.viscosity = 0.1;
  params.liquid.surface_tension = 0.02;
  params.bridge_volume_fraction = 0.4;  // particles run short of liquid
  const WashinoModel model{params};
  ListLoopScratch scratch;
  for (int e = 0; e < 3; ++e) {
    std::fill(p.force.begin(), p.force.end(), Vec3{});
    std::fill(p.torque.begin(), p.torque.end(), Vec3{});
    accumulate_list_pair_forces(model, HertzContact{}, p, p.velocity, p.angular_velocity, pk.list,
                                pk.materials, time_step, 1e-4, true, threads, scratch,
                                [](std::size_t, std::size_t, std::size_t) {});
    for (const ThreadAccumulators& acc : scratch.threads)
      out.largest_buffer_fraction =
          std::max(out.largest_buffer_fraction,
                   static_cast<double>(acc.count) / static_cast<double>(p.size()));
    for (std::size_t q = 0; q < p.size(); ++q) p.position[q] += p.velocity[q] * 1e-3;
  }
  return out;
}

double largest_norm(const std::vector<Vec3>& v) {
  double largest = 0.0;
  for (const Vec3& x : v) largest = std::max(largest, norm(x));
  return largest;
}

void expect_threads_match_one(bool periodic_z) {
  const Evaluated one = evaluate(periodic_z, 1);
  const ParticleStore& a = one.packing.particles;
  ASSERT_GT(one.packing.list.pair_count(), parallel_pair_threshold);  // the team runs
  const double force_scale = largest_norm(a.force);
  const double torque_scale = largest_norm(a.torque);
  const double film_scale = 0.01 * sphere_volume(6e-4);
  for (int threads = 2; threads <= 4; ++threads) {
    SCOPED_TRACE(threads);
    const Evaluated many = evaluate(periodic_z, threads);
    const ParticleStore& b = many.packing.particles;
    EXPECT_GT(many.largest_buffer_fraction, 0.0);
    // A few layers of the 7 x 7 x 7 cells, not all particles as a buffer for every slot had.
    if (!periodic_z) {
      EXPECT_LT(many.largest_buffer_fraction, 0.5);
    }
    const VerletList& la = one.packing.list;
    const VerletList& lb = many.packing.list;
    ASSERT_EQ(la.pair_count(), lb.pair_count());
    std::size_t bridges = 0;
    for (std::size_t k = 0; k < la.pair_count(); ++k) {
      const PairState sa = la.state(k);
      const PairState sb = lb.state(k);
      // New bridges take from films that already differ by round-off.
      EXPECT_EQ(sa.bridge_formed, sb.bridge_formed);
      EXPECT_NEAR(sa.bridge_volume, sb.bridge_volume, 1e-12 * film_scale);
      EXPECT_EQ(sa.tangential_spring, sb.tangential_spring);
      bridges += sa.bridge_formed ? 1 : 0;
    }
    EXPECT_GT(bridges, 1000u);
    for (std::size_t q = 0; q < a.size(); ++q) {
      ASSERT_LT(norm(a.force[q] - b.force[q]), 1e-12 * force_scale) << q;
      ASSERT_LT(norm(a.torque[q] - b.torque[q]), 1e-12 * torque_scale) << q;
      ASSERT_NEAR(a.liquid_volume[q], b.liquid_volume[q], 1e-12 * film_scale) << q;
    }
  }
}

TEST(ThreadBuffers, ThreadsMatchOneThreadInAPackingClosedInZ) {
  expect_threads_match_one(false);
}

TEST(ThreadBuffers, ThreadsMatchOneThreadInAPeriodicPacking) {
  expect_threads_match_one(true);
}

}  // namespace
}  // namespace pendular
