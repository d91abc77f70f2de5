// A sharp internal corner of one mesh is two walls: a sphere pressed into the corner of an
// L-shaped mesh (a floor and a side wall in one STL) feels both faces, each with its own
// history, as it feels two plane walls, dry and wet, sliding along the corner; and a restart in
// the corner continues the run byte for byte (the checkpoint keeps each face's link).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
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

// Powers of two, so that the float vertices lie exactly on the planes they stand for.
constexpr float side_x = 0.0078125F;  // m, the side wall's plane x = 2^-7
constexpr float far_x = -0.015625F;   // m
constexpr float half_y = 0.015625F;   // m
constexpr float top_z = 0.0078125F;   // m

/// An L of four triangles: the floor z = 0 for x in [far_x, side_x] and the side wall
/// x = side_x for z in [0, top_z], both over y in [-half_y, half_y], meeting at a 90° edge.
void write_corner(const fs::path& file) {
  const std::array<float, 3> f00{far_x, -half_y, 0}, f10{side_x, -half_y, 0},
      f11{side_x, half_y, 0}, f01{far_x, half_y, 0};
  const std::array<float, 3> s0{side_x, -half_y, top_z}, s1{side_x, half_y, top_z};
  testing::write_binary_stl(file,
                            {{f00, f10, f11}, {f00, f11, f01}, {f10, s0, s1}, {f10, s1, f11}});
}

/// A sphere near the corner, pushed into it by gravity tilted towards the side wall, sliding
/// along the corner (vy) with friction and rolling resistance: `walls` are the [[wall]] tables.
std::string into_the_corner(const std::string& model, const std::string& walls, int steps) {
  return fmt::format(R"(
[domain]
lo = [-0.016, -0.016, -0.002]
hi = [0.009, 0.016, 0.012]
[particles]
density = 2500.0
youngs_modulus = 1e7
poisson_ratio = 0.3
restitution = 0.3
friction = 0.4
rolling_friction = 0.02
[model]
name = "{}"
[liquid]
viscosity = 0.01
[simulation]
time_step = 2e-6
steps = {}
gravity = [3.0, 0.0, -9.81]
[output]
series_interval = 2e-5
checkpoint_interval = 0.02
vtk_interval = 0.0
[[insert]]
method = "file"
file = "sphere.csv"
{}
)",
                     model, steps, walls);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::istringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
  return cells;
}

struct Series {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  [[nodiscard]] std::size_t column(const std::string& name) const {
    const auto it = std::find(columns.begin(), columns.end(), name);
    EXPECT_NE(it, columns.end()) << name;
    return static_cast<std::size_t>(it - columns.begin());
  }
};

Series read_series(const fs::path& dir) {
  std::istringstream in(slurp(dir / "series.csv"));
  Series s;
  std::string line;
  std::getline(in, line);
  s.columns = split(line);
  while (std::getline(in, line)) {
    std::vector<double> row;
    for (const std::string& cell : split(line)) row.push_back(std::stod(cell));
    s.rows.push_back(row);
  }
  return s;
}

fs::path run(const fs::path& scenario, const std::string& name, const std::string& extra = "") {
  const fs::path out = scenario.parent_path() / name;
  const auto r = run_pendular(fmt::format("run {} --quiet --set 'output.directory=\"{}\"'{}",
                                          scenario.string(), out.string(), extra));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return out;
}

const std::string plane_walls = fmt::format(R"([[wall]]
name = "floor"
type = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
report_load = true
[[wall]]
name = "side"
type = "plane"
point = [{}, 0.0, 0.0]
normal = [-1.0, 0.0, 0.0]
report_load = true
)",
                                            side_x);
const std::string mesh_wall = R"([[wall]]
name = "corner"
type = "mesh"
file = "corner.stl"
)";

/// The sphere in the one mesh's corner against the sphere between two planes: every common
/// column, and the mesh's load against the sum of the planes', to 1e-6 of the column's largest
/// value. The two runs add the faces' forces in different orders (the mesh's nearest contact
/// first, the planes in their order), so they differ by round-off, which the sticking and
/// slipping of the friction springs of a sphere at rest amplify: measured, 5e-9 dry and 3e-7 wet
/// (where the kinetic energy is 1e-17 J). A face missed or a history lost differs at order one.
void expect_corner_is_two_planes(const std::string& model, double liquid) {
  TempFile file("plane.toml", "");
  const fs::path dir = file.dir();
  write_corner(dir / "corner.stl");
  // 0.3 mm from each face, moving along the corner at 5 cm/s.
  std::ofstream(dir / "sphere.csv")
      << fmt::format("x,y,z,radius,vx,vy,vz,liquid_content\n{},-0.008,0.0013,0.001,0,0.05,0,{}\n",
                     side_x - 0.0013, liquid);
  std::ofstream(dir / "plane.toml") << into_the_corner(model, plane_walls, 40000);
  std::ofstream(dir / "mesh.toml") << into_the_corner(model, mesh_wall, 40000);
  const Series a = read_series(run(dir / "plane.toml", "plane"));
  const Series b = read_series(run(dir / "mesh.toml", "mesh"));
  ASSERT_EQ(a.rows.size(), b.rows.size());
  ASSERT_GT(a.rows.size(), 1000U);
  constexpr double tolerance = 1e-6;
  // The engine's own columns come first, the loads after them.
  const std::size_t own = a.column("floor_force_x");
  ASSERT_EQ(b.column("corner_force_x"), own);
  const auto largest = [](const std::vector<double>& values) {
    double m = 1e-300;
    for (const double v : values) m = std::max(m, std::abs(v));
    return m;
  };
  for (std::size_t c = 0; c < own; ++c) {
    std::vector<double> both;
    for (std::size_t i = 0; i < a.rows.size(); ++i) {
      both.push_back(a.rows[i][c]);
      both.push_back(b.rows[i][c]);
    }
    const double scale = largest(both);
    for (std::size_t i = 0; i < a.rows.size(); ++i) {
      ASSERT_NEAR(a.rows[i][c], b.rows[i][c], tolerance * scale)
          << model << ": " << a.columns[c] << " at t = " << a.rows[i][0];
    }
  }
  for (const char* axis : {"x", "y", "z"}) {
    const std::string k = fmt::format("_force_{}", axis);
    std::vector<double> planes;
    for (const auto& row : a.rows)
      planes.push_back(row[a.column("floor" + k)] + row[a.column("side" + k)]);
    const double scale = largest(planes);
    for (std::size_t i = 0; i < a.rows.size(); ++i) {
      ASSERT_NEAR(b.rows[i][b.column("corner" + k)], planes[i], tolerance * scale)
          << model << ": force " << axis << " at t = " << a.rows[i][0];
    }
  }
  const double weight = 2500.0 * 4.0 / 3.0 * pi * 1e-9 * 9.81;
  // Both faces carry it at the end, at rest in the corner: two wall contacts, and the loads.
  const std::size_t contacts = a.column("wall_contacts");
  EXPECT_EQ(a.rows.back()[contacts], 2.0);
  EXPECT_EQ(b.rows.back()[contacts], 2.0);
  if (liquid == 0.0) {
    // At rest the floor carries its weight and the side wall the tilt of gravity.
    EXPECT_NEAR(b.rows.back()[b.column("corner_force_z")], -weight, 1e-6 * weight);
    EXPECT_NEAR(b.rows.back()[b.column("corner_force_x")], weight * 3.0 / 9.81, 1e-6 * weight);
  }
}

TEST(MeshCorner, ASphereInTheCornerOfOneMeshFeelsBothFacesAsTwoPlanesDry) {
  expect_corner_is_two_planes("dry", 0.0);
}

TEST(MeshCorner, ASphereInTheCornerOfOneMeshFeelsBothFacesAsTwoPlanesWet) {
  expect_corner_is_two_planes("washino", 0.01);  // a bridge to each face
}

TEST(MeshCorner, ARestartInTheCornerContinuesTheRunByteForByte) {
  TempFile file("mesh.toml", "");
  const fs::path dir = file.dir();
  write_corner(dir / "corner.stl");
  std::ofstream(dir / "sphere.csv")
      << fmt::format("x,y,z,radius,vx,vy,vz,liquid_content\n{},-0.008,0.0013,0.001,0,0.05,0,0.01\n",
                     side_x - 0.0013);
  std::ofstream(file.path()) << into_the_corner("washino", mesh_wall, 30000);
  const fs::path straight = run(file.path(), "straight");
  // Stopped at 0.04 s, in the corner with both faces' links held, and continued.
  const fs::path split = run(file.path(), "split", " --set simulation.steps=20000");
  const Series at_stop = read_series(split);
  EXPECT_EQ(at_stop.rows.back()[at_stop.column("wall_contacts")], 2.0);
  EXPECT_EQ(at_stop.rows.back()[at_stop.column("wall_bridges")], 2.0);
  run(file.path(), "split", " --restart");
  EXPECT_TRUE(slurp(straight / "series.csv") == slurp(split / "series.csv"));
  EXPECT_TRUE(slurp(straight / "checkpoint.bin") == slurp(split / "checkpoint.bin"));
}

}  // namespace
}  // namespace pendular
