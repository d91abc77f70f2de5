#include "pendular/walls/triangle_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <unordered_map>

namespace pendular {

TriangleClosestPoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b,
                                               const Vec3& c) noexcept {
  const Vec3 ab = b - a;
  const Vec3 ac = c - a;
  const Vec3 ap = p - a;
  const double d1 = dot(ab, ap);
  const double d2 = dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) return {a, TriangleFeature::vertex, 0};
  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp);
  const double d4 = dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) return {b, TriangleFeature::vertex, 1};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double v = d1 / (d1 - d3);
    return {a + v * ab, TriangleFeature::edge, 0};
  }
  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp);
  const double d6 = dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) return {c, TriangleFeature::vertex, 2};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double w = d2 / (d2 - d6);
    return {a + w * ac, TriangleFeature::edge, 2};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {b + w * (c - b), TriangleFeature::edge, 1};
  }
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom;
  const double w = vc * denom;
  return {a + v * ab + w * ac, TriangleFeature::face, 0};
}

TriangleMesh::TriangleMesh(std::vector<Vec3> vertices,
                           std::vector<std::array<std::uint32_t, 3>> triangles)
    : triangles_(std::move(triangles)) {
  // Merge equal coordinates (STL writes each triangle's vertices out in full).
  std::map<std::array<double, 3>, std::uint32_t> index_of;
  std::vector<std::uint32_t> merged(vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const Vec3& v = vertices[i];
    const auto [it, inserted] = index_of.try_emplace(std::array<double, 3>{v.x, v.y, v.z},
                                                     static_cast<std::uint32_t>(vertices_.size()));
    if (inserted) vertices_.push_back(v);
    merged[i] = it->second;
  }
  for (auto& t : triangles_) {
    for (std::uint32_t& v : t) {
      if (v >= merged.size()) throw std::invalid_argument("triangle vertex index out of range");
      v = merged[v];
    }
  }
  vertex_triangles_.resize(vertices_.size());
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> edge_index;
  triangle_edges_.resize(triangles_.size());
  for (std::size_t t = 0; t < triangles_.size(); ++t) {
    const auto& tri = triangles_[t];
    if (!(norm(cross(vertices_[tri[1]] - vertices_[tri[0]],
                     vertices_[tri[2]] - vertices_[tri[0]])) > 0.0))
      throw std::invalid_argument("degenerate triangle " + std::to_string(t));
    for (std::size_t k = 0; k < 3; ++k) {
      vertex_triangles_[tri[k]].push_back(static_cast<std::uint32_t>(t));
      const std::uint32_t a = tri[k];
      const std::uint32_t b = tri[(k + 1) % 3];
      const auto key = std::minmax(a, b);
      const auto [it, inserted] = edge_index.try_emplace(
          {key.first, key.second}, static_cast<std::uint32_t>(edge_vertices_.size()));
      if (inserted) {
        edge_vertices_.push_back({key.first, key.second});
        edge_triangles_.emplace_back();
      }
      triangle_edges_[t][k] = it->second;
      edge_triangles_[it->second].push_back(static_cast<std::uint32_t>(t));
    }
  }
  measure_point_tolerances();
}

void TriangleMesh::measure_point_tolerances() {
  point_tolerance_.resize(triangles_.size());
  for (std::size_t t = 0; t < triangles_.size(); ++t) {
    const auto& tri = triangles_[t];
    const double size =
        norm(vertices_[tri[1]] - vertices_[tri[0]]) + norm(vertices_[tri[2]] - vertices_[tri[0]]);
    point_tolerance_[t] = 1e-12 * size;
  }
}

Vec3 TriangleMesh::normal(std::size_t triangle) const noexcept {
  const auto& t = triangles_[triangle];
  const Vec3 n = cross(vertices_[t[1]] - vertices_[t[0]], vertices_[t[2]] - vertices_[t[0]]);
  return n * (1.0 / norm(n));
}

double TriangleMesh::area() const noexcept {
  double sum = 0.0;
  for (const auto& t : triangles_)
    sum += 0.5 * norm(cross(vertices_[t[1]] - vertices_[t[0]], vertices_[t[2]] - vertices_[t[0]]));
  return sum;
}

void TriangleMesh::transform(double scale, const std::array<Vec3, 3>& rotation,
                             const Vec3& offset) {
  for (Vec3& v : vertices_) {
    const Vec3 s = scale * v;
    v = Vec3{dot(rotation[0], s), dot(rotation[1], s), dot(rotation[2], s)} + offset;
  }
  measure_point_tolerances();
}

void TriangleMesh::contacts_into(const Vec3& centre, double reach,
                                 std::span<const std::uint32_t> candidates, double flat_angle,
                                 MeshContactScratch& scratch) const {
  // Every candidate's closest point, looked up by triangle for the Voronoi test (a few to a few
  // tens of candidates: a linear search beats a hash).
  auto& closest = scratch.closest;
  closest.clear();
  for (const std::uint32_t t : candidates) {
    const auto& tri = triangles_[t];
    closest.emplace_back(t, closest_point_on_triangle(centre, vertices_[tri[0]], vertices_[tri[1]],
                                                      vertices_[tri[2]]));
  }
  const auto closest_of = [&](std::uint32_t t) -> const TriangleClosestPoint* {
    for (const auto& [triangle, c] : closest)
      if (triangle == t) return &c;
    return nullptr;
  };
  // Coordinates are compared to a tolerance of the triangles' size: two triangles' closest
  // points at one edge or vertex agree to round-off.
  const auto same_point = [&](const Vec3& a, const Vec3& b, std::uint32_t t) {
    return norm(a - b) <= point_tolerance_[t];
  };
  const auto everyone_agrees = [&](const std::vector<std::uint32_t>& around, const Vec3& q) {
    for (const std::uint32_t t : around) {
      const TriangleClosestPoint* c = closest_of(t);
      if (c == nullptr || !same_point(c->point, q, t)) return false;
    }
    return true;
  };
  auto& out = scratch.found;
  auto& edges_taken = scratch.edges_taken;
  auto& vertices_taken = scratch.vertices_taken;
  out.clear();
  edges_taken.clear();
  vertices_taken.clear();
  for (const auto& entry : closest) {
    // Not a structured binding: the lambdas below capture the triangle (clang 14 cannot).
    const std::uint32_t t = entry.first;
    const TriangleClosestPoint& c = entry.second;
    const Vec3 d = centre - c.point;
    const double distance = norm(d);
    if (!(distance < reach) || !(distance > 0.0)) continue;
    // A point on the boundary between features (the centre above a shared edge) is the closest
    // point of several triangles, as a face of one and an edge of another: it counts once.
    const bool seen = std::any_of(out.begin(), out.end(), [&](const MeshContact& m) {
      return same_point(m.point, c.point, t);
    });
    if (seen) continue;
    MeshContact contact{c.point, d * (1.0 / distance), distance, c.feature, t};
    if (c.feature == TriangleFeature::edge) {
      const std::uint32_t e = triangle_edges_[t][c.index];
      if (std::find(edges_taken.begin(), edges_taken.end(), e) != edges_taken.end()) continue;
      if (!everyone_agrees(edge_triangles_[e], c.point)) continue;
      edges_taken.push_back(e);
      contact.id = e;
    } else if (c.feature == TriangleFeature::vertex) {
      const std::uint32_t v = triangles_[t][c.index];
      if (std::find(vertices_taken.begin(), vertices_taken.end(), v) != vertices_taken.end())
        continue;
      if (!everyone_agrees(vertex_triangles_[v], c.point)) continue;
      vertices_taken.push_back(v);
      contact.id = v;
    }
    out.push_back(contact);
  }
  // One gently curved surface touched at two of its faces: the deepest contact stands for it.
  if (scratch.flat_angle != flat_angle) {  // the cosine kept with the caller's working space
    scratch.flat_angle = flat_angle;
    scratch.flat_cosine = std::cos(flat_angle);
  }
  const double flat = scratch.flat_cosine;
  std::sort(out.begin(), out.end(),
            [](const MeshContact& a, const MeshContact& b) { return a.distance < b.distance; });
  auto& kept = scratch.contacts;
  kept.clear();
  for (const MeshContact& c : out) {
    const bool same_surface = std::any_of(kept.begin(), kept.end(), [&](const MeshContact& k) {
      return dot(k.normal, c.normal) > flat;
    });
    if (!same_surface) kept.push_back(c);
  }
}

std::vector<MeshContact> TriangleMesh::contacts(const Vec3& centre, double reach,
                                                const std::vector<std::uint32_t>& candidates,
                                                double flat_angle) const {
  MeshContactScratch scratch;
  contacts_into(centre, reach, candidates, flat_angle, scratch);
  return std::move(scratch.contacts);
}

std::vector<MeshContact> TriangleMesh::contacts(const Vec3& centre, double reach,
                                                double flat_angle) const {
  std::vector<std::uint32_t> all(triangles_.size());
  for (std::size_t t = 0; t < all.size(); ++t) all[t] = static_cast<std::uint32_t>(t);
  return contacts(centre, reach, all, flat_angle);
}

}  // namespace pendular
