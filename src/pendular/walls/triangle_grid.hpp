#pragma once
// The triangles of a mesh binned on a uniform grid by their bounding boxes, so that a sphere's
// candidate triangles cost a few cells, not the whole mesh. The grid is built in the mesh's own
// frame: a moving or rotating mesh wall queries it with the particle taken into that frame, so
// rigid motion never rebuilds it. The cells are a dense array over the mesh's bounding box (the
// triangles of each cell one run of a flat list): a query indexes cells directly and skips those
// outside the box, where a hash of cells would look each one up (a flat floor's query then
// visits one layer of cells, not the cube of the search).
#include <array>
#include <cstdint>
#include <vector>

#include "pendular/walls/triangle_mesh.hpp"

namespace pendular {

class TriangleGrid {
 public:
  /// Cells of edge `cell` (m); 0: the mean triangle's bounding-box edge, so that a triangle
  /// spans a few cells. The edge grows where the box would otherwise hold more than
  /// max_cells_per_triangle cells per triangle (a few small triangles in a large box).
  explicit TriangleGrid(const TriangleMesh& mesh, double cell = 0.0);

  /// Every triangle whose bounding box lies closer than `reach` to `centre` (a superset of the
  /// triangles closer than `reach`), each once, in increasing order.
  [[nodiscard]] std::vector<std::uint32_t> candidates(const Vec3& centre, double reach) const;
  /// The same into `out` (cleared first): no allocation once it has grown.
  void candidates_into(const Vec3& centre, double reach, std::vector<std::uint32_t>& out) const;

  [[nodiscard]] double cell() const noexcept { return cell_; }
  /// Cells holding at least one triangle.
  [[nodiscard]] std::size_t occupied_cells() const noexcept;

  static constexpr double max_cells_per_triangle = 64.0;

 private:
  struct Box {
    Vec3 lo;
    Vec3 hi;
  };
  /// The cell index along axis a of coordinate x, clamped to the grid.
  [[nodiscard]] std::int64_t clamped_cell(double x, int a) const noexcept;

  double cell_ = 1.0;
  Vec3 origin_;                       ///< m, the mesh box's low corner
  Box bounds_;                        ///< m, the mesh's box
  std::array<std::int64_t, 3> n_{};   ///< cells per axis
  std::vector<Box> boxes_;            ///< [triangle]
  std::vector<std::uint32_t> start_;  ///< [cell + 1]: where each cell's run begins in triangles_
  std::vector<std::uint32_t> triangles_;
};

}  // namespace pendular
