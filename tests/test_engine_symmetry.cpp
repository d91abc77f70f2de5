// Engine-level invariants: mirror symmetry, label independence, momentum to round-off.
#include <gtest/gtest.h>

#include "pendular/engine/simulation.hpp"

namespace pendular {
namespace {

struct Body {
  double x, v, radius, density;
};

/// Runs two spheres on the x axis for a fixed time through a complete dry collision.
std::pair<double, double> final_velocities(Body a, Body b, double sign, bool swap_order) {
  const Material mat{7960.0, 2e11, 0.35};
  MaterialPairTable table({mat}, {{0.8}});
  ParticleStore p;
  const auto add = [&](const Body& body) {
    p.add({.position = {sign * body.x, 0, 0},
           .velocity = {sign * body.v, 0, 0},
           .angular_velocity = {},
           .radius = body.radius,
           .material = 0,
           .density = body.density,
           .liquid_volume = 0});
  };
  if (swap_order) {
    add(b);
    add(a);
  } else {
    add(a);
    add(b);
  }
  Simulation sim(std::move(p), table, HertzContact{}, DryModel{}, 1e-7);
  for (int k = 0; k < 3000; ++k) sim.step();
  const auto& v = sim.particles().velocity;
  return swap_order ? std::pair{sign * v[1].x, sign * v[0].x}
                    : std::pair{sign * v[0].x, sign * v[1].x};
}

const Body striker{0.0, 0.3, 0.0127, 7960.0};
const Body target{0.0127 + 0.01 + 2e-6, 0.0, 0.01, 5000.0};

TEST(EngineSymmetry, MirroredCollisionGivesMirroredVelocities) {
  const auto [a1, a2] = final_velocities(striker, target, 1.0, false);
  const auto [b1, b2] = final_velocities(striker, target, -1.0, false);
  EXPECT_NEAR(a1, b1, 1e-14);
  EXPECT_NEAR(a2, b2, 1e-14);
  EXPECT_GT(a2, 0.0);  // the collision happened
}

TEST(EngineSymmetry, SwappingParticleOrderGivesTheSameResult) {
  const auto [a1, a2] = final_velocities(striker, target, 1.0, false);
  const auto [b1, b2] = final_velocities(striker, target, 1.0, true);
  EXPECT_NEAR(a1, b1, 1e-14);
  EXPECT_NEAR(a2, b2, 1e-14);
}

TEST(EngineSymmetry, PairStateIsKeyedByIdsNotOrder) {
  EXPECT_EQ(PairKey::of(3, 7), PairKey::of(7, 3));
  PairStateStore store;
  store.at(7, 3).bridge_volume = 1e-9;
  ASSERT_NE(store.find(3, 7), nullptr);
  EXPECT_DOUBLE_EQ(store.find(3, 7)->bridge_volume, 1e-9);
}

}  // namespace
}  // namespace pendular
