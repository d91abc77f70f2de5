// The reference cases: a seeded packing, run under each pair model, turned into a document.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <numeric>
#include <random>
#include <stdexcept>
#include <utility>

#include "pendular/core/constants.hpp"
#include "pendular/engine/flow_simulation.hpp"
#include "pendular/io/config.hpp"
#include "pendular/scenario/insertion.hpp"
#include "pendular/scenario/scenario_setup.hpp"
#include "pendular/setup/model_setup.hpp"
#include "reference_data.hpp"

namespace pendular::reference {

namespace {

// The packing: a 4 x 3 x 3 lattice of polydisperse wet spheres between a wet floor and a ceiling
// wet only through the particles' films, periodic in x and y. The layers are as far apart as a
// washino bridge reaches, so that bridges form and rupture there.
constexpr std::uint64_t seed = 7;
constexpr std::array<int, 3> lattice{4, 3, 3};
constexpr double layer_spacing = 1.09e-3;    // m
constexpr double jitter = 2e-6;              // m, largest move of a centre along each axis
constexpr double min_liquid_content = 0.01;  // film volume / solid volume
constexpr double max_liquid_content = 0.05;
constexpr double speed = 0.2;   // m/s, largest velocity component
constexpr double spin = 100.0;  // rad/s, largest angular velocity component
constexpr Material solid{2500.0, 1e7, 0.3};
constexpr double friction = 0.5;
constexpr double rolling_friction = 0.02;
constexpr double wall_friction = 0.3;
constexpr double wall_rolling_friction = 0.01;
constexpr double floor_film = 2e-6;  // m
constexpr Vec3 gravity{0.0, 0.0, -9.81};
constexpr double time_step = 2.5e-7;  // s, below every limit of the scenario time-step check
constexpr double skin = 5e-6;         // m: the list is rebuilt within the 100 steps
constexpr std::uint64_t steps = 100;

/// The radii and the spacings within a layer and to the walls.
struct Spacing {
  const char* name;
  const char* summary;
  double min_radius;        ///< m
  double max_radius;        ///< m
  double in_layer_spacing;  ///< m
  double wall_offset;       ///< m, from a wall to its layer's centres
  [[nodiscard]] double height() const { return 2 * layer_spacing + 2 * wall_offset; }
};

constexpr Spacing in_contact{
    .name = "overlapping",
    .summary =
        "about a quarter of the in-layer neighbours and outer spheres overlap (by up to a "
        "few per cent of a radius), the rest are within a few films",
    .min_radius = 0.49e-3,
    .max_radius = 0.51e-3,
    .in_layer_spacing = 1.006e-3,
    .wall_offset = 0.503e-3};
/// The rebound keeps the solids apart. Started in overlap, a pair would meet the Davis
/// lubrication at its floor (1e-3 H): a dashpot far stiffer than the steps the time-step check
/// allows, as it takes the rebound gap for the stiffest.
constexpr Spacing apart{.name = "apart",
                        .summary = "under a gap rebound: no solids overlap, many films do",
                        .min_radius = 0.50e-3,
                        .max_radius = 0.51e-3,
                        .in_layer_spacing = 1.0245e-3,
                        .wall_offset = 0.5125e-3};

std::vector<std::string> config_lines(const ReferenceCase& c) {
  std::vector<std::string> lines{"[contact]", "model = \"hertz\"", "restitution = 0.5", "",
                                 "[model]"};
  lines.insert(lines.end(), c.model.begin(), c.model.end());
  for (const char* line :
       {"", "[liquid]", "viscosity = 0.02", "surface_tension = 0.02", "contact_angle = 20.0"})
    lines.emplace_back(line);
  return lines;
}

Domain domain(const Spacing& a) {
  return {{0.0, 0.0, 0.0},
          {lattice[0] * a.in_layer_spacing, lattice[1] * a.in_layer_spacing, a.height()},
          {true, true, false}};
}

PlaneWall plane(double z, double normal) {
  PlaneWall p;
  p.point = {0.0, 0.0, z};
  p.normal = {0.0, 0.0, normal};
  return p;
}

std::vector<Wall> walls(const Spacing& a) {
  Wall floor;
  floor.name = "floor";
  floor.shape = plane(0.0, 1.0);
  floor.film_thickness = floor_film;
  Wall ceiling;
  ceiling.name = "ceiling";
  ceiling.shape = plane(a.height(), -1.0);
  for (Wall* w : {&floor, &ceiling}) {
    w->material = solid;
    w->restitution = 0.5;
    w->friction = wall_friction;
    w->rolling_friction = wall_rolling_friction;
  }
  return {floor, ceiling};
}

/// Lattice order (x fastest, then y, then z); per particle: the three jitters, the radius, the
/// liquid content, the velocity and the spin, each uniform01 of one mt19937_64 (portable).
ParticleStore packing(const Spacing& a) {
  std::mt19937_64 rng(seed);
  const auto between = [&](double lo, double hi) { return lo + (hi - lo) * uniform01(rng); };
  const auto symmetric = [&](double bound) { return between(-bound, bound); };
  ParticleStore p;
  for (int z = 0; z < lattice[2]; ++z) {
    for (int y = 0; y < lattice[1]; ++y) {
      for (int x = 0; x < lattice[0]; ++x) {
        ParticleInit init;
        init.position = {(x + 0.5) * a.in_layer_spacing, (y + 0.5) * a.in_layer_spacing,
                         a.wall_offset + z * layer_spacing};
        init.position += Vec3{symmetric(jitter), symmetric(jitter), symmetric(jitter)};
        init.radius = between(a.min_radius, a.max_radius);
        init.liquid_volume =
            between(min_liquid_content, max_liquid_content) * sphere_volume(init.radius);
        init.velocity = {symmetric(speed), symmetric(speed), symmetric(speed)};
        init.angular_velocity = {symmetric(spin), symmetric(spin), symmetric(spin)};
        init.density = solid.density;
        p.add(init);
      }
    }
  }
  return p;
}

Document vec(const Vec3& v) {
  return Document::array({v.x, v.y, v.z});
}

Document vec(const std::array<bool, 3>& v) {
  return Document::array({v[0], v[1], v[2]});
}

Document set_up_of(const Spacing& a, const ParticleStore& p) {
  Document walls_doc = Document::array();
  for (const Wall& w : walls(a)) {
    const auto& plane = std::get<PlaneWall>(w.shape);
    walls_doc.push_back({{"name", w.name},
                         {"point_m", vec(plane.point)},
                         {"normal", vec(plane.normal)},
                         {"restitution", w.restitution},
                         {"friction", w.friction},
                         {"rolling_friction", w.rolling_friction},
                         {"film_thickness_m", w.film_thickness},
                         {"wettable", w.wettable}});
  }
  const Domain d = domain(a);
  return {{"packing",
           "a lattice of lattice[0] x lattice[1] x lattice[2] spheres, x fastest, then y, then z; "
           "centres at ((i + 1/2) lattice_spacing, (j + 1/2) lattice_spacing, wall_offset + k "
           "layer_spacing), each moved by "
           "up to jitter along each axis; radius, liquid content (film / solid volume), velocity "
           "and angular velocity components uniform in their ranges; per particle the three "
           "jitters, radius, liquid content, velocity, angular velocity, each drawn as uniform01 "
           "(scenario/insertion.hpp) of one std::mt19937_64(seed)"},
          {"spacing", fmt::format("{}: {}", a.name, a.summary)},
          {"seed", seed},
          {"particles", p.size()},
          {"lattice", Document::array({lattice[0], lattice[1], lattice[2]})},
          {"lattice_spacing_m", a.in_layer_spacing},
          {"layer_spacing_m", layer_spacing},
          {"wall_offset_m", a.wall_offset},
          {"jitter_m", jitter},
          {"radius_m", Document::array({a.min_radius, a.max_radius})},
          {"liquid_content", Document::array({min_liquid_content, max_liquid_content})},
          {"velocity_component_m_s", speed},
          {"angular_velocity_component_rad_s", spin},
          {"density_kg_m3", solid.density},
          {"youngs_modulus_pa", solid.youngs_modulus},
          {"poisson_ratio", solid.poisson_ratio},
          {"friction", friction},
          {"rolling_friction", rolling_friction},
          {"domain_lo_m", vec(d.lo)},
          {"domain_hi_m", vec(d.hi)},
          {"periodic", vec(d.periodic)},
          {"walls", walls_doc},
          {"gravity_m_s2", vec(gravity)},
          {"time_step_s", time_step},
          {"skin_m", skin},
          {"threads", 1},
          {"snapshot_steps", Document::array({0, steps})}};
}

/// The absolute floors of the comparison, per field: about 1e-12 of the field's scale here
/// (contact forces of ~1 mN, films of ~1e-11 m^3, springs of ~1 um), far above the rounding of
/// sums that cancel.
Document tolerance() {
  return {{"rule", "|got - expected| <= max(relative |expected|, absolute[field])"},
          {"relative", 1e-12},
          {"absolute",
           {{"position_m", 1e-15},
            {"velocity_m_s", 1e-15},
            {"angular_velocity_rad_s", 1e-12},
            {"force_n", 1e-15},
            {"torque_n_m", 1e-18},
            {"liquid_volume_m3", 1e-25},
            {"bridge_volume_m3", 1e-25},
            {"model_slot", 1e-18},
            {"tangential_spring_m", 1e-18},
            {"bridge_liquid_m3", 1e-25},
            {"film_taken_m3", 1e-25}}}};
}

Document flags_of(const PairState& s) {
  Document f = Document::array();
  const std::pair<bool, const char*> named[] = {{s.active, "active"},
                                                {s.in_contact, "in_contact"},
                                                {s.ever_touched, "ever_touched"},
                                                {s.bridge_formed, "bridge_formed"},
                                                {s.rebounded, "rebounded"},
                                                {s.has_previous_margin, "has_previous_margin"},
                                                {s.capillary_term_cached, "capillary_term_cached"},
                                                {s.bridge_formed_now, "bridge_formed_now"}};
  for (const auto& [set, name] : named) {
    if (set) f.push_back(name);
  }
  return f;
}

bool holds_history(const PairState& s) {
  return pack_flags(s) != 0 || s.bridge_volume != 0.0 || s.capillary_overlap_term != 0.0 ||
         s.tangential_spring.x != 0.0 || s.tangential_spring.y != 0.0 ||
         s.tangential_spring.z != 0.0;
}

/// Particles by id, pairs with history by their ids (lower first), so that nothing depends on
/// the list's order.
Document snapshot_of(const FlowSimulation& sim) {
  const ParticleStore& p = sim.particles();
  std::vector<std::size_t> slots(p.size());
  std::iota(slots.begin(), slots.end(), std::size_t{0});
  std::sort(slots.begin(), slots.end(),
            [&](std::size_t a, std::size_t b) { return p.id[a] < p.id[b]; });
  Document particles = Document::array();
  for (const std::size_t k : slots) {
    particles.push_back({{"id", p.id[k]},
                         {"position_m", vec(p.position[k])},
                         {"velocity_m_s", vec(p.velocity[k])},
                         {"angular_velocity_rad_s", vec(p.angular_velocity[k])},
                         {"force_n", vec(p.force[k])},
                         {"torque_n_m", vec(p.torque[k])},
                         {"liquid_volume_m3", p.liquid_volume[k]}});
  }
  std::vector<std::pair<std::pair<ParticleId, ParticleId>, PairState>> histories;
  const VerletList& list = sim.neighbors();
  for (std::size_t k = 0; k < list.pair_count(); ++k) {
    const PairState s = list.state(k);
    if (!holds_history(s)) continue;
    const ParticleId a = p.id[list.first(k)];
    const ParticleId b = p.id[list.second(k)];
    histories.push_back({{std::min(a, b), std::max(a, b)}, s});
  }
  std::sort(histories.begin(), histories.end(),
            [](const auto& l, const auto& r) { return l.first < r.first; });
  Document pairs = Document::array();
  for (std::size_t k = 0; k < histories.size(); ++k) {
    const auto& [ids, s] = histories[k];
    if (k > 0 && histories[k - 1].first == ids)
      throw std::logic_error("a pair holds two histories (two periodic images?)");
    pairs.push_back(
        {{"ids", Document::array({ids.first, ids.second})},
         {"flags", flags_of(s)},
         {"bridge_volume_m3", s.bridge_volume},
         {"model_slot", s.has_previous_margin ? s.previous_margin : s.capillary_overlap_term},
         {"tangential_spring_m", vec(s.tangential_spring)}});
  }
  const FlowStatistics stats = sim.statistics();
  Document film_taken = Document::array();
  for (const double v : sim.wall_film_taken()) film_taken.push_back(v);
  return {{"steps", sim.step_count()},
          {"particles", particles},
          {"pairs", pairs},
          {"walls",
           {{"contacts", stats.wall_contacts},
            {"bridges", stats.wall_bridges},
            {"bridge_liquid_m3", stats.wall_bridge_liquid},
            {"film_taken_m3", film_taken}}}};
}

/// The checks make_flow_simulation makes of a scenario: a stable step, unique periodic images.
void check_set_up(const Spacing& a, const ModelSelection& models, double restitution,
                  const ParticleStore& p) {
  ScenarioSpec spec;
  spec.domain = domain(a);
  spec.material = solid;
  spec.restitution = restitution;
  spec.models = models;
  spec.gravity = gravity;
  spec.time_step = time_step;
  spec.walls = walls(a);
  if (const auto problem = scenario_time_step(spec, p).report.problem(time_step, "time_step_s"))
    throw std::runtime_error(*problem);
}

void check_images(const Spacing& a, const FlowSimulation& sim) {
  const double cutoff = 2.0 * a.max_radius + sim.reach() + skin;
  const Domain d = domain(a);
  for (const int axis : {0, 1}) {
    if (component(d.length(), axis) <= 2.0 * cutoff)
      throw std::runtime_error("the periodic box is shorter than twice the neighbour cut-off");
  }
}

/// Caps the vectorised kernels for one run and lifts the cap again, whatever happens.
struct SimdLimit {
  explicit SimdLimit(DryContactSimd simd) { set_dry_contact_simd_limit(simd); }
  ~SimdLimit() { set_dry_contact_simd_limit(DryContactSimd::avx512); }
  SimdLimit(const SimdLimit&) = delete;
  SimdLimit& operator=(const SimdLimit&) = delete;
};

}  // namespace

const std::vector<ReferenceCase>& reference_cases() {
  static const std::vector<ReferenceCase> cases{
      {"dry", {"name = \"dry\""}},
      {"easo", {"name = \"easo\""}},
      {"washino", {"name = \"washino\""}},
      {"davis-og", {"name = \"davis-og\""}},
      {"davis-pgt", {"name = \"davis-pgt\""}},
      // The paper's best model with cohesion (docs/models.md), every slot named.
      {"davis-pgt-washino-rabinovich",
       {"lubrication = \"davis\"", "rebound = \"glass-transition\"", "bridge_volume = \"washino\"",
        "capillary = \"rabinovich\"", "tangential = \"none\""}},
      // Tangential lubrication under the Davis lubrication; an easo bridge under a gap rebound.
      {"davis-og-easo-willett-tangential",
       {"name = \"davis-og\"", "bridge_volume = \"easo\"", "capillary = \"willett\"",
        "tangential = \"lubrication\""}}};
  return cases;
}

const ReferenceCase& reference_case(std::string_view name) {
  for (const ReferenceCase& c : reference_cases()) {
    if (c.name == name) return c;
  }
  throw std::out_of_range("no reference case named " + std::string{name});
}

Document run_reference_case(const ReferenceCase& c, DryContactSimd simd) {
  const std::vector<std::string> lines = config_lines(c);
  std::string text;
  for (const std::string& line : lines) text += line + "\n";
  Config config = Config::parse(text, "tests/reference/" + c.name + ".json");
  config.validate();
  const ModelSelection models = model_selection_from(config);
  const double restitution = config.real("contact.restitution");
  const Spacing& a = traits_of(models).gap_rebound ? apart : in_contact;
  ParticleStore p = packing(a);
  Document doc{{"format", "pendular reference data 1"},
               {"case", c.name},
               {"model", models.label()},
               {"regenerate", "scripts/regenerate-reference-data.sh (CONTRIBUTING.md)"},
               {"config", lines},
               {"set_up", set_up_of(a, p)},
               {"tolerance", tolerance()}};
  check_set_up(a, models, restitution, p);
  MaterialPairTable materials({solid}, {{restitution}});
  materials.set_friction(0, 0, friction, rolling_friction);
  FlowSettings settings;
  settings.domain = domain(a);
  settings.gravity = gravity;
  settings.time_step = time_step;
  settings.skin = skin;
  settings.threads = 1;
  const SimdLimit limit(simd);
  FlowSimulation sim(std::move(p), materials, make_contact_law(models), make_pair_model(models),
                     walls(a), settings);
  check_images(a, sim);
  Document snapshots = Document::array();
  snapshots.push_back(snapshot_of(sim));
  for (std::uint64_t k = 0; k < steps; ++k) sim.step();
  snapshots.push_back(snapshot_of(sim));
  doc["list_builds"] = sim.neighbors().build_count();  // shown, not compared
  doc["snapshots"] = std::move(snapshots);
  return doc;
}

}  // namespace pendular::reference
