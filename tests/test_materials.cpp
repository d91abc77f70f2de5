// Materials per group ([[material]], [[material_pair]], `insert.material`): each group's
// particles get their material's density, unlike materials mix (restitution sqrt(e_a e_b),
// friction the smaller) unless a [[material_pair]] says otherwise, and a head-on collision of a
// glass and a steel sphere in the engine gives that restitution and the Hertz peak overlap of
// the mixed E* (closed form).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>
#include "pendular/core/constants.hpp"
#include "pendular/core/error.hpp"
#include "pendular/scenario/scenario_setup.hpp"
#include "pendular/scenario/scenario_spec.hpp"

#include "test_support.hpp"

namespace pendular {
namespace {

using testing::TempFile;

constexpr double glass_radius = 0.001;
constexpr double steel_radius = 0.0015;
constexpr double speed = 0.5;  // m/s, the glass sphere towards the steel one

/// A glass sphere moving at `speed` along x onto a steel sphere at rest, no gravity.
std::string collision(const std::string& extra) {
  return R"(name = "glass-on-steel"
[domain]
lo = [0.0, 0.0, 0.0]
hi = [0.02, 0.01, 0.01]
[particles]
density = 2500.0
youngs_modulus = 6e10
poisson_ratio = 0.22
restitution = 0.81
friction = 0.4
[[material]]
name = "steel"
density = 7800.0
youngs_modulus = 2e11
poisson_ratio = 0.3
restitution = 0.64
friction = 0.2
rolling_friction = 0.01
[model]
name = "dry"
[simulation]
time_step = 1e-8
steps = 1
gravity = [0.0, 0.0, 0.0]
[output]
progress = false
[[insert]]
method = "file"
file = "glass.csv"
velocity = [0.5, 0.0, 0.0]
[[insert]]
method = "file"
file = "steel.csv"
material = "steel"
)" + extra;
}

struct Pair {
  TempFile file;
  explicit Pair(const std::string& extra) : file("pair.toml", collision(extra)) {
    std::ofstream(file.dir() / "glass.csv") << "x,y,z,radius\n0.004,0.005,0.005,0.001\n";
    std::ofstream(file.dir() / "steel.csv") << "x,y,z,radius\n0.0066,0.005,0.005,0.0015\n";
  }
};

double mass_of(double radius, double density) {
  return sphere_volume(radius) * density;
}

TEST(Materials, EachGroupHasItsMaterialsDensityAndTheMixedPairProperties) {
  const Pair pair("");
  const ScenarioSpec spec = load_scenario(pair.file.path());
  ASSERT_EQ(spec.materials.size(), 2U);
  const FlowSimulation sim = make_flow_simulation(spec);
  const ParticleStore& p = sim.particles();
  ASSERT_EQ(p.size(), 2U);
  for (std::size_t k = 0; k < 2; ++k) {
    const bool steel = p.material[k] == 1;
    EXPECT_DOUBLE_EQ(p.radius[k], steel ? steel_radius : glass_radius);
    EXPECT_DOUBLE_EQ(p.mass[k], mass_of(p.radius[k], steel ? 7800.0 : 2500.0));
  }
  const MaterialPairTable table = material_table(spec);
  EXPECT_DOUBLE_EQ(table.of(0, 0).restitution, 0.81);
  EXPECT_DOUBLE_EQ(table.of(1, 1).restitution, 0.64);
  EXPECT_DOUBLE_EQ(table.of(0, 1).restitution, std::sqrt(0.81 * 0.64));
  EXPECT_DOUBLE_EQ(table.of(1, 0).friction, 0.2);
  EXPECT_DOUBLE_EQ(table.of(0, 1).rolling_friction, 0.0);
  EXPECT_DOUBLE_EQ(table.of(1, 1).rolling_friction, 0.01);
  const Material glass{2500.0, 6e10, 0.22};
  const Material steel{7800.0, 2e11, 0.3};
  EXPECT_DOUBLE_EQ(table.of(0, 1).effective_modulus, effective_modulus(glass, steel));
}

TEST(Materials, AMaterialPairTableOverridesTheMixing) {
  const Pair pair(R"(
[[material_pair]]
materials = ["steel", "particles"]
restitution = 0.5
friction = 0.3
)");
  const MaterialPairTable table = material_table(load_scenario(pair.file.path()));
  EXPECT_DOUBLE_EQ(table.of(0, 1).restitution, 0.5);
  EXPECT_DOUBLE_EQ(table.of(1, 0).restitution, 0.5);
  EXPECT_DOUBLE_EQ(table.of(0, 1).friction, 0.3);
  EXPECT_DOUBLE_EQ(table.of(1, 1).restitution, 0.64);  // untouched
}

struct Outcome {
  double restitution = 0.0;
  double peak_overlap = 0.0;
};

/// Steps the head-on collision to its end: the restitution from the velocities along x and the
/// deepest overlap.
Outcome collide(const ScenarioSpec& spec) {
  FlowSimulation sim = make_flow_simulation(spec);
  const auto glass = [&] { return sim.particles().material[0] == 0 ? 0U : 1U; };
  Outcome o;
  double approach = speed;
  for (int k = 0; k < 200000; ++k) {
    sim.step();
    const ParticleStore& p = sim.particles();
    const std::size_t g = glass();
    const std::size_t s = 1 - g;
    const double distance = norm(p.position[s] - p.position[g]);
    o.peak_overlap = std::max(o.peak_overlap, p.radius[0] + p.radius[1] - distance);
    approach = p.velocity[g].x - p.velocity[s].x;
    if (distance > p.radius[0] + p.radius[1] && approach < 0.0) break;
  }
  o.restitution = -approach / speed;
  return o;
}

// e of the mixed pair (sqrt(0.81 * 0.64) = 0.72) to 1e-3, the measured restitution of the dry
// Hertz law with its damping (docs/physics.md §2); and, without damping (e = 1), the peak
// overlap of Hertz's closed form delta = (15 m_eff v^2 / (16 E* sqrt(r_eff)))^(2/5) to 1e-3.
TEST(Materials, AGlassSteelCollisionHasTheMixedRestitutionAndModulus) {
  const Pair pair("");
  EXPECT_NEAR(collide(load_scenario(pair.file.path())).restitution, 0.72, 1e-3);
  const ScenarioSpec elastic =
      load_scenario(pair.file.path(), {"particles.restitution=1.0", "material[0].restitution=1.0"});
  const Outcome o = collide(elastic);
  EXPECT_NEAR(o.restitution, 1.0, 1e-3);
  const double m1 = mass_of(glass_radius, 2500.0);
  const double m2 = mass_of(steel_radius, 7800.0);
  const double m_eff = m1 * m2 / (m1 + m2);
  const double r_eff = glass_radius * steel_radius / (glass_radius + steel_radius);
  const double e_star = effective_modulus({2500.0, 6e10, 0.22}, {7800.0, 2e11, 0.3});
  const double hertz =
      std::pow(15.0 * m_eff * speed * speed / (16.0 * e_star * std::sqrt(r_eff)), 0.4);
  EXPECT_NEAR(o.peak_overlap / hertz, 1.0, 1e-3) << o.peak_overlap << " vs " << hertz;
}

// The frames carry each particle's material and its force and torque, read back by VTK.
TEST(Materials, FramesCarryTheMaterialForceAndTorque) {
  const Pair pair("");
  // Touching, overlapped by 2 um (0.2 % of the smaller radius), at the start.
  std::ofstream(pair.file.dir() / "steel.csv") << "x,y,z,radius\n0.006498,0.005,0.005,0.0015\n";
  const auto out = pair.file.dir() / "out";
  const auto r = testing::run_pendular(
      "run " + testing::quoted(pair.file.path()) + " --set 'output.directory=\"" + out.string() +
      "\"' --set simulation.steps=10 --set output.vtk_interval=1e-8");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto frame =
      testing::run_command(std::string{"python3 "} + PENDULAR_SOURCE_DIR + "/tests/read_vtp.py " +
                           (out / "particles_0000000000.vtp").string());
  ASSERT_EQ(frame.exit_code, 0) << frame.output;
  const auto j = nlohmann::json::parse(frame.output);
  const auto& data = j["point_data"];
  ASSERT_TRUE(data.contains("material")) << frame.output;
  ASSERT_TRUE(data.contains("force"));
  ASSERT_TRUE(data.contains("torque"));
  const std::vector<int> materials = data["material"].get<std::vector<int>>();
  ASSERT_EQ(materials.size(), 2U);
  EXPECT_EQ(materials[0] + materials[1], 1) << "one glass, one steel";
  // In contact: equal and opposite forces along x.
  const auto& force = data["force"];
  EXPECT_GT(std::abs(force[0][0].get<double>()), 0.0);
  EXPECT_NEAR(force[0][0].get<double>() + force[1][0].get<double>(), 0.0,
              1e-9 * std::abs(force[0][0].get<double>()));
  // The contact line with its force split: a dry pair has only the solid contact, whose
  // elastic part is the normal_force and whose total magnitude the particles feel.
  const auto& cells = j["cell_data"];
  ASSERT_EQ(j["lines"].size(), 1U);
  const std::size_t line = 2;  // after the two vertex cells
  EXPECT_GT(cells["contact_force"][line].get<double>(), 0.0);
  EXPECT_GT(cells["normal_force"][line].get<double>(), 0.0);
  EXPECT_EQ(cells["viscous_force"][line].get<double>(), 0.0);
  EXPECT_EQ(cells["capillary_force"][line].get<double>(), 0.0);
  EXPECT_EQ(cells["tangential_force"][line].get<double>(), 0.0);  // head-on
  // The series has each material's count and kinetic energy.
  std::istringstream series(testing::slurp(out / "series.csv"));
  std::string header;
  std::string row;
  std::getline(series, header);
  std::getline(series, row);
  EXPECT_NE(header.find(",particles_particles,kinetic_energy_particles,particles_steel,"
                        "kinetic_energy_steel"),
            std::string::npos)
      << header;
  std::vector<std::string> cells_of_row;
  std::stringstream split(row);
  for (std::string c; std::getline(split, c, ',');) cells_of_row.push_back(c);
  ASSERT_EQ(cells_of_row.size(), 21U) << row;
  EXPECT_EQ(cells_of_row[17], "1");
  EXPECT_EQ(cells_of_row[19], "1");
  const double glass_energy = 0.5 * mass_of(glass_radius, 2500.0) * speed * speed;
  EXPECT_NEAR(std::stod(cells_of_row[18]) / glass_energy, 1.0, 1e-6);  // the glass moves
  EXPECT_EQ(std::stod(cells_of_row[20]), 0.0);                         // the steel is at rest
}

std::string error_of(const std::string& extra, const std::vector<std::string>& set = {}) {
  const Pair pair(extra);
  try {
    (void)load_scenario(pair.file.path(), set);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Materials, BadMaterialsAreRefusedNamingTheKey) {
  EXPECT_NE(
      error_of("", {"insert[1].material=\"brass\""})
          .find(
              "key 'insert[1].material': unknown value \"brass\"; valid: one of particles, steel"),
      std::string::npos)
      << error_of("", {"insert[1].material=\"brass\""});
  EXPECT_NE(error_of("[[material]]\nname = \"steel\"\n").find("already there"), std::string::npos);
  EXPECT_NE(error_of("[[material_pair]]\nmaterials = [\"steel\", \"brass\"]\n")
                .find("no material named 'brass'"),
            std::string::npos);
  EXPECT_NE(error_of("[[material_pair]]\nmaterials = [\"steel\"]\n").find("two material names"),
            std::string::npos);
}

}  // namespace
}  // namespace pendular
