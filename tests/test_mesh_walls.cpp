// [[wall]] type = "mesh": a triangulated floor is the plane it triangulates. A sphere dropped on
// it bounces and settles as on the analytic plane wall, dry and wet (bridges and films on the
// mesh as on the plane), where it lands on a face, across an edge or on a vertex.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "pendular/core/constants.hpp"
#include "test_support.hpp"

namespace pendular {
namespace {

using testing::run_pendular;
using testing::slurp;
using testing::TempFile;
namespace fs = std::filesystem;

/// A binary STL of the square [−0.012, 0.012]² of z = 0 in n² cells of two triangles.
void write_floor(const fs::path& file, int n) {
  std::vector<testing::StlTriangle> triangles;
  const double h = 0.024 / n;
  const auto at = [](double x, double y) {
    return std::array<float, 3>{static_cast<float>(x), static_cast<float>(y), 0.0F};
  };
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double x0 = -0.012 + i * h;
      const double y0 = -0.012 + j * h;
      triangles.push_back({at(x0, y0), at(x0 + h, y0), at(x0 + h, y0 + h)});
      triangles.push_back({at(x0, y0), at(x0 + h, y0 + h), at(x0, y0 + h)});
    }
  }
  testing::write_binary_stl(file, triangles);
}

/// One sphere at (x, y) dropped from 3 mm onto the floor: `floor` is the [[wall]] table.
std::string drop(double x, double y, const std::string& model, const std::string& floor) {
  return fmt::format(R"(
[domain]
lo = [-0.012, -0.012, -0.002]
hi = [0.012, 0.012, 0.02]
[particles]
density = 2500.0
youngs_modulus = 1e7
poisson_ratio = 0.3
restitution = 0.1
friction = 0.5
[model]
name = "{}"
[liquid]
viscosity = 0.01
[simulation]
time_step = 2e-6
steps = 25000
[output]
series_interval = 2e-5
[[insert]]
method = "file"
file = "sphere.csv"
{}
)",
                     model, floor) +
         fmt::format("# at {} {}\n", x, y);
}

std::vector<std::vector<double>> series(const fs::path& dir) {
  std::istringstream in(slurp(dir / "series.csv"));
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

/// Runs DIR/plane.toml and DIR/mesh.toml into DIR/plane and DIR/mesh.
void run_plane_and_mesh(const fs::path& dir) {
  for (const char* name : {"plane", "mesh"}) {
    const auto r = run_pendular(fmt::format("run {} --quiet --set 'output.directory=\"{}\"'",
                                            (dir / (std::string{name} + ".toml")).string(),
                                            (dir / name).string()));
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
}

void expect_same_run(double x, double y, const std::string& model, double liquid) {
  TempFile floor_file("floor.stl", "");
  write_floor(floor_file.path(), 6);
  const fs::path dir = floor_file.dir();
  std::ofstream(dir / "sphere.csv")
      << fmt::format("x,y,z,radius,liquid_content\n{},{},0.003,0.001,{}\n", x, y, liquid);
  // The plane reports its load as the mesh does by default: the force and torque on the wall
  // are compared too.
  const std::string plane = R"([[wall]]
type = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
report_load = true)";
  const std::string mesh = R"([[wall]]
type = "mesh"
file = "floor.stl")";
  std::ofstream(dir / "plane.toml") << drop(x, y, model, plane);
  std::ofstream(dir / "mesh.toml") << drop(x, y, model, mesh);
  ASSERT_NO_FATAL_FAILURE(run_plane_and_mesh(dir));
  const auto a = series(dir / "plane");
  const auto b = series(dir / "mesh");
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 200U);
  // Each column against its own largest value (a speed near zero at rest has no relative
  // digits of its own).
  // digits of its own), with a floor of 1e-15 in the column's units: a spin the plane never
  // gives (rotational energy exactly 0) is 1e-30 J on the mesh, whose triangles' float
  // vertices lie within 1e-9 of the plane's lines.
  std::vector<double> scale(a.front().size(), 1e-15);
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t c = 0; c < a[i].size(); ++c)
      scale[c] = std::max({scale[c], std::abs(a[i][c]), std::abs(b[i][c])});
  }
  // The load on the wall (the last 7 columns): its force's components against the largest
  // force, its torque's against the largest torque. The mesh's float vertices tilt its normal
  // by ~1e-9, which puts that fraction of the normal force into x and y where the plane has
  // none.
  const std::size_t f = scale.size() - 7;
  const double force_scale = std::max({scale[f], scale[f + 1], scale[f + 2]});
  const double torque_scale = std::max({scale[f + 3], scale[f + 4], scale[f + 5]});
  for (std::size_t c = 0; c < 3; ++c) {
    scale[f + c] = force_scale;
    scale[f + 3 + c] = torque_scale;
  }
  double worst = 0.0;
  std::size_t worst_column = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].size(), b[i].size());
    for (std::size_t c = 0; c < a[i].size(); ++c) {
      const double d = std::abs(a[i][c] - b[i][c]) / scale[c];
      if (d > worst) {
        worst = d;
        worst_column = c;
      }
    }
  }
  EXPECT_LT(worst, 1e-12) << "at " << x << ", " << y << " (" << model << "), column "
                          << worst_column;
  // It did land and settle: in wall contact at the end, at rest.
  EXPECT_GT(b.back()[8], 0.0);
  EXPECT_LT(b.back()[5], 0.01);
  // At rest on the floor (dry) the sphere weighs on it with m g, at its own (x, y): the load's
  // columns follow the global ones (force x..z, torque x..z about the origin, power).
  if (liquid == 0.0) {
    const double weight = 2500.0 * 4.0 / 3.0 * pi * 1e-9 * 9.81;
    EXPECT_NEAR(b.back()[f + 2], -weight, 1e-6 * weight);
    EXPECT_NEAR(b.back()[f + 3], -y * weight, 1e-5 * weight * 0.001);  // (x, y, 0) × (0, 0, −W)
    EXPECT_NEAR(b.back()[f + 4], x * weight, 1e-5 * weight * 0.001);
    EXPECT_EQ(b.back()[f + 6], 0.0);  // a wall at rest delivers no power
  }
}

TEST(MeshWall, SphereOnATriangulatedFloorIsTheSphereOnThePlaneDry) {
  expect_same_run(0.0011, 0.0007, "dry", 0.0);  // on a face
  expect_same_run(0.002, 0.002, "dry", 0.0);    // on a cell diagonal (shared edge)
  expect_same_run(0.004, 0.004, "dry", 0.0);    // on a vertex where six triangles meet
}

TEST(MeshWall, SphereOnATriangulatedFloorIsTheSphereOnThePlaneWet) {
  expect_same_run(0.0011, 0.0007, "washino", 0.01);
  expect_same_run(0.004, 0.004, "easo", 0.01);
}

/// A sphere set rolling at (vx, vy) across a coarse triangulated floor (4 x 4 cells of 6 mm, so
/// it crosses faces, shared edges and vertices), against the same sphere on the plane: every
/// column of the series as on the plane, and the floor's normal force m g throughout, with no
/// spike where the contact passes from one triangle to the next.
void expect_same_roll(double x, double y, double vx, double vy) {
  TempFile floor_file("floor.stl", "");
  write_floor(floor_file.path(), 4);
  const fs::path dir = floor_file.dir();
  std::ofstream(dir / "sphere.csv")
      << fmt::format("x,y,z,radius,vx,vy,vz\n{},{},0.000999,0.001,{},{},0\n", x, y, vx, vy);
  const auto scenario = [](const std::string& floor) {
    return std::string{R"(
[domain]
lo = [-0.012, -0.012, -0.002]
hi = [0.012, 0.012, 0.02]
[particles]
density = 2500.0
youngs_modulus = 1e7
poisson_ratio = 0.3
restitution = 0.1
friction = 0.5
[simulation]
time_step = 2e-6
duration = 0.25
[output]
series_interval = 2e-5
[[insert]]
method = "file"
file = "sphere.csv"
)"} + floor;
  };
  std::ofstream(dir / "plane.toml") << scenario(R"([[wall]]
type = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
report_load = true
)");
  std::ofstream(dir / "mesh.toml") << scenario(R"([[wall]]
type = "mesh"
file = "floor.stl"
)");
  ASSERT_NO_FATAL_FAILURE(run_plane_and_mesh(dir));
  const auto a = series(dir / "plane");
  const auto b = series(dir / "mesh");
  ASSERT_EQ(a.size(), b.size());
  const std::size_t f = a.front().size() - 7;
  double worst = 0.0;
  for (std::size_t c = 0; c < a.front().size(); ++c) {
    double scale = 1e-15;
    for (std::size_t i = 0; i < a.size(); ++i)
      scale = std::max({scale, std::abs(a[i][c]), std::abs(b[i][c])});
    for (std::size_t i = 0; i < a.size(); ++i)
      worst = std::max(worst, std::abs(a[i][c] - b[i][c]) / scale);
  }
  EXPECT_LT(worst, 1e-12) << "rolling from " << x << ", " << y;
  // Rolling after the first 0.05 s (the sliding start, the settling bounce): the floor carries
  // the weight at every row, and the sphere keeps its kinetic energy.
  const double weight = 2500.0 * 4.0 / 3.0 * pi * 1e-9 * 9.81;
  double energy_low = 1e300;
  double energy_high = 0.0;
  for (const auto& row : b) {
    if (row[0] < 0.05) continue;
    EXPECT_NEAR(row[f + 2], -weight, 1e-6 * weight) << "at t = " << row[0];
    energy_low = std::min(energy_low, row[1]);
    energy_high = std::max(energy_high, row[1]);
  }
  EXPECT_GT(energy_low, 0.0);
  EXPECT_LT(energy_high - energy_low, 1e-6 * energy_high);
}

TEST(MeshWall, ASphereRollingAcrossEdgesAndVerticesRollsAsOnThePlane) {
  expect_same_roll(-0.0091, -0.0083, 0.05, 0.02);  // across faces and edges of both kinds
  expect_same_roll(-0.009, -0.009, 0.04, 0.04);    // along the shared diagonals, over vertices
}

/// An ASCII STL of the paddle: the rectangle x in [0.002, 0.010], z in [-0.004, 0.004] of y = 0.
void write_paddle(const fs::path& file) {
  std::ofstream(file) << R"(solid paddle
facet normal 0 1 0
outer loop
vertex 0.002 0 -0.004
vertex 0.010 0 -0.004
vertex 0.010 0 0.004
endloop
endfacet
facet normal 0 1 0
outer loop
vertex 0.002 0 -0.004
vertex 0.010 0 0.004
vertex 0.002 0 0.004
endloop
endfacet
endsolid paddle
)";
}

/// The paddle (write_paddle) and a sphere at rest at (6, 1.5, 0) mm ahead of it, no gravity, an
/// undamped Hertz contact, series every step and frames every 10 ms: `scenario` with the run's
/// first `duration` (s) and `tail` (its walls, stages, analysis).
void write_paddle_scenario(const fs::path& scenario, double duration, const std::string& tail) {
  write_paddle(scenario.parent_path() / "paddle.stl");
  std::ofstream(scenario.parent_path() / "sphere.csv") << "x,y,z,radius\n0.006,0.0015,0,0.001\n";
  std::ofstream(scenario) << fmt::format(R"(
[domain]
lo = [-0.03, -0.03, -0.01]
hi = [0.03, 0.03, 0.01]
[particles]
density = 2500.0
youngs_modulus = 1e7
poisson_ratio = 0.3
restitution = 1.0
[simulation]
time_step = 1e-6
duration = {}
gravity = [0.0, 0.0, 0.0]
[output]
series_interval = 1e-6
vtk_interval = 0.01
[[insert]]
method = "file"
file = "sphere.csv"
)",
                                         duration) +
                                 tail;
}

// A paddle spinning about z strikes a sphere (no gravity, no friction, undamped Hertz contact):
// the work its drive delivers, the integral of the reported power, is the sphere's kinetic
// energy afterwards, and while they touch the torque is (contact point) x (force). This checks
// the series' mesh force, torque about the pivot and power together.
TEST(MeshWall, ASpinningPaddlesDriveWorkIsTheEnergyItGivesTheSphere) {
  TempFile scenario("paddle.toml", "");
  const fs::path dir = scenario.dir();
  write_paddle_scenario(scenario.path(), 0.03, R"(
[[wall]]
name = "paddle"
type = "mesh"
file = "paddle.stl"
angular_velocity = [0.0, 0.0, 20.0]
[analysis]
kind = "wall_load"
interval = 1e-6
average_from = 0.0
)");
  const auto r = run_pendular(fmt::format("run {} --quiet --set 'output.directory=\"{}\"'",
                                          scenario.path().string(), (dir / "out").string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string header = slurp(dir / "out" / "series.csv").substr(0, 400);
  ASSERT_NE(header.find("paddle_force_x,paddle_force_y,paddle_force_z,paddle_torque_x,"
                        "paddle_torque_y,paddle_torque_z,paddle_power"),
            std::string::npos)
      << header;
  const auto rows = series(dir / "out");
  const std::size_t f = rows.front().size() - 7;
  double work = 0.0;
  double peak_torque = 0.0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    work += 0.5 * (rows[i][f + 6] + rows[i - 1][f + 6]) * (rows[i][0] - rows[i - 1][0]);
    // The paddle's force lies in the x-y plane and its torque along z, |T| <= |F| x 10 mm.
    const double force = std::hypot(rows[i][f], rows[i][f + 1]);
    EXPECT_LE(std::abs(rows[i][f + 5]), force * 0.0101 + 1e-15) << rows[i][0];
    EXPECT_LE(std::abs(rows[i][f + 2]), 1e-12 * (force + 1e-12)) << rows[i][0];
    peak_torque = std::max(peak_torque, std::abs(rows[i][f + 5]));
  }
  const double energy = rows.back()[1];  // kinetic_energy
  ASSERT_GT(energy, 1e-7);               // it was struck: ~0.5 m (0.24 m/s)^2 = 3e-7 J
  EXPECT_GT(peak_torque, 0.0);
  EXPECT_LT(rows.back()[f + 6], 1e-15);      // and has left the paddle
  EXPECT_NEAR(work, energy, 1e-5 * energy);  // measured: 1.4e-7
  // The wall_load analysis samples the same loads: its mean power over the run is the work
  // per unit time, its mean torque about the paddle's axis (z) that of the series.
  const auto summary = nlohmann::json::parse(slurp(dir / "out" / "summary.json"));
  std::map<std::string, double> results;
  for (const auto& x : summary.at("analysis").at("results"))
    results[x.at("name").get<std::string>()] = x.at("value").get<double>();
  const double duration = rows.back()[0];
  EXPECT_NEAR(results.at("mean_power") * duration, energy, 1e-3 * energy);
  double torque = 0.0;
  for (const auto& row : rows) torque += row[f + 5];
  EXPECT_NEAR(results.at("mean_torque"), torque / static_cast<double>(rows.size()),
              1e-6 * peak_torque);
  EXPECT_LT(results.at("mean_torque"), 0.0);  // the sphere resists the paddle's turn (+z)
}

/// The paddle set turning by a stage (`walls`: the [[wall]] and [[stage]] tables after 5 ms at
/// the start) strikes the sphere, and the drive's work is still the energy it gives; the walls'
/// last frame (at 40 ms) shows the paddle at `angle`.
void expect_staged_paddle(const std::string& walls, double angle) {
  TempFile scenario("paddle.toml", "");
  const fs::path dir = scenario.dir();
  write_paddle_scenario(scenario.path(), 0.005, walls);
  const auto r = run_pendular(fmt::format("run {} --quiet --set 'output.directory=\"{}\"'",
                                          scenario.path().string(), (dir / "out").string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto rows = series(dir / "out");
  const std::size_t f = rows.front().size() - 7;
  double work = 0.0;
  // A wall a stage adds has nan in its columns before it is there.
  const auto power = [&](std::size_t i) {
    return std::isnan(rows[i][f + 6]) ? 0.0 : rows[i][f + 6];
  };
  for (std::size_t i = 1; i < rows.size(); ++i)
    work += 0.5 * (power(i) + power(i - 1)) * (rows[i][0] - rows[i - 1][0]);
  const double energy = rows.back()[1];
  ASSERT_GT(energy, 1e-7);
  EXPECT_LT(rows.back()[f + 6], 1e-15);  // it has left the paddle
  EXPECT_NEAR(work, energy, 1e-5 * energy);
  // The last frame's paddle: its outer edge at 10 mm, turned by `angle`.
  const std::string python =
      std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const auto frame = testing::run_command(python + " " PENDULAR_SOURCE_DIR "/tests/read_vtp.py " +
                                          (dir / "out" / "walls_0000040000.vtp").string());
  ASSERT_EQ(frame.exit_code, 0) << frame.output;
  std::size_t outer = 0;
  const auto read = nlohmann::json::parse(frame.output);
  for (const auto& p : read.at("points")) {
    const double x = p.at(0).get<double>();
    const double y = p.at(1).get<double>();
    if (std::hypot(x, y) < 0.005) continue;  // the inner edge, at 2 mm
    ++outer;
    EXPECT_NEAR(x, 0.010 * std::cos(angle), 1e-15);  // an ASCII STL's vertices are doubles
    EXPECT_NEAR(y, 0.010 * std::sin(angle), 1e-15);
  }
  EXPECT_EQ(outer, 2U);
}

// A stage changes the paddle's spin: it turns back at -10 rad/s for 5 ms, then forward at
// 20 rad/s from the angle it has reached.
TEST(MeshWall, AStageChangesAMeshsSpinFromTheAngleItHasReached) {
  expect_staged_paddle(R"(
[[wall]]
name = "paddle"
type = "mesh"
file = "paddle.stl"
angular_velocity = [0.0, 0.0, -10.0]
[[stage]]
name = "forward"
duration = 0.035
[[stage.move]]
wall = "paddle"
angular_velocity = [0.0, 0.0, 20.0]
)",
                       -10.0 * 0.005 + 20.0 * 0.035);
}

// A spinning paddle added by a stage turns from the pose its file gives, at the stage's start.
TEST(MeshWall, AMeshAStageAddsTurnsFromItsGivenPose) {
  expect_staged_paddle(R"(
[[stage]]
name = "stir"
duration = 0.035
[[stage.wall]]
name = "paddle"
type = "mesh"
file = "paddle.stl"
angular_velocity = [0.0, 0.0, 20.0]
)",
                       20.0 * 0.035);
}

TEST(MeshWall, AMissingOrBrokenStlIsRefusedAtItsKey) {
  TempFile scenario("s.toml", "");
  const fs::path dir = scenario.dir();
  std::ofstream(dir / "sphere.csv") << "x,y,z,radius\n0,0,0.003,0.001\n";
  std::ofstream(dir / "broken.stl") << "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0\n";
  for (const char* file : {"nope.stl", "broken.stl"}) {
    std::ofstream(scenario.path())
        << drop(0.0, 0.0, "dry", fmt::format("[[wall]]\ntype = \"mesh\"\nfile = \"{}\"", file));
    const auto r = run_pendular(fmt::format("run {} --quiet", scenario.path().string()));
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("key 'wall[0].file'"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(file), std::string::npos) << r.output;
  }
}

}  // namespace
}  // namespace pendular
