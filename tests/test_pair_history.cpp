// The pair history as the parts declare it: a pair packed on its own and unpacked gives the same
// fields back, every preset's and every composition's layout is what its parts declare, and no
// composition keeps two fields that share storage.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "pendular/core/pair_history.hpp"
#include "pendular/liquid/pair_model.hpp"
#include "pendular/liquid/parts/registry.hpp"
#include "pendular/setup/model_setup.hpp"

namespace pendular {
namespace {

PairState random_state(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> real(-1.0, 1.0);
  std::bernoulli_distribution coin(0.5);
  PairState s;
  for (bool* b : {&s.active, &s.in_contact, &s.ever_touched, &s.bridge_formed, &s.rebounded,
                  &s.has_previous_margin})
    *b = coin(rng);
  s.bridge_volume = real(rng);
  s.previous_margin = real(rng);
  s.tangential_spring = {real(rng), real(rng), real(rng)};
  return s;
}

HistoryLayout layout_of(const AnyPairModel& model) {
  return std::visit([](const auto& m) { return m.history_layout(); }, model);
}

TEST(PairHistory, PackedPairUnpacksToTheSameFields) {
  std::mt19937_64 rng(3);
  for (const std::string_view name : pair_model_names()) {
    AnyPairModel model;
    ASSERT_TRUE(make_pair_model(name, model));
    const HistoryLayout layout = layout_of(model).packed();
    for (int trial = 0; trial < 50; ++trial) {
      const PairState s = random_state(rng);
      std::vector<std::byte> bytes(layout.packed_size());
      pack_history(layout, s, bytes);
      const PairState back = unpack_history(layout, bytes);
      const PairState empty{};
      const auto same = [&](HistoryField f, auto member) {
        EXPECT_EQ(back.*member, layout.has(f) ? s.*member : empty.*member)
            << name << " " << info(f).name;
      };
      same(HistoryField::active, &PairState::active);
      same(HistoryField::in_contact, &PairState::in_contact);
      same(HistoryField::ever_touched, &PairState::ever_touched);
      same(HistoryField::bridge_formed, &PairState::bridge_formed);
      same(HistoryField::rebounded, &PairState::rebounded);
      same(HistoryField::has_previous_margin, &PairState::has_previous_margin);
      same(HistoryField::bridge_volume, &PairState::bridge_volume);
      same(HistoryField::tangential_spring, &PairState::tangential_spring);
      if (layout.has(HistoryField::previous_margin)) {
        EXPECT_EQ(back.previous_margin, s.previous_margin);
      }
      EXPECT_FALSE(back.capillary_term_cached);  // caches and transients are rebuilt
      EXPECT_FALSE(back.bridge_formed_now);
    }
  }
}

TEST(PairHistory, PresetsKeepWhatTheirPartsDeclare) {
  const auto size_of = [](std::string_view name) {
    AnyPairModel model;
    EXPECT_TRUE(make_pair_model(name, model));
    return layout_of(model).packed_size();
  };
  // A flag byte, then the doubles: the spring (3), a bridge volume, a rebound margin.
  EXPECT_EQ(size_of("dry"), 1 + 3 * sizeof(double));
  EXPECT_EQ(size_of("easo"), 1 + 4 * sizeof(double));
  EXPECT_EQ(size_of("washino"), 1 + 4 * sizeof(double));
  EXPECT_EQ(size_of("davis-og"), 1 + 4 * sizeof(double));
  EXPECT_EQ(size_of("davis-pgt"), 1 + 4 * sizeof(double));
  AnyPairModel washino;
  ASSERT_TRUE(make_pair_model("washino", washino));
  EXPECT_EQ(layout_of(washino).names(),
            "active,in_contact,ever_touched,bridge_formed,bridge_volume,tangential_spring");
  std::string unknown;
  const auto parsed = HistoryLayout::parse(layout_of(washino).names(), unknown);
  ASSERT_TRUE(parsed.has_value());
  EXPECT_EQ(*parsed, layout_of(washino).packed());
  EXPECT_FALSE(HistoryLayout::parse("active,bridge_colour", unknown).has_value());
  EXPECT_EQ(unknown, "bridge_colour");
}

// Every composition of registered parts that the model setup accepts: its layout holds each
// part's declared fields and never two that share storage (the capillary cache goes unused
// under a gap rebound, whose margin takes its bytes).
TEST(PairHistory, EveryCompositionKeepsItsPartsFieldsWithoutSharedStorage) {
  std::vector<std::string_view> names[5];
  for_each_part(LubricationParts{}, [&]<class Part>() { names[0].push_back(Part::name); });
  for_each_part(ReboundParts{}, [&]<class Part>() { names[1].push_back(Part::name); });
  for_each_part(BridgeParts{}, [&]<class Part>() { names[2].push_back(Part::name); });
  for_each_part(CapillaryParts{}, [&]<class Part>() { names[3].push_back(Part::name); });
  for_each_part(TangentialParts{}, [&]<class Part>() { names[4].push_back(Part::name); });
  int built = 0;
  for (const auto lubrication : names[0])
    for (const auto rebound : names[1])
      for (const auto bridge : names[2])
        for (const auto capillary : names[3])
          for (const auto tangential : names[4]) {
            ModelSelection s;
            s.pair_model = "dry";
            s.lubrication = lubrication;
            s.rebound = rebound;
            s.bridge_volume = bridge;
            s.capillary = capillary;
            s.tangential = tangential;
            if (composition_problem(s.parts())) continue;
            const HistoryLayout layout = layout_of(make_pair_model(s));
            SCOPED_TRACE(s.label());
            EXPECT_FALSE(layout.shares_storage());
            EXPECT_TRUE(layout.has(HistoryField::tangential_spring));
            EXPECT_EQ(layout.has(HistoryField::bridge_volume), bridge != "none");
            EXPECT_EQ(layout.has(HistoryField::previous_margin), rebound != "contact");
            ++built;
          }
  EXPECT_GT(built, 50);
}

}  // namespace
}  // namespace pendular
