// Particle-wall lubrication and bridges (docs/scenarios.md "Wet walls"): a wet sphere meeting a
// wet wall gives the closed forms of docs/physics.md §5 with r_eff = r and m_eff = m; a wet sphere
// sticks to a wet floor at low speed; liquid (films + bridges - net taken from the walls) is
// conserved in a wet bed on a wet floor, and a restart with wall bridges continues bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "pendular/core/constants.hpp"
#include "pendular/core/error.hpp"
#include "pendular/engine/flow_simulation.hpp"
#include "pendular/liquid/film.hpp"
#include "pendular/scenario/scenario_setup.hpp"
#include "pendular/scenario/scenario_spec.hpp"
#include "test_support.hpp"

namespace pendular {
namespace {
// Absolute tolerance of e against the closed forms (measured: at most 2.0e-4 at dt = 1e-7 s).
constexpr double closed_form_tolerance = 5e-4;

// The paper's spheres (25.4 mm stainless steel) and oil (3 Pa s), with a 0.2 mm film each.
constexpr double r = 0.0127;
constexpr double density = 7960.0;
constexpr double mu = 3.0;
constexpr double film = 2e-4;  // particle film thickness, m
constexpr double e_dry = 0.9;

const double mass = 4.0 / 3.0 * pi * r * r * r * density;

double speed_of(double stokes) {
  return stokes * 6.0 * pi * mu * r * r / mass;
}

Wall plate(double wall_film) {
  Wall w;
  w.name = "plate";
  w.shape = PlaneWall{{0, 0, 0}, {0, 0, 1}, {}, {}, 0.0, {}};
  w.material = {density, 2e11, 0.35};
  w.restitution = e_dry;
  w.film_thickness = wall_film;
  return w;
}

Wall drum(double wall_film, double drum_radius) {
  Wall w = plate(wall_film);
  w.name = "drum";
  CylinderWall c;
  c.radius = drum_radius;
  c.inside = true;
  w.shape = c;
  return w;
}

FlowSettings open_space(double dt, const Vec3& gravity = {}) {
  FlowSettings s;
  s.domain.lo = {-0.2, -0.2, -0.2};
  s.domain.hi = {0.2, 0.2, 0.2};
  s.gravity = gravity;
  s.time_step = dt;
  s.skin = 1e-3;
  return s;
}

struct Outcome {
  double restitution = 0.0;  ///< outgoing normal speed / u0; 0 if it never left
  double min_gap = 0.0;
  bool left = false;
};

/// One sphere moving at u0 towards the wall from `start_gap`, until it is `exit_gap` away again
/// (no wall force acts there) or `max_time` passes.
Outcome meet_wall(const AnyPairModel& model, const Wall& wall, double u0, double start_gap,
                  double exit_gap, double dt = 1e-7, double max_time = 0.05) {
  ParticleInit s;
  s.radius = r;
  s.density = density;
  s.liquid_volume = film_volume(r, film);
  Vec3 towards;  // unit, from the centre to the wall
  if (std::holds_alternative<PlaneWall>(wall.shape)) {
    s.position = {0, 0, r + start_gap};
    towards = {0, 0, -1};
  } else {
    const double rc = std::get<CylinderWall>(wall.shape).radius;
    s.position = {rc - r - start_gap, 0, 0};
    towards = {1, 0, 0};
  }
  s.velocity = towards * u0;
  ParticleStore p;
  p.add(s);
  MaterialPairTable t({{density, 2e11, 0.35}}, {{e_dry}});
  FlowSimulation sim(p, t, HertzContact{}, model, {wall}, open_space(dt));
  Outcome o;
  o.min_gap = start_gap;
  while (sim.time() < max_time) {
    sim.step();
    const auto c = wall_contact(wall.shape, sim.particles().position[0], r, sim.time());
    o.min_gap = std::min(o.min_gap, c->gap);
    const double u = dot(sim.particles().velocity[0], c->normal);
    if (c->gap > exit_gap && u < 0.0) {
      o.left = true;
      o.restitution = -u / u0;
      break;
    }
  }
  return o;
}

/// I(h) = ln(H/h) - 2(1 - h/H) + (1 - h^2/H^2)/2 (docs/physics.md §5, h0 = H).
double davis_integral(double h, double film_gap) {
  const double x = h / film_gap;
  return std::log(1.0 / x) - 2.0 * (1.0 - x) + 0.5 * (1.0 - x * x);
}

double davis_closed_form(double stokes, double h_min, double film_gap) {
  const double i = davis_integral(h_min, film_gap) / stokes;
  if (i >= 1.0) return 0.0;
  return std::max(0.0, e_dry * (1.0 - i) - i);
}

/// h = sqrt(3 mu r u(h) / P) with u(h) = u0 (1 - I(h)/St), by bisection.
double pgt_rebound_gap(double stokes, double pressure, double film_gap) {
  double lo = 1e-12 * film_gap;
  double hi = film_gap;
  for (int k = 0; k < 200; ++k) {
    const double h = 0.5 * (lo + hi);
    const double u = speed_of(stokes) * (1.0 - davis_integral(h, film_gap) / stokes);
    const double f = u <= 0.0 ? -1.0 : h - std::sqrt(3.0 * mu * r * u / pressure);
    (f > 0.0 ? hi : lo) = h;
  }
  return 0.5 * (lo + hi);
}

DavisOgModel davis_og() {
  DavisOgModel m;
  m.liquid.viscosity = mu;
  m.lubrication.viscosity = mu;
  m.rebound.min_gap_ratio = 0.2;
  return m;
}

TEST(WetWalls, DavisOgOnWetPlateMatchesClosedFormWithRadiusAndMass) {
  // H = delta_f + delta_w, h_min = 0.2 H; St_c = 1.03 (e_d = 0.9): both sides.
  for (const double wall_film : {0.0, 2e-4}) {
    const double h = film + wall_film;
    for (const double st : {0.6, 0.9, 1.2, 2.0, 5.0, 20.0}) {
      const Outcome o =
          meet_wall(davis_og(), plate(wall_film), speed_of(st), 1.001 * h, 1.001 * h, 1e-7, 0.02);
      EXPECT_NEAR(o.restitution, davis_closed_form(st, 0.2 * h, h), closed_form_tolerance)
          << "delta_w " << wall_film << " St " << st;
      EXPECT_GT(o.min_gap, 0.19 * h);  // the rebound fired at h_min, no solid contact
    }
  }
}

TEST(WetWalls, DavisPgtOnWetPlateMatchesClosedForm) {
  DavisPgtModel m;
  m.liquid.viscosity = mu;
  m.lubrication.viscosity = mu;
  m.rebound.glass_transition_pressure = 5e6;
  const double h = film + 2e-4;
  for (const double st : {0.8, 1.5, 3.0, 10.0}) {
    const double h_g = pgt_rebound_gap(st, 5e6, h);
    const Outcome o = meet_wall(m, plate(2e-4), speed_of(st), 1.001 * h, 1.001 * h, 1e-7, 0.02);
    EXPECT_NEAR(o.restitution, davis_closed_form(st, h_g, h), closed_form_tolerance) << "St " << st;
  }
}

TEST(WetWalls, DavisOgInsideDrumUsesTheCylinderGap) {
  const double h = film + 2e-4;
  for (const double st : {0.8, 2.0, 10.0}) {
    const Outcome o =
        meet_wall(davis_og(), drum(2e-4, 0.1), speed_of(st), 1.001 * h, 1.001 * h, 1e-7, 0.02);
    EXPECT_NEAR(o.restitution, davis_closed_form(st, 0.2 * h, h), closed_form_tolerance)
        << "St " << st;
  }
}

TEST(WetWalls, DavisOnDryPlateWithDryParticleIsTheDryContact) {
  // H = 0: no liquid acts, the Hertz contact with the wall's restitution makes the rebound.
  DavisOgModel m = davis_og();
  ParticleStore p;
  ParticleInit s;
  s.radius = r;
  s.density = density;
  s.position = {0, 0, r + 1e-5};
  s.velocity = {0, 0, -0.2};
  p.add(s);
  MaterialPairTable t({{density, 2e11, 0.35}}, {{e_dry}});
  FlowSimulation sim(p, t, HertzContact{}, m, {plate(0.0)}, open_space(1e-7));
  for (int k = 0; k < 3000; ++k) sim.step();
  EXPECT_NEAR(sim.particles().velocity[0].z / 0.2, e_dry, 2e-3);
}

NaseParameters dashpot_parameters() {
  NaseParameters n;
  n.liquid.viscosity = mu;
  n.capillary = false;  // S_min = 1.01: phi = 1/(1.01 r) at every bridge gap
  return n;
}

TEST(WetWalls, NaseModelsOnWetPlateAreTheConstantDashpot) {
  // Delta u = 6 pi mu r L / (S_min m) over each travel L with the bridge present (in and out for
  // washino, out for easo) and the overlap, as the pair test with r_eff = r, m_eff = m. The bridge
  // volume: easo 1/2 V_L + pi r^2 delta_w; washino f (V_L + pi r^2 delta_w); the rupture gap
  // min((1 + theta/2) V_b^(1/3), (S_max - 1) 4r).
  const double wall_film = 2e-4;
  const double v_film = film_volume(r, film);
  const double wall_cap = pi * r * r * wall_film;
  const double cut = 0.1 * 4.0 * r;
  for (const bool washino : {false, true}) {
    const double v_b = washino ? 0.05 * (v_film + wall_cap) : 0.5 * v_film + wall_cap;
    const double length = std::min(std::cbrt(v_b), cut);
    AnyPairModel model = EasoModel{{dashpot_parameters()}};
    if (washino) model = WashinoModel{{dashpot_parameters()}};
    for (const double st : {2.0, 5.0, 12.0}) {
      const double u0 = speed_of(st);
      const Outcome o = meet_wall(model, plate(wall_film), u0, 1.01 * cut, 1.001 * length);
      ASSERT_TRUE(o.left);
      const double a = 6.0 * pi * mu * r / (1.01 * mass * u0);
      const double overlap = -o.min_gap;
      const double in = washino ? a * length : 0.0;
      const double expected = e_dry * (1.0 - in - a * overlap) - a * (overlap + length);
      EXPECT_NEAR(o.restitution, expected, closed_form_tolerance)
          << (washino ? "washino" : "easo") << " St " << st;
    }
  }
}

// A 1 mm glass sphere with a 10 um film dropped at 1 cm/s on a floor with a 10 um film: the
// capillary well (~1e-4 N, 80 times its weight) holds it; without the capillary force it bounces
// to (e_d u0)^2 / 2g = 4 um.
struct StickOutcome {
  bool bridged = false;
  double max_height = 0.0;  ///< highest gap after the first contact, m
};

StickOutcome drop_small_sphere(bool capillary) {
  NaseParameters n;
  n.liquid = {1e-3, 0.021, 0.0};
  n.capillary = capillary;
  constexpr double rs = 5e-4;
  ParticleInit s;
  s.radius = rs;
  s.density = 2500.0;
  s.liquid_volume = film_volume(rs, 1e-5);
  s.position = {0, 0, rs + 1e-6};
  s.velocity = {0, 0, -0.01};
  ParticleStore p;
  p.add(s);
  Wall floor = plate(1e-5);
  floor.material = {2500.0, 1e7, 0.3};
  floor.friction = 0.3;
  MaterialPairTable t({{2500.0, 1e7, 0.3}}, {{e_dry}});
  t.set_friction(0, 0, 0.3, 0.0);
  FlowSimulation sim(p, t, HertzContact{}, EasoModel{{n}}, {floor},
                     open_space(1e-6, {0, 0, -9.81}));
  StickOutcome o;
  bool touched = false;
  for (int k = 0; k < 100000; ++k) {
    sim.step();
    const double gap = sim.particles().position[0].z - rs;
    touched = touched || gap < 0.0;
    if (touched) o.max_height = std::max(o.max_height, gap);
  }
  o.bridged = sim.statistics().wall_bridges == 1;
  return o;
}

TEST(WetWalls, WetSphereSticksToWetFloorAtLowSpeed) {
  const StickOutcome with = drop_small_sphere(true);
  EXPECT_TRUE(with.bridged);
  EXPECT_LT(with.max_height, 1e-6);  // under a quarter of the ballistic bounce
  const StickOutcome without = drop_small_sphere(false);
  EXPECT_GT(without.max_height, 3e-6);  // the control does bounce
}

/// 27 wet spheres with random velocities above a wet floor: bridges to the floor and between
/// the spheres form and rupture.
FlowSimulation wet_bed(const AnyPairModel& model) {
  constexpr double rs = 5e-4;
  ParticleStore p;
  std::uint64_t seed = 12345;
  const auto uniform = [&seed] {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(seed >> 11) / 9007199254740992.0 - 0.5;
  };
  for (int z = 0; z < 3; ++z)
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 3; ++x) {
        ParticleInit s;
        s.radius = rs * (1.0 + 0.2 * uniform());
        s.density = 2500.0;
        s.liquid_volume = film_volume(s.radius, 2e-5 * (1.0 + uniform()));
        s.position = {x * 2.4 * rs, y * 2.4 * rs, rs * (1.3 + 2.4 * z)};
        s.velocity = {0.2 * uniform(), 0.2 * uniform(), -0.3 + 0.2 * uniform()};
        p.add(s);
      }
  Wall floor = plate(2e-5);
  floor.material = {2500.0, 1e7, 0.3};
  floor.friction = 0.3;
  MaterialPairTable t({{2500.0, 1e7, 0.3}}, {{0.5}});
  t.set_friction(0, 0, 0.3, 0.0);
  return FlowSimulation(p, t, HertzContact{}, model, {floor}, open_space(1e-6, {0, 0, -9.81}));
}

double conserved_liquid(const FlowSimulation& sim) {
  const FlowStatistics s = sim.statistics();
  return s.film_liquid + s.bridge_liquid + s.wall_bridge_liquid - s.wall_film_taken;
}

TEST(WetWalls, LiquidIsConservedWithBridgesToTheFloor) {
  NaseParameters n;
  n.liquid = {1e-3, 0.021, 0.0};
  for (const bool washino : {false, true}) {
    AnyPairModel model = EasoModel{{n}};
    if (washino) model = WashinoModel{{n}};
    FlowSimulation sim = wet_bed(model);
    const double total = conserved_liquid(sim);
    std::size_t most_bridges = 0;
    int returns = 0;  // steps in which the floor got liquid back
    double taken = sim.statistics().wall_film_taken;
    for (int k = 0; k < 40000; ++k) {
      sim.step();
      if (k % 20 != 0) continue;
      const FlowStatistics s = sim.statistics();
      most_bridges = std::max(most_bridges, s.wall_bridges);
      if (s.wall_film_taken < taken) ++returns;
      taken = s.wall_film_taken;
      ASSERT_NEAR(conserved_liquid(sim) / total, 1.0, 1e-12) << "step " << k;
    }
    EXPECT_GE(most_bridges, 5u) << (washino ? "washino" : "easo");
    EXPECT_GT(returns, 0) << (washino ? "washino" : "easo");  // floor bridges did rupture
    EXPECT_GT(sim.statistics().bridges, 0u);
  }
}

TEST(WetWalls, RestartWithWallBridgesIsBitIdentical) {
  NaseParameters n;
  n.liquid = {1e-3, 0.021, 0.0};
  for (const AnyPairModel& model : {AnyPairModel{WashinoModel{{n}}}, AnyPairModel{davis_og()}}) {
    FlowSimulation a = wet_bed(model);
    for (int k = 0; k < 8000; ++k) a.step();
    const std::filesystem::path file =
        std::filesystem::temp_directory_path() / "pendular-wet-walls.chk";
    a.save_checkpoint(file, "tag");
    FlowSimulation b = wet_bed(model);
    EXPECT_EQ(b.load_checkpoint(file), "tag");
    std::filesystem::remove(file);
    for (int k = 0; k < 4000; ++k) {
      a.step();
      b.step();
    }
    const ParticleStore& p = a.particles();
    const ParticleStore& q = b.particles();
    for (std::size_t k = 0; k < p.size(); ++k) {
      EXPECT_EQ(p.position[k], q.position[k]);
      EXPECT_EQ(p.velocity[k], q.velocity[k]);
      EXPECT_EQ(p.liquid_volume[k], q.liquid_volume[k]);
    }
    EXPECT_EQ(a.statistics().wall_film_taken, b.statistics().wall_film_taken);
    EXPECT_EQ(a.statistics().wall_bridge_liquid, b.statistics().wall_bridge_liquid);
  }
}

/// A small wet bed poured onto a wet floor (washino: bridges to the floor form on approach).
std::string wet_floor_bed(const std::string& floor_film) {
  return R"(name = "wet-floor"
[domain]
lo = [0.0, 0.0, -0.001]
hi = [0.005, 0.005, 0.01]
periodic = [true, true, false]
[particles]
restitution = 0.5
friction = 0.5
[model]
name = "washino"
[liquid]
viscosity = 0.05
surface_tension = 0.02
[simulation]
time_step = 2e-6
steps = 600
[output]
vtk_interval = 0
series_interval = 1e-4
checkpoint_interval = 4e-4
progress = false
[[wall]]
type = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
friction = 0.3
film_thickness = )" +
         floor_film + R"(
[[insert]]
method = "lattice"
lo = [0.0, 0.0, 0.0]
hi = [0.005, 0.005, 0.006]
radius = 0.0005
gap_fraction = 0.1
liquid_content = 0.01
velocity = [0.0, 0.0, -0.3]
)";
}

using testing::slurp;

std::string run_args(const std::filesystem::path& scenario, const std::filesystem::path& out) {
  return "run " + scenario.string() + " --quiet --set 'output.directory=\"" + out.string() + "\"'";
}

TEST(WetWallsCli, SeriesAccountsForTheFloorsLiquidAndRestartIsByteIdentical) {
  testing::TempFile scenario("bed.toml", wet_floor_bed("2e-5"));
  const auto straight = scenario.dir() / "straight";
  const auto run = testing::run_pendular(run_args(scenario.path(), straight));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  std::ifstream series(straight / "series.csv");
  std::string line;
  std::getline(series, line);
  EXPECT_NE(line.find("wall_bridges,wall_bridge_liquid,wall_film_taken"), std::string::npos);
  std::vector<double> conserved;
  std::size_t wall_bridges = 0;
  while (std::getline(series, line)) {
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string c; std::getline(row, c, ',');) cells.push_back(c);
    ASSERT_EQ(cells.size(), 17u) << line;
    wall_bridges = std::max<std::size_t>(wall_bridges, std::stoul(cells[13]));
    conserved.push_back(std::stod(cells[11]) - std::stod(cells[15]));
  }
  EXPECT_GT(wall_bridges, 0u);
  for (const double v : conserved) EXPECT_NEAR(v / conserved.front(), 1.0, 1e-12);
  const auto split = scenario.dir() / "split";
  ASSERT_EQ(testing::run_pendular(run_args(scenario.path(), split) + " --set simulation.steps=300")
                .exit_code,
            0);
  const auto resumed = testing::run_pendular(run_args(scenario.path(), split) + " --restart");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_EQ(slurp(straight / "checkpoint.bin"), slurp(split / "checkpoint.bin"));
  EXPECT_EQ(slurp(straight / "series.csv"), slurp(split / "series.csv"));
}

TEST(WetWallsCli, NegativeWallFilmIsRefusedNamingTheKey) {
  testing::TempFile scenario("bed.toml", wet_floor_bed("-1e-5"));
  const auto checked = testing::run_pendular("check " + scenario.path().string());
  EXPECT_EQ(checked.exit_code, 2) << checked.output;
  EXPECT_NE(checked.output.find("film_thickness"), std::string::npos) << checked.output;
}

}  // namespace
}  // namespace pendular

namespace pendular {
namespace {

// The wall's limits enter the scenario's time-step check: with a dry plate under wet Davis
// particles the wall's films meet at delta_f instead of 2 delta_f, with r_eff = r and m_eff = m,
// so its lubrication relaxation time is a quarter of the pair's (docs/physics.md §3.3).
TEST(WetWalls, TimeStepCheckIncludesTheWallPairs) {
  const ScenarioSpec spec = parse_scenario(R"(
[domain]
lo = [-0.01, -0.01, -0.001]
hi = [0.01, 0.01, 0.02]
[model]
name = "davis-og"
[liquid]
viscosity = 1.0
[simulation]
steps = 1
[[wall]]
name = "floor"
type = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
[[insert]]
method = "lattice"
lo = [-0.005, -0.005, 0.001]
hi = [0.005, 0.005, 0.01]
radius = 0.001
count = 8
film_thickness = 2e-5
)",
                                           "wall-step.toml");
  const FlowSimulation sim = make_flow_simulation(spec, true);
  const TimeStepReport report = scenario_time_step(spec, sim.particles()).report;
  double pair = 0.0;
  double wall = 0.0;
  for (const TimeStepLimit& l : report.limits) {
    if (l.name == "lubrication relaxation") pair = l.time_scale;
    if (l.name == "lubrication relaxation (floor)") wall = l.time_scale;
  }
  ASSERT_GT(pair, 0.0);
  ASSERT_GT(wall, 0.0);
  EXPECT_NEAR(wall / pair, 0.25, 1e-12);
  EXPECT_LE(report.stable_step(), 0.1 * wall * (1.0 + 1e-12));
}

}  // namespace
}  // namespace pendular

namespace pendular {
namespace {

std::string drop_on_floor(const std::string& model, const std::string& wall_keys) {
  return R"(
[domain]
lo = [-0.01, -0.01, -0.001]
hi = [0.01, 0.01, 0.02]
[model]
name = ")" +
         model + R"("
[simulation]
time_step = 2e-6
steps = 3000
[[wall]]
type = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
)" + wall_keys +
         R"(
[[insert]]
method = "file"
file = "one.csv"
film_thickness = 5e-5
)";
}

// A non-wettable wall acts through the solid contact alone: a wet sphere bouncing on it moves
// exactly as a dry one, and no wall bridge ever forms.
TEST(WetWalls, NonWettableWallIsTheDryContact) {
  testing::TempFile sphere("one.csv", "x,y,z,radius,vx,vy,vz\n0,0,0.0012,0.001,0,0,-0.2\n");
  std::vector<Vec3> final_velocity;
  for (const std::string model : {"easo", "dry"}) {
    const std::string path = (sphere.dir() / "drop.toml").string();
    std::ofstream(path) << drop_on_floor(model, "wettable = false");
    const ScenarioSpec spec = load_scenario(path);
    FlowSimulation sim = make_flow_simulation(spec, true);
    for (int k = 0; k < 3000; ++k) {
      sim.step();
      ASSERT_EQ(sim.statistics().wall_bridges, 0u);
    }
    final_velocity.push_back(sim.particles().velocity[0]);
  }
  EXPECT_EQ(final_velocity[0].z, final_velocity[1].z);
  EXPECT_GT(final_velocity[0].z, 0.0);  // it bounced

  const std::string path = (sphere.dir() / "bad.toml").string();
  std::ofstream(path) << drop_on_floor("easo", "wettable = false\nfilm_thickness = 1e-5");
  try {
    (void)load_scenario(path);
    FAIL() << "a non-wettable wall with a film was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string{e.what()}.find("wall[0].film_thickness"), std::string::npos) << e.what();
  }
}

// The time-step check of a non-wettable wall takes the dry preset's limits, whatever parts the
// wet model names: a composition valid for the particles is valid at such a wall.
TEST(WetWalls, NonWettableWallChecksAnyCompositionAsDry) {
  testing::TempFile sphere("one.csv", "x,y,z,radius,vx,vy,vz\n0,0,0.0012,0.001,0,0,-0.2\n");
  const std::string path = (sphere.dir() / "drop.toml").string();
  std::ofstream(path) << drop_on_floor("davis-og\"\ntangential = \"lubrication",
                                       "wettable = false");
  const ScenarioSpec spec = load_scenario(path);
  const FlowSimulation sim = make_flow_simulation(spec, true);
  EXPECT_NO_THROW((void)scenario_time_step(spec, sim.particles()));
}

}  // namespace
}  // namespace pendular
