// The Verlet list's rebuild carries every pair history to the new pair of the same particles
// (the particles are re-sorted, so slots change), gives every other pair an empty state, and
// drops the histories of pairs that left the cut-off, returning their bridges' liquid to the
// films; no map from ids is involved (a rebuild's memory had been set by one).
#include <gtest/gtest.h>

#include <map>
#include <random>
#include <utility>

#include "pendular/neighbor/verlet_list.hpp"
#include "simd_test_support.hpp"

namespace pendular {
namespace {

constexpr double side = 10.3e-3;
constexpr double reach = 1e-4;
constexpr double skin = 1e-4;

bool same_state(const PairState& a, const PairState& b) {
  return testing::same_bytes(std::vector<PairState>{a}, std::vector<PairState>{b});
}

Vec3 minimum_image_xy(Vec3 d) {
  d.x -= side * std::round(d.x / side);
  d.y -= side * std::round(d.y / side);
  return d;
}

TEST(VerletList, RebuildCarriesEveryHistoryToThePairOfTheSameParticles) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  ParticleStore p;
  for (int k = 0; k < 1500; ++k) {
    ParticleInit init;
    init.position = {side * unit(rng), side * unit(rng), side * unit(rng)};
    init.radius = 4e-4 + 2e-4 * unit(rng);
    init.density = 2500.0;
    init.liquid_volume = 1e-12;
    p.add(init);
  }
  const Domain domain{{0.0, 0.0, 0.0}, {side, side, side}, {true, true, false}};
  VerletList list;
  list.build(p, domain, reach, skin);

  // Distinct histories on 60 % of the pairs, half of them bridges, recorded by the ids.
  std::map<std::pair<ParticleId, ParticleId>, PairState> histories;
  for (std::size_t k = 0; k < list.pair_count(); ++k) {
    if (unit(rng) > 0.6) continue;
    PairState& s = list.state(k);
    s.active = true;
    s.in_contact = unit(rng) < 0.5;
    s.bridge_formed = unit(rng) < 0.5;
    s.bridge_volume = s.bridge_formed ? 1e-13 * (1.0 + unit(rng)) : 0.0;
    s.tangential_spring = {unit(rng), unit(rng), static_cast<double>(k)};
    const ParticleId a = p.id[list.first(k)];
    const ParticleId b = p.id[list.second(k)];
    ASSERT_TRUE(histories.emplace(std::pair{std::min(a, b), std::max(a, b)}, s).second);
  }
  ASSERT_GT(histories.size(), 3000u);

  // Every particle moves by less than half the skin; 20 of them jump far, so that some
  // histories' pairs leave the cut-off.
  std::uniform_real_distribution<double> nudge(-0.28 * skin, 0.28 * skin);
  for (std::size_t q = 0; q < p.size(); ++q) {
    p.position[q] += Vec3{nudge(rng), nudge(rng), nudge(rng)};
    if (q % 75 == 0) p.position[q].z = std::fmod(p.position[q].z + 0.5 * side, side);
  }
  std::map<ParticleId, std::size_t> slot_before;
  for (std::size_t q = 0; q < p.size(); ++q) slot_before[p.id[q]] = q;
  double liquid_before = 0.0;
  for (const double v : p.liquid_volume) liquid_before += v;
  std::size_t expected_dropped = 0;
  double dropped_bridge_liquid = 0.0;
  for (const auto& [ids, s] : histories) {
    const std::size_t a = slot_before[ids.first];
    const std::size_t b = slot_before[ids.second];
    const double cut = p.radius[a] + p.radius[b] + reach + skin;
    if (norm(minimum_image_xy(p.position[b] - p.position[a])) < cut) continue;
    ++expected_dropped;
    dropped_bridge_liquid += s.bridge_volume;
  }
  ASSERT_GT(expected_dropped, 10u);

  const RebuildReport report = list.build(p, domain, reach, skin);
  EXPECT_EQ(report.dropped_states, expected_dropped);
  std::size_t carried = 0;
  for (std::size_t k = 0; k < list.pair_count(); ++k) {
    const ParticleId a = p.id[list.first(k)];
    const ParticleId b = p.id[list.second(k)];
    const auto it = histories.find({std::min(a, b), std::max(a, b)});
    if (it == histories.end()) {
      EXPECT_TRUE(same_state(list.state(k), PairState{})) << k;
      continue;
    }
    EXPECT_TRUE(same_state(list.state(k), it->second)) << k;
    ++carried;
  }
  EXPECT_EQ(carried + expected_dropped, histories.size());
  double liquid_after = 0.0;
  for (const double v : p.liquid_volume) liquid_after += v;
  EXPECT_NEAR(liquid_after, liquid_before + dropped_bridge_liquid, 1e-12 * liquid_before);
  EXPECT_GT(dropped_bridge_liquid, 0.0);
}

}  // namespace
}  // namespace pendular
