#pragma once
// Walls as surfaces for ParaView: a plane clipped to the domain box (a convex polygon; with a
// hole, a grid of quads outside the hole's circle), a cylinder as quads between rings over the
// box's extent along its axis. Geometry for viewing only: the contacts use walls/wall.hpp.
#include <cstdint>
#include <vector>

#include "pendular/core/vec3.hpp"
#include "pendular/neighbor/domain.hpp"
#include "pendular/walls/wall.hpp"

namespace pendular {

/// Polygons as VTK stores them: each polygon's point indices in `connectivity`, `offsets` the
/// end of each polygon there.
struct WallSurface {
  std::vector<Vec3> points;
  std::vector<std::uint32_t> connectivity;
  std::vector<std::uint32_t> offsets;

  [[nodiscard]] std::size_t polygons() const noexcept { return offsets.size(); }
};

/// The wall's surface within `box` for a shape placed at its time (walls/wall.hpp shape_at,
/// evaluated at time 0). Empty where the plane misses the box.
WallSurface wall_surface(const WallShape& shape, const Domain& box);

}  // namespace pendular
