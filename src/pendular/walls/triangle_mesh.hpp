#pragma once
// A triangulated surface (a CAD wall read from STL, walls/stl_file.hpp) with its topology, and
// the contacts of a sphere with it. A sphere that touches a flat or gently curved surface where
// several triangles meet must feel one contact, not one per triangle: a contact through an edge
// or a vertex counts only when that feature's closest point is the closest point of every
// triangle around it (the centre lies in the feature's Voronoi region), and each face, edge and
// vertex counts once. Then a sphere rolling across shared edges and vertices of a plane sees the
// plane's one contact all the way, and one in a valley (a concave edge) sees both faces.
#include <array>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "pendular/core/vec3.hpp"

namespace pendular {

/// Where on a triangle its closest point to a point lies.
enum class TriangleFeature : std::uint8_t { face, edge, vertex };

struct TriangleClosestPoint {
  Vec3 point;
  TriangleFeature feature = TriangleFeature::face;
  /// The edge (0: vertices 0–1, 1: 1–2, 2: 2–0) or the vertex (0, 1, 2) it lies on.
  std::uint8_t index = 0;
};

/// The point of triangle (a, b, c) closest to p, and its feature (Ericson, Real-Time Collision
/// Detection, §5.1.5, by the Voronoi regions of the vertices, edges and face).
TriangleClosestPoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b,
                                               const Vec3& c) noexcept;

/// One contact of a sphere with a mesh: the closest point of a face, an edge or a vertex.
struct MeshContact {
  Vec3 point;           ///< m, on the surface
  Vec3 normal;          ///< unit, from the surface to the sphere's centre
  double distance = 0;  ///< m, from the centre to `point`
  TriangleFeature feature = TriangleFeature::face;
  std::uint32_t id = 0;  ///< the triangle, edge or vertex index (by feature)
};

/// Working space of TriangleMesh::contacts_into, kept by its caller (one per thread) so that a
/// query in every step allocates nothing once the vectors have grown.
struct MeshContactScratch {
  std::vector<std::uint32_t> candidates;
  std::vector<std::pair<std::uint32_t, TriangleClosestPoint>> closest;
  std::vector<MeshContact> found;
  std::vector<std::uint32_t> edges_taken;
  std::vector<std::uint32_t> vertices_taken;
  std::vector<MeshContact> contacts;  ///< the result, nearest first
  double flat_angle = -1.0;           ///< rad, of the last query
  double flat_cosine = 0.0;           ///< its cosine
};

class TriangleMesh {
 public:
  /// Vertices merged where their coordinates are equal (STL repeats them per triangle) and
  /// triangles as vertex index triples; the edges and what touches what follow. Throws
  /// std::invalid_argument for an index out of range or a degenerate (zero-area) triangle.
  TriangleMesh(std::vector<Vec3> vertices, std::vector<std::array<std::uint32_t, 3>> triangles);

  [[nodiscard]] const std::vector<Vec3>& vertices() const noexcept { return vertices_; }
  [[nodiscard]] const std::vector<std::array<std::uint32_t, 3>>& triangles() const noexcept {
    return triangles_;
  }
  [[nodiscard]] std::size_t edge_count() const noexcept { return edge_vertices_.size(); }
  /// The triangle's edge k (vertices k and k+1 mod 3).
  [[nodiscard]] std::uint32_t edge_of(std::size_t triangle, std::size_t k) const noexcept {
    return triangle_edges_[triangle][k];
  }
  /// The triangles that share an edge (one on a boundary, two inside a surface, more where
  /// surfaces meet).
  [[nodiscard]] const std::vector<std::uint32_t>& edge_triangles(std::uint32_t e) const noexcept {
    return edge_triangles_[e];
  }
  [[nodiscard]] const std::vector<std::uint32_t>& vertex_triangles(std::uint32_t v) const noexcept {
    return vertex_triangles_[v];
  }
  [[nodiscard]] Vec3 normal(std::size_t triangle) const noexcept;  ///< unit, right-handed
  [[nodiscard]] double area() const noexcept;                      ///< m²

  /// Moves every vertex: scaled about the origin, rotated by the matrix rows, then offset.
  void transform(double scale, const std::array<Vec3, 3>& rotation, const Vec3& offset);

  /// 10°: a cylinder of 36 facets or more is one surface; a hopper's cone meeting its bin is not.
  static constexpr double default_flat_angle = 10.0 * 3.14159265358979323846 / 180.0;

  /// The sphere's contacts among `candidates` (triangle indices, e.g. from a spatial search;
  /// they must hold every triangle closer than `reach` to `centre`): closest points closer than
  /// `reach`, each feature once, edges and vertices only where every triangle around them has its
  /// closest point there. Contacts whose normals differ by less than `flat_angle` (rad) are one
  /// surface touched at two faces of a gently curved concave part (a drum's facets): only the
  /// deepest counts, else the sphere would feel that surface twice.
  [[nodiscard]] std::vector<MeshContact> contacts(const Vec3& centre, double reach,
                                                  const std::vector<std::uint32_t>& candidates,
                                                  double flat_angle = default_flat_angle) const;
  /// The same into scratch.contacts, with the working space of `scratch`.
  void contacts_into(const Vec3& centre, double reach, std::span<const std::uint32_t> candidates,
                     double flat_angle, MeshContactScratch& scratch) const;
  /// The same over every triangle.
  [[nodiscard]] std::vector<MeshContact> contacts(const Vec3& centre, double reach,
                                                  double flat_angle = default_flat_angle) const;

 private:
  std::vector<Vec3> vertices_;
  std::vector<std::array<std::uint32_t, 3>> triangles_;
  std::vector<std::array<std::uint32_t, 3>> triangle_edges_;
  std::vector<std::array<std::uint32_t, 2>> edge_vertices_;
  std::vector<std::vector<std::uint32_t>> edge_triangles_;
  std::vector<std::vector<std::uint32_t>> vertex_triangles_;
  /// m, per triangle: 1e-12 of its size (two edges' lengths), within which two closest points
  /// are one point.
  std::vector<double> point_tolerance_;
  void measure_point_tolerances();
};

}  // namespace pendular
