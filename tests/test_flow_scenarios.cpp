// The silo floor with an orifice (a plane wall with a circular hole: face and rim contact) and
// the scenario analyses of the rotating drum (repose_angle) and the silo (discharge), against
// closed-form geometry and constructed states whose answer is known exactly.
#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <cmath>
#include <random>

#include "pendular/core/constants.hpp"
#include "pendular/core/error.hpp"
#include "pendular/engine/flow_simulation.hpp"
#include "pendular/io/toml_reader.hpp"
#include "pendular/scenario/analysis_discharge.hpp"
#include "pendular/scenario/analysis_repose_angle.hpp"
#include "pendular/scenario/scenario_spec.hpp"

namespace pendular {
namespace {

constexpr double r = 0.5e-3;  // m, sphere radius
constexpr double hole = 0.8e-3;

PlaneWall plate(double hole_radius = hole) {
  PlaneWall p;
  p.point = {0, 0, 0};
  p.normal = {0, 0, 1};
  p.hole_radius = hole_radius;
  p.hole_center = {0.001, 0.002, 0};
  return p;
}

WallContactGeometry contact_at(const PlaneWall& p, const Vec3& x, double t = 0.0) {
  const auto c = wall_contact(p, x, r, t);
  EXPECT_TRUE(c.has_value());
  return c.value_or(WallContactGeometry{});
}

TEST(PlateWithHole, AwayFromTheHoleItIsThePlane) {
  const Vec3 x{0.01, 0.0, 0.4e-3};
  const WallContactGeometry with = contact_at(plate(), x);
  const WallContactGeometry without = contact_at(plate(0.0), x);
  EXPECT_DOUBLE_EQ(with.gap, -0.1e-3);
  EXPECT_DOUBLE_EQ(with.gap, without.gap);
  EXPECT_EQ(with.normal, without.normal);
}

TEST(PlateWithHole, OverTheHoleTheNearestRimPointIsTouched) {
  // Centre 0.3 mm inside the rim (in-plane) and 0.2 mm above: the rim point is at distance
  // sqrt(0.3^2 + 0.2^2) mm, along (+x, -z) normalised.
  const Vec3 c = plate().hole_center;
  const Vec3 x = c + Vec3{hole - 0.3e-3, 0.0, 0.2e-3};
  const WallContactGeometry g = contact_at(plate(), x);
  const double distance = std::hypot(0.3e-3, 0.2e-3);
  EXPECT_NEAR(g.gap, distance - r, 1e-15);
  EXPECT_NEAR(g.normal.x, 0.3e-3 / distance, 1e-12);
  EXPECT_NEAR(g.normal.y, 0.0, 1e-12);
  EXPECT_NEAR(g.normal.z, -0.2e-3 / distance, 1e-12);
  // Diagonal direction in the plane: the rim point lies along the in-plane radial direction.
  const Vec3 radial = Vec3{1.0, 1.0, 0.0} * (1.0 / std::sqrt(2.0));
  const Vec3 y = c + radial * 0.5e-3 + Vec3{0, 0, 0.1e-3};
  const WallContactGeometry h = contact_at(plate(), y);
  EXPECT_NEAR(h.gap, std::hypot(hole - 0.5e-3, 0.1e-3) - r, 1e-15);
  EXPECT_NEAR(h.normal.x, h.normal.y, 1e-12);
}

TEST(PlateWithHole, GapIsContinuousAcrossTheRim) {
  const Vec3 c = plate().hole_center;
  for (const double height : {0.45e-3, 0.1e-3, -0.3e-3}) {
    const double eps = 1e-12;
    const auto in = contact_at(plate(), c + Vec3{hole - eps, 0, height});
    const auto out = contact_at(plate(), c + Vec3{hole + eps, 0, height});
    EXPECT_NEAR(in.gap, out.gap, 1e-11) << height;
    EXPECT_NEAR(norm(in.normal - out.normal), 0.0, 1e-6) << height;
  }
}

TEST(PlateWithHole, IsTouchedFromBelowAsAThinPlate) {
  const WallContactGeometry g = contact_at(plate(), {0.01, 0.0, -0.4e-3});
  EXPECT_DOUBLE_EQ(g.gap, -0.1e-3);
  EXPECT_EQ(g.normal, (Vec3{0, 0, 1}));
  // Without a hole the plane stays one-sided (a floor pushes a tunnelled particle back up).
  const WallContactGeometry floor = contact_at(plate(0.0), {0.01, 0.0, -0.4e-3});
  EXPECT_DOUBLE_EQ(floor.gap, -0.9e-3);
  EXPECT_EQ(floor.normal, (Vec3{0, 0, -1}));
}

TEST(PlateWithHole, OnTheAxisThePullIsAxial) {
  const Vec3 c = plate().hole_center;
  const WallContactGeometry g = contact_at(plate(0.3e-3), c + Vec3{0, 0, 0.35e-3});
  EXPECT_NEAR(g.gap, std::hypot(0.35e-3, 0.3e-3) - r, 1e-15);
  EXPECT_EQ(g.normal, (Vec3{0, 0, -1}));
  EXPECT_FALSE(wall_contact(plate(), c, r, 0.0).has_value());
}

TEST(PlateWithHole, HoleMovesWithThePlate) {
  PlaneWall p = plate();
  p.velocity = {0.01, 0.0, 0.0};
  const Vec3 x = p.hole_center + Vec3{0.02, 0, 0.2e-3};  // over the hole at t = 2 s
  EXPECT_GT(contact_at(p, x, 0.0).gap, -r);              // t = 0: the face, 0.2 mm below
  EXPECT_NEAR(contact_at(p, x, 0.0).gap, 0.2e-3 - r, 1e-15);
  EXPECT_NEAR(contact_at(p, x, 2.0).gap, std::hypot(hole, 0.2e-3) - r, 1e-15);
}

MaterialPairTable glass(double friction = 0.0) {
  MaterialPairTable t({Material{2500.0, 1e7, 0.3}}, {{0.5}});
  t.set_friction(0, 0, friction, 0.0);
  return t;
}

Wall wall_of(const PlaneWall& p) {
  Wall w;
  w.shape = p;
  w.material = Material{2500.0, 1e7, 0.3};
  w.restitution = 0.5;
  return w;
}

FlowSettings open_box() {
  FlowSettings s;
  s.domain.lo = {-0.01, -0.01, -0.02};
  s.domain.hi = {0.01, 0.01, 0.01};
  s.gravity = {0, 0, -9.81};
  s.time_step = 1e-6;
  s.skin = 0.1e-3;
  return s;
}

ParticleInit sphere_at(const Vec3& x, double radius = r) {
  ParticleInit p;
  p.position = x;
  p.radius = radius;
  p.density = 2500.0;
  return p;
}

TEST(PlateWithHole, SmallSphereFallsThroughUntouched) {
  // A sphere narrower than the hole, dropped on its axis, falls freely through it.
  ParticleStore p;
  p.add(sphere_at(plate().hole_center + Vec3{0, 0, 2e-3}));
  FlowSimulation sim(p, glass(), HertzContact{}, DryModel{}, {wall_of(plate())}, open_box());
  for (int k = 0; k < 30000; ++k) sim.step();
  const double t = sim.time();
  EXPECT_NEAR(sim.particles().position[0].z, 2e-3 - 0.5 * 9.81 * t * t, 1e-9);
  EXPECT_LT(sim.particles().position[0].z, -r);  // through and below the plate
}

TEST(PlateWithHole, LargeSphereSettlesOnTheRim) {
  // A sphere wider than the hole rests on the rim with its centre sqrt(r^2 - a^2) above the
  // plate (less the Hertz overlap, ~1 um here), wherever it was dropped near the axis.
  constexpr double a = 0.3e-3;
  const PlaneWall w = plate(a);
  ParticleStore p;
  p.add(sphere_at(w.hole_center + Vec3{0.05e-3, -0.03e-3, 0.6e-3}));
  FlowSimulation sim(p, glass(0.5), HertzContact{}, DryModel{}, {wall_of(w)}, open_box());
  for (int k = 0; k < 200000; ++k) sim.step();
  const Vec3 x = sim.particles().position[0];
  const double m = sim.particles().mass[0];
  const double e_star = effective_modulus(Material{2500, 1e7, 0.3}, Material{2500, 1e7, 0.3});
  const double overlap = std::pow(3.0 * m * 9.81 / (4.0 * e_star * std::sqrt(r)), 2.0 / 3.0);
  EXPECT_NEAR(x.z, std::sqrt(r * r - a * a), 2.0 * overlap);
  EXPECT_LT(norm(sim.particles().velocity[0]), 1e-4);
}

TEST(PlateWithHole, ScenarioKeysAreReadAndChecked) {
  const std::string head = R"(
[domain]
lo = [-0.01, -0.01, -0.01]
hi = [0.01, 0.01, 0.01]
[simulation]
steps = 1
[[insert]]
method = "lattice"
lo = [0.0, 0.0, 0.0]
hi = [0.002, 0.002, 0.002]
radius = 0.0005
[[wall]]
type = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 2.0]
)";
  const ScenarioSpec s =
      parse_scenario(head + "hole_radius = 0.003\nhole_center = [0.001, 0.0, 0.5]\n", "s.toml");
  const auto& p = std::get<PlaneWall>(s.walls.at(0).shape);
  EXPECT_EQ(p.hole_radius, 0.003);
  EXPECT_EQ(p.hole_center, (Vec3{0.001, 0.0, 0.0}));  // projected onto the plane
  EXPECT_THROW(parse_scenario(head + "hole_center = [0.0, 0.0, 0.0]\n", "s.toml"), InputError);
  EXPECT_THROW(parse_scenario(head + "hole_radius = -1.0\n", "s.toml"), InputError);
}

/// A drum cross-section (axis y through the origin, gravity -z) filled below a free surface
/// z = z0 + tan(theta) u with u = -x (the analysis' horizontal for this axis): random spheres
/// below the surface and one row whose tops lie exactly on it.
FlowSimulation drum_state(double theta, double z0, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  ParticleStore p;
  const double slope = std::tan(theta);
  for (double u = -0.02; u <= 0.02; u += 0.001) {
    p.add(sphere_at({-u, 0.0, z0 + slope * u - r}));
    for (int k = 0; k < 5; ++k) {
      const double v = z0 + slope * u - r - (1.0 + 10.0 * uni(rng)) * 2.0 * r;
      p.add(sphere_at({-u + (uni(rng) - 0.5) * 0.8e-3, 0.003 * uni(rng), v}));
    }
  }
  FlowSettings s = open_box();
  s.domain.lo = {-0.05, -0.05, -0.05};
  s.domain.hi = {0.05, 0.05, 0.05};
  return {p, glass(), HertzContact{}, DryModel{}, {}, s};
}

TEST(ReposeAngle, RecoversTheSurfaceAngle) {
  ReposeAngleSettings settings;
  settings.axis = {0, 1, 0};
  const ReposeAngleAnalysis analysis(settings);
  for (const double deg : {-20.0, 5.0, 31.0}) {
    const FlowSimulation sim = drum_state(deg * pi / 180.0, 0.002, 7);
    const std::vector<double> row = analysis.sample(sim);
    ASSERT_EQ(row.size(), analysis.columns().size());
    // The top rows lie exactly on the line; the random spheres below never reach it.
    EXPECT_NEAR(row[0], deg, 1e-9) << deg;
    EXPECT_GT(row[2], 5.0);
  }
}

TEST(ReposeAngle, ResultsAverageTheLastPartOfTheRun) {
  ReposeAngleSettings settings;
  settings.axis = {0, 1, 0};
  settings.average_from = 0.5;
  const ReposeAngleAnalysis analysis(settings);
  const FlowSimulation sim = drum_state(0.5, 0.0, 1);  // sim.time() = 0: everything averages
  AnalysisTable table;
  table.columns = analysis.columns();
  for (int k = 0; k < 4; ++k) {
    table.time.push_back(0.0);
    table.rows.push_back({-30.0 - k, 0.0, 10.0});  // 30, 31, 32, 33 deg turning the other way
  }
  const auto results = analysis.results(table, sim);
  EXPECT_EQ(results.at(0).name, "repose_angle");
  EXPECT_DOUBLE_EQ(results.at(0).value, 31.5);
  EXPECT_NEAR(results.at(1).value, std::sqrt(5.0 / 3.0), 1e-12);  // sample std of 30..33
  EXPECT_EQ(results.at(0).unit, "deg");
}

TEST(Discharge, CountsTheMassBelowTheOutletAndFitsTheSteadyRate) {
  DischargeSettings settings;
  settings.outlet_point = {0, 0, 0};
  const DischargeAnalysis analysis(settings);
  ParticleStore p;
  for (int k = 0; k < 10; ++k) p.add(sphere_at({0.0, 0.0, (k < 3 ? -1.0 : 1.0) * 0.002 * (k + 1)}));
  FlowSimulation sim(p, glass(), HertzContact{}, DryModel{}, {}, open_box());
  const std::vector<double> row = analysis.sample(sim);
  const double m = sim.particles().mass[0];
  EXPECT_NEAR(row[0], 3.0 * m, 1e-15);
  EXPECT_EQ(row[1], 3.0);
  // A start-up, a steady rate of 2 g/s from 0.2 s, and the silo emptied (10 g) at 5.2 s.
  AnalysisTable table;
  for (int k = 0; k <= 600; ++k) {
    const double t = 0.01 * k;
    const double steady = std::min(10e-3, 2e-3 * (t - 0.2));
    const double mass = t < 0.2 ? 0.0 : steady + (t < 0.5 ? 0.3e-3 * std::sin(10 * t) : 0.0);
    table.time.push_back(t);
    table.rows.push_back({std::max(0.0, mass), 0.0});
  }
  const auto results = analysis.results(table, sim);
  EXPECT_EQ(results.at(0).name, "mass_flow_rate");
  EXPECT_NEAR(results.at(0).value, 2e-3, 1e-12);
  EXPECT_EQ(results.at(0).unit, "kg/s");
  EXPECT_DOUBLE_EQ(results.at(1).value, 10e-3);
}

TEST(Analysis, ReadersDefaultToTheScenarioGeometryAndCheckKeys) {
  ScenarioSpec s;
  CylinderWall drum;
  drum.axis = {1, 0, 0};
  drum.radius = 0.03;
  PlaneWall floor = plate();
  Wall drum_wall;
  drum_wall.name = "drum";
  drum_wall.shape = drum;
  Wall floor_wall;
  floor_wall.name = "floor";
  floor_wall.shape = floor;
  s.walls = {drum_wall, floor_wall};
  const auto read = [&](const std::string& text) {
    const toml::table t = toml::parse(text);
    TomlTableReader reader(&t, "a.toml", "analysis");
    auto a = read_analysis(reader, s);
    reader.finish();
    return a;
  };
  EXPECT_EQ(read("kind = 'repose_angle'")->kind(), "repose_angle");
  EXPECT_EQ(read("kind = 'discharge'\nfit_from = 0.1")->kind(), "discharge");
  EXPECT_THROW(read("kind = 'discharge'\nfit_from = 0.8\nfit_to = 0.5"), InputError);
  EXPECT_THROW(read("kind = 'repose_angle'\naxis = [0.0, 0.0, 1.0]"), InputError);
  EXPECT_THROW(read("kind = 'repose_angle'\ncentral_fraction = 0.0"), InputError);
  EXPECT_THROW(read("kind = 'chute'"), InputError);
}

}  // namespace
}  // namespace pendular
