// Properties every pair model must have, checked over every preset and over compositions that
// contain every registered part (built from the registry, so a new part is tested as soon as it
// is registered): mirror symmetry, Newton's third law and momentum, liquid conservation, no force
// beyond the declared range, and continuity of the parts that do not end at an event.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "pendular/contact/hertz.hpp"
#include "pendular/contact/material.hpp"
#include "pendular/core/error.hpp"
#include "pendular/force/pair_kernel.hpp"
#include "pendular/liquid/pair_model.hpp"
#include "pendular/setup/model_setup.hpp"

namespace pendular {
namespace {

struct Case {
  std::string label;  ///< stable test name
  ModelSelection selection;
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.label;
}

ModelSelection base_selection() {
  ModelSelection s;
  s.nase.liquid = {0.5, 0.02, 0.2};  // mu, gamma, theta (rad)
  s.nase.min_separation_ratio = 1e-3;
  s.fixed_gap.min_gap_ratio = 0.2;
  s.glass_transition.glass_transition_pressure = 5e6;
  return s;
}

std::string test_name(std::string text) {
  for (char& c : text) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return text;
}

/// Every preset, and for every registered part a composition holding it (washino's parts
/// around it, a bridge added where the part needs one, the bridge made washino where a gap
/// rebound would keep an easo bridge from forming).
std::vector<Case> cases() {
  std::vector<Case> out;
  for (std::string_view name : pair_model_names()) {
    ModelSelection s = base_selection();
    s.pair_model = name;
    out.push_back({test_name(std::string{name}), s});
  }
  const auto add = [&](std::string_view slot, std::string_view part) {
    ModelSelection s = base_selection();
    s.pair_model = "washino";
    if (slot == "lubrication") s.lubrication = part;
    if (slot == "rebound") s.rebound = part;
    if (slot == "bridge") s.bridge_volume = part;
    if (slot == "capillary") s.capillary = part;
    if (slot == "tangential") s.tangential = part;
    if (slot == "bridge" && part == "none") {
      s.lubrication = "davis";
      s.capillary = "none";
      s.tangential = "none";
    }
    if (slot == "capillary" && part == "none") s.nase.capillary = false;
    if (slot == "lubrication" && part == "none") s.tangential = "none";
    if (slot == "rebound" && part != "contact") s.lubrication = "davis";
    out.push_back({test_name(fmt::format("{}_{}", slot, part)), s});
  };
  for_each_part(LubricationParts{}, [&]<class P>() { add("lubrication", P::name); });
  for_each_part(ReboundParts{}, [&]<class P>() { add("rebound", P::name); });
  for_each_part(BridgeParts{}, [&]<class P>() { add("bridge", P::name); });
  for_each_part(CapillaryParts{}, [&]<class P>() { add("capillary", P::name); });
  for_each_part(TangentialParts{}, [&]<class P>() { add("tangential", P::name); });
  // The paper's best model with cohesion, and one with every slot away from a preset.
  ModelSelection best = base_selection();
  best.pair_model = "davis-pgt";
  best.capillary = "rabinovich";
  best.bridge_volume = "washino";
  out.push_back({"davis_pgt_rabinovich_washino", best});
  ModelSelection mixed = base_selection();
  mixed.pair_model = "dry";
  mixed.lubrication = "nase";
  mixed.rebound = "glass-transition";
  mixed.bridge_volume = "washino";
  mixed.capillary = "mikami";
  mixed.tangential = "lubrication";
  out.push_back({"nase_glass_transition_washino_mikami", mixed});
  return out;
}

class ModelParts : public ::testing::TestWithParam<Case> {
 protected:
  AnyPairModel model = make_pair_model(GetParam().selection);
  HertzContact law;
  PairMaterial material = [] {
    const Material steel{7960.0, 2e11, 0.3};
    const MaterialPairTable table({steel, steel}, {{0.9, 0.9}, {0.9, 0.9}});
    PairMaterial m = table.of(0, 1);
    m.friction = 0.3;
    return m;
  }();

  static constexpr double r_i = 1e-3;
  static constexpr double r_j = 1.5e-3;
  static constexpr double m_i = 3.3e-5;
  static constexpr double m_j = 1.1e-4;
  double film_i = film_volume(r_i, 2e-5);
  double film_j = film_volume(r_j, 3e-5);

  /// The pair (i, j) at `gap`, approaching at `speed`, with some sliding.
  [[nodiscard]] PairGeometry geometry(double gap, double speed, bool swapped = false) const {
    const Vec3 normal{0.6, 0.0, 0.8};
    const Vec3 x_i{0.01, 0.02, 0.03};
    const Vec3 x_j = x_i + normal * (r_i + r_j + gap);
    const Vec3 v_i = normal * (0.5 * speed) + Vec3{0.0, 0.01, 0.0};
    const Vec3 v_j = normal * (-0.5 * speed);
    PairGeometry g = swapped ? make_pair_geometry(x_j, x_i, v_j, v_i, r_j, r_i, m_j, m_i)
                             : make_pair_geometry(x_i, x_j, v_i, v_j, r_i, r_j, m_i, m_j);
    set_contact_roots(g);
    return g;
  }

  struct Evaluated {
    PairResponse response;
    PairForces forces;
    PairState state;
    double film_i = 0.0;
    double film_j = 0.0;
  };
  /// One evaluation of a pair with `state`, through the engine's pair kernel.
  Evaluated evaluate(const PairGeometry& g, PairState state, bool swapped = false, double dt = 1e-8,
                     const KnownFilmThickness& known_i = {},
                     const KnownFilmThickness& known_j = {}) const {
    Evaluated e;
    e.film_i = swapped ? film_j : film_i;
    e.film_j = swapped ? film_i : film_j;
    PairLiquid liquid{e.film_i, e.film_j, known_i, known_j};
    Vec3 rolling;
    e.response = std::visit(
        [&](const auto& m) {
          return evaluate_pair(m, law, g, material, state, liquid, {}, dt, rolling);
        },
        model);
    e.forces = pair_forces(g, e.response, rolling);
    e.state = state;
    return e;
  }
  [[nodiscard]] double interaction_range(const PairGeometry& g) const {
    double a = film_i;
    double b = film_j;
    const PairLiquid liquid{a, b};
    return std::visit([&](const auto& m) { return m.interaction_range(g, liquid); }, model);
  }
  [[nodiscard]] CompositionTraits traits() const {
    return std::visit([](const auto& m) { return m.traits(); }, model);
  }
};

double relative_difference(const Vec3& a, const Vec3& b) {
  const double scale = std::max({norm(a), norm(b), 1e-300});
  return norm(a - b) / scale;
}

TEST_P(ModelParts, SwappingTheParticlesMirrorsTheResponse) {
  // In contact, inside the films, and apart within a bridge's reach; each from a fresh pair and
  // from one holding a bridge.
  for (const double gap : {-1e-6, 1e-6, 1.5e-5, 3e-5}) {
    for (const double speed : {0.05, -0.05}) {
      const Evaluated a = evaluate(geometry(gap, speed), {});
      const Evaluated b = evaluate(geometry(gap, speed, true), {}, true);
      EXPECT_LE(relative_difference(a.forces.on_i, b.forces.on_i * -1.0), 1e-12)
          << "gap " << gap << " speed " << speed;
      EXPECT_NEAR(a.response.normal_total(), b.response.normal_total(),
                  1e-12 * std::abs(a.response.normal_total()) + 1e-300);
      EXPECT_EQ(a.state.bridge_formed, b.state.bridge_formed);
      EXPECT_NEAR(a.state.bridge_volume, b.state.bridge_volume, 1e-15 * a.state.bridge_volume);
    }
  }
}

TEST_P(ModelParts, ForcesAreEqualAndOppositeAndConserveAngularMomentum) {
  for (const double gap : {-1e-6, 1e-6, 2e-5}) {
    const PairGeometry g = geometry(gap, 0.03);
    const Evaluated e = evaluate(g, {});
    // j gets -on_i; the torques about the origin cancel with the forces' moments.
    const Vec3 x_i{0.01, 0.02, 0.03};
    const Vec3 x_j = x_i + g.normal * g.distance;
    const Vec3 total_torque = e.forces.torque_i + e.forces.torque_j + cross(x_i, e.forces.on_i) +
                              cross(x_j, e.forces.on_i * -1.0);
    const double scale = (norm(e.forces.on_i) + 1e-300) * (r_i + r_j);
    EXPECT_LE(norm(total_torque), 1e-12 * scale + 1e-300) << "gap " << gap;
  }
}

TEST_P(ModelParts, LiquidIsConservedThroughFormationAndRupture) {
  const double total = film_i + film_j;
  PairState state;
  double a = film_i;
  double b = film_j;
  // Approach to contact, then leave to far beyond any rupture distance.
  std::vector<double> gaps;
  for (int k = 0; k <= 40; ++k) gaps.push_back(4e-4 - k * 1e-5);
  for (int k = 0; k <= 80; ++k) gaps.push_back(-2e-6 + k * 1e-5);
  bool ever_bridged = false;
  for (const double gap : gaps) {
    PairLiquid liquid{a, b};
    Vec3 rolling;
    const PairGeometry g = geometry(gap, gap < 0 ? -0.01 : 0.01);
    (void)std::visit(
        [&](const auto& m) {
          return evaluate_pair(m, law, g, material, state, liquid, {}, 1e-8, rolling);
        },
        model);
    ever_bridged = ever_bridged || state.bridge_formed;
    EXPECT_NEAR(a + b + state.bridge_volume, total, 1e-15 * total) << "gap " << gap;
  }
  EXPECT_EQ(ever_bridged, traits().bridge);
  EXPECT_FALSE(state.bridge_formed);  // ruptured on the way out
}

TEST_P(ModelParts, NoForceBeyondTheDeclaredRange) {
  const PairGeometry near = geometry(0.0, 0.05);
  const double range = interaction_range(near);
  for (const double beyond : {1.0001, 1.1, 3.0}) {
    const double gap = std::max(range * beyond, 1e-9 * beyond);
    const Evaluated e = evaluate(geometry(gap, 0.05), {});
    EXPECT_EQ(e.response.normal_total(), 0.0) << "gap " << gap << " range " << range;
    EXPECT_EQ(norm(e.response.tangential), 0.0);
    EXPECT_EQ(e.response.impulse, 0.0);
    EXPECT_TRUE(e.response.finished);
  }
  // The neighbour list's reach covers the range.
  const double reach = std::visit(
      [&](const auto& m) {
        return m.reach(r_j,
                       std::max(film_thickness_of(r_i, film_i), film_thickness_of(r_j, film_j)));
      },
      model);
  EXPECT_GE(reach, range);
}

// The pair loop skips pairs without history beyond the onset reach of the largest film and
// thickness, before it computes their geometry.
TEST_P(ModelParts, TheOnsetReachBoundsTheInteractionRangeOfANewPair) {
  const double reach = std::visit(
      [&](const auto& m) {
        return m.onset_reach(std::max(film_i, film_j), std::max(film_thickness_of(r_i, film_i),
                                                                film_thickness_of(r_j, film_j)));
      },
      model);
  EXPECT_GE(reach, interaction_range(geometry(0.0, 0.05)));
}

// The engine hands the laws each particle's film thickness from its table; a thickness known
// for the films gives the bits of the cube root, and one known for other films (a table not
// yet refreshed, a film changed by a bridge formed in the evaluation) is not used.
TEST_P(ModelParts, AKnownFilmThicknessGivesTheBitsOfTheCubeRoot) {
  const KnownFilmThickness known_i{r_i, film_i, film_thickness_of(r_i, film_i)};
  const KnownFilmThickness known_j{r_j, film_j, film_thickness_of(r_j, film_j)};
  const KnownFilmThickness stale_i{r_i, 0.5 * film_i, 123.0};
  const KnownFilmThickness other_radius_j{2.0 * r_j, film_j, 456.0};
  for (const double gap : {-1e-7, 0.0, 1e-6, 1.5e-5, 4e-5, 2e-4}) {
    for (const double speed : {0.05, -0.05}) {
      const PairGeometry g = geometry(gap, speed);
      const Evaluated plain = evaluate(g, {});
      for (const auto& [a, b] : {std::pair{known_i, known_j}, std::pair{stale_i, other_radius_j}}) {
        const Evaluated e = evaluate(g, {}, false, 1e-8, a, b);
        EXPECT_EQ(e.response.normal_total(), plain.response.normal_total()) << "gap " << gap;
        EXPECT_EQ(e.response.impulse, plain.response.impulse) << "gap " << gap;
        EXPECT_EQ(e.forces.on_i.x, plain.forces.on_i.x) << "gap " << gap;
        EXPECT_EQ(e.film_i, plain.film_i);
        EXPECT_EQ(e.film_j, plain.film_j);
        EXPECT_EQ(e.state.bridge_volume, plain.state.bridge_volume);
      }
    }
  }
}

TEST_P(ModelParts, PartsThatOutliveEventsAreContinuousAcrossThem) {
  // Across the film edge H and solid contact the viscous force of a bridge does not jump (it is
  // floored); across bridge onset the change is the bridge's own forces (viscous on the bridge,
  // capillary) and nothing else.
  const CompositionTraits t = traits();
  const double eps = 1e-12;
  if (t.bridge && !t.bridge_forms_at_contact) {
    const double onset = interaction_range(geometry(0.0, 0.05));
    const Evaluated outside = evaluate(geometry(onset * (1 + eps), 0.05), {});
    const Evaluated inside = evaluate(geometry(onset * (1 - eps), 0.05), {});
    ASSERT_TRUE(inside.state.bridge_formed);
    const double bridge_forces =
        inside.response.capillary + (t.lubrication_on_bridge ? inside.response.viscous : 0.0);
    const double film_forces = t.lubrication_on_bridge ? 0.0 : inside.response.viscous;
    EXPECT_NEAR(inside.response.normal_total() - outside.response.normal_total(),
                bridge_forces + film_forces - outside.response.viscous,
                1e-9 * std::abs(bridge_forces) + 1e-300);
  }
  if (t.lubrication_on_bridge && !t.gap_rebound) {
    // A bridged pair just apart and just in contact: the floored viscous force is continuous
    // when the floor lies above the gap.
    PairState bridged;
    bridged.bridge_formed = true;
    set_bridge_volume(bridged, 1e-12);
    const Evaluated apart = evaluate(geometry(1e-12, 0.05), bridged);
    const Evaluated touching = evaluate(geometry(-1e-12, 0.05), bridged);
    EXPECT_NEAR(apart.response.viscous, touching.response.viscous,
                1e-6 * std::abs(apart.response.viscous));
  }
}

std::string case_name(const ::testing::TestParamInfo<Case>& param) {
  return param.param.label;
}

INSTANTIATE_TEST_SUITE_P(EveryPresetAndPart, ModelParts, ::testing::ValuesIn(cases()), case_name);

TEST(ModelComposition, ImpossibleCombinationsAreRefusedWithTheReason) {
  ModelSelection s = base_selection();
  s.pair_model = "davis-pgt";
  s.capillary = "rabinovich";
  try {
    (void)make_pair_model(s);
    FAIL() << "a capillary force without a bridge was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string{e.what()}.find("acts through a liquid bridge"), std::string::npos)
        << e.what();
  }
  ModelSelection t = base_selection();
  t.pair_model = "dry";
  t.tangential = "lubrication";
  try {
    (void)make_pair_model(t);
    FAIL() << "tangential lubrication without a normal lubrication was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string{e.what()}.find("model.tangential"), std::string::npos) << e.what();
  }
  s.bridge_volume = "washino";
  EXPECT_NO_THROW((void)make_pair_model(s));
}

TEST(ModelComposition, AnEasoBridgeFormsWhereTheFilmsTouchUnderAGapRebound) {
  // The solids never touch under a gap rebound: easo's bridge forms at h <= H instead, from the
  // films' caps, and the capillary force acts from there.
  ModelSelection s = base_selection();
  s.pair_model = "davis-og";
  s.bridge_volume = "easo";
  s.capillary = "soulie";
  const AnyPairModel model = make_pair_model(s);
  const double r = 1e-3;
  const double m = 3.3e-5;
  const double film = film_volume(r, 2e-5);  // H = 40 um
  const HertzContact law;
  PairMaterial material;
  material.restitution = 0.9;
  for (const double gap : {4.01e-5, 3.99e-5}) {
    const PairGeometry g =
        make_pair_geometry({}, {2 * r + gap, 0, 0}, {0.01, 0, 0}, {}, r, r, m, m);
    double a = film;
    double b = film;
    PairLiquid liquid{a, b};
    PairState state;
    const PairResponse response = std::visit(
        [&](const auto& mm) { return mm.evaluate(law, g, material, state, liquid, 1e-8); }, model);
    EXPECT_EQ(state.bridge_formed, gap < 4e-5) << "gap " << gap;
    EXPECT_EQ(response.capillary < 0.0, gap < 4e-5) << "gap " << gap;
    if (state.bridge_formed) {
      EXPECT_DOUBLE_EQ(state.bridge_volume, 2.0 * easo_cap_volume(film, r, r));
    }
  }
}

TEST(ModelComposition, PresetPartsBuildThePresetTypes) {
  // A preset's own parts (any capillary law for easo and washino) keep the preset's type, so
  // its vectorised kernels and bits; other combinations take the run-time composition.
  ModelSelection s = base_selection();
  s.pair_model = "washino";
  s.capillary = "mikami";
  EXPECT_TRUE(std::holds_alternative<WashinoModel>(make_pair_model(s)));
  EXPECT_EQ(s.label(), "washino");
  s.tangential = "none";
  EXPECT_TRUE(std::holds_alternative<CustomModel>(make_pair_model(s)));
  EXPECT_EQ(s.label(), "nase+contact+washino+mikami+none");
  ModelSelection d = base_selection();
  d.pair_model = "dry";
  d.lubrication = "davis";
  d.rebound = "fixed-gap";
  EXPECT_TRUE(std::holds_alternative<DavisOgModel>(make_pair_model(d)));
  EXPECT_EQ(d.label(), "davis-og") << "the parts are davis-og's";
}

}  // namespace
}  // namespace pendular
