// Walls drawn for ParaView (walls/wall_surface.hpp, walls_<step>.vtp): a plane clipped to the
// box has the polygon of the cut (a square, a regular hexagon), a plate's hole is cut out to
// the grid's resolution, a cylinder spans the box along its axis; the file reads back through
// VTK with each polygon's wall index.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "pendular/core/constants.hpp"
#include "pendular/io/vtk_output.hpp"
#include "pendular/walls/wall_surface.hpp"
#include "test_support.hpp"

namespace pendular {
namespace {

/// The total area of the surface's (planar, convex) polygons.
double area_of(const WallSurface& s) {
  double area = 0.0;
  std::uint32_t start = 0;
  for (const std::uint32_t end : s.offsets) {
    Vec3 twice;
    const Vec3& o = s.points[s.connectivity[start]];
    for (std::uint32_t k = start + 1; k + 1 < end; ++k)
      twice += cross(s.points[s.connectivity[k]] - o, s.points[s.connectivity[k + 1]] - o);
    area += 0.5 * norm(twice);
    start = end;
  }
  return area;
}

Domain unit_box() {
  Domain d;
  d.lo = {0.0, 0.0, 0.0};
  d.hi = {1.0, 1.0, 1.0};
  return d;
}

TEST(WallSurface, APlaneIsTheBoxesCut) {
  PlaneWall floor;
  floor.point = {0.3, 0.3, 0.5};
  floor.normal = {0.0, 0.0, 1.0};
  const WallSurface square = wall_surface(floor, unit_box());
  ASSERT_EQ(square.polygons(), 1U);
  EXPECT_EQ(square.points.size(), 4U);
  EXPECT_NEAR(area_of(square), 1.0, 1e-14);
  // Through the centre, normal to a diagonal: a regular hexagon of side sqrt(2)/2.
  PlaneWall tilted;
  tilted.point = {0.5, 0.5, 0.5};
  tilted.normal = Vec3{1.0, 1.0, 1.0} * (1.0 / std::sqrt(3.0));
  const WallSurface hexagon = wall_surface(tilted, unit_box());
  EXPECT_EQ(hexagon.points.size(), 6U);
  EXPECT_NEAR(area_of(hexagon), 3.0 * std::sqrt(3.0) / 2.0 * 0.5, 1e-12);
  PlaneWall outside = floor;
  outside.point = {0.0, 0.0, 2.0};
  EXPECT_EQ(wall_surface(outside, unit_box()).polygons(), 0U);
}

TEST(WallSurface, APlatesHoleIsCutOut) {
  PlaneWall plate;
  plate.point = {0.5, 0.5, 0.5};
  plate.normal = {0.0, 0.0, 1.0};
  plate.hole_radius = 0.2;
  plate.hole_center = plate.point;
  // The grid (1/96 of the side) misses the rim by at most a cell along its length.
  EXPECT_NEAR(area_of(wall_surface(plate, unit_box())), 1.0 - pi * 0.04, 2.0 * pi * 0.2 / 96.0);
}

TEST(WallSurface, ACylinderSpansTheBoxAlongItsAxis) {
  CylinderWall drum;
  drum.axis_point = {0.5, 0.0, 0.5};
  drum.axis = {0.0, 1.0, 0.0};
  drum.radius = 0.4;
  const WallSurface s = wall_surface(drum, unit_box());
  EXPECT_EQ(s.polygons(), 64U);
  // 64 flat facets: the inscribed polygon's perimeter, times the box's length.
  EXPECT_NEAR(area_of(s), 64.0 * 2.0 * 0.4 * std::sin(pi / 64.0) * 1.0, 1e-12);
}

TEST(WallSurface, AWallsFrameReadsBackThroughVtk) {
  testing::TempFile dir("unused", "");
  PlaneWall floor;
  floor.point = {0.3, 0.3, 0.0};
  CylinderWall drum;
  drum.axis_point = {0.5, 0.0, 0.5};
  drum.axis = {0.0, 1.0, 0.0};
  drum.radius = 0.4;
  const auto file = dir.dir() / "walls.vtp";
  write_walls_vtp(file, {wall_surface(floor, unit_box()), wall_surface(drum, unit_box())});
  const auto r = testing::run_command(std::string{"/usr/bin/python3 "} + PENDULAR_SOURCE_DIR +
                                      "/tests/read_vtp.py " + file.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["polys"].size(), 65U);
  const std::vector<int> wall = j["cell_data"]["wall"].get<std::vector<int>>();
  ASSERT_EQ(wall.size(), 65U);
  EXPECT_EQ(wall.front(), 0);
  EXPECT_EQ(wall.back(), 1);
}

}  // namespace
}  // namespace pendular
