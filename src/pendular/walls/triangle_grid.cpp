#include "pendular/walls/triangle_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pendular {

namespace {

double axis_of(const Vec3& v, int a) noexcept {
  return a == 0 ? v.x : a == 1 ? v.y : v.z;
}

}  // namespace

TriangleGrid::TriangleGrid(const TriangleMesh& mesh, double cell) {
  const auto& v = mesh.vertices();
  boxes_.reserve(mesh.triangles().size());
  double mean_edge = 0.0;
  Box all{v.front(), v.front()};
  for (const auto& t : mesh.triangles()) {
    Box b{v[t[0]], v[t[0]]};
    for (const std::uint32_t i : t) {
      b.lo = {std::min(b.lo.x, v[i].x), std::min(b.lo.y, v[i].y), std::min(b.lo.z, v[i].z)};
      b.hi = {std::max(b.hi.x, v[i].x), std::max(b.hi.y, v[i].y), std::max(b.hi.z, v[i].z)};
    }
    mean_edge += std::max({b.hi.x - b.lo.x, b.hi.y - b.lo.y, b.hi.z - b.lo.z});
    all.lo = {std::min(all.lo.x, b.lo.x), std::min(all.lo.y, b.lo.y), std::min(all.lo.z, b.lo.z)};
    all.hi = {std::max(all.hi.x, b.hi.x), std::max(all.hi.y, b.hi.y), std::max(all.hi.z, b.hi.z)};
    boxes_.push_back(b);
  }
  if (boxes_.empty()) throw std::invalid_argument("TriangleGrid: an empty mesh");
  mean_edge /= static_cast<double>(boxes_.size());
  cell_ = cell > 0.0 ? cell : mean_edge;
  if (!(cell_ > 0.0) || !std::isfinite(cell_)) throw std::invalid_argument("TriangleGrid: cell");
  origin_ = all.lo;
  bounds_ = all;
  const auto size_for = [&](double edge) {
    double cells = 1.0;
    for (int a = 0; a < 3; ++a)
      cells *= std::floor((axis_of(all.hi, a) - axis_of(all.lo, a)) / edge) + 1.0;
    return cells;
  };
  const double limit = max_cells_per_triangle * static_cast<double>(boxes_.size());
  while (size_for(cell_) > limit) cell_ *= 1.25;
  for (int a = 0; a < 3; ++a) {
    const double extent = axis_of(all.hi, a) - axis_of(all.lo, a);
    n_[static_cast<std::size_t>(a)] = static_cast<std::int64_t>(std::floor(extent / cell_)) + 1;
  }
  const auto index = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
    return static_cast<std::size_t>(i + n_[0] * (j + n_[1] * k));
  };
  // Counting sort of (cell, triangle) into the flat list.
  start_.assign(static_cast<std::size_t>(n_[0] * n_[1] * n_[2]) + 1, 0);
  const auto each_cell = [&](const Box& b, const auto& f) {
    for (std::int64_t k = clamped_cell(b.lo.z, 2); k <= clamped_cell(b.hi.z, 2); ++k)
      for (std::int64_t j = clamped_cell(b.lo.y, 1); j <= clamped_cell(b.hi.y, 1); ++j)
        for (std::int64_t i = clamped_cell(b.lo.x, 0); i <= clamped_cell(b.hi.x, 0); ++i)
          f(index(i, j, k));
  };
  for (const Box& b : boxes_) each_cell(b, [&](std::size_t c) { ++start_[c + 1]; });
  for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
  triangles_.resize(start_.back());
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t t = 0; t < boxes_.size(); ++t)
    each_cell(boxes_[t],
              [&](std::size_t c) { triangles_[fill[c]++] = static_cast<std::uint32_t>(t); });
}

std::int64_t TriangleGrid::clamped_cell(double x, int a) const noexcept {
  const auto c = static_cast<std::int64_t>(std::floor((x - axis_of(origin_, a)) / cell_));
  return std::clamp<std::int64_t>(c, 0, n_[static_cast<std::size_t>(a)] - 1);
}

std::size_t TriangleGrid::occupied_cells() const noexcept {
  std::size_t n = 0;
  for (std::size_t c = 0; c + 1 < start_.size(); ++c) n += start_[c + 1] > start_[c] ? 1 : 0;
  return n;
}

std::vector<std::uint32_t> TriangleGrid::candidates(const Vec3& centre, double reach) const {
  std::vector<std::uint32_t> out;
  candidates_into(centre, reach, out);
  return out;
}

void TriangleGrid::candidates_into(const Vec3& centre, double reach,
                                   std::vector<std::uint32_t>& out) const {
  out.clear();
  const double reach2 = reach * reach;
  // The squared distance from the centre to a box: a triangle closer than `reach` lies in a box
  // within it, and such a box in cells within it.
  const auto distance2 = [&](const Vec3& lo, const Vec3& hi) {
    const double dx = std::max({lo.x - centre.x, 0.0, centre.x - hi.x});
    const double dy = std::max({lo.y - centre.y, 0.0, centre.y - hi.y});
    const double dz = std::max({lo.z - centre.z, 0.0, centre.z - hi.z});
    return dx * dx + dy * dy + dz * dz;
  };
  if (distance2(bounds_.lo, bounds_.hi) > reach2) return;
  const Vec3 lo = centre - Vec3{reach, reach, reach};
  const Vec3 hi = centre + Vec3{reach, reach, reach};
  const std::int64_t i0 = clamped_cell(lo.x, 0);
  const std::int64_t j0 = clamped_cell(lo.y, 1);
  const std::int64_t k0 = clamped_cell(lo.z, 2);
  const std::int64_t i1 = clamped_cell(hi.x, 0);
  const std::int64_t j1 = clamped_cell(hi.y, 1);
  const std::int64_t k1 = clamped_cell(hi.z, 2);
  // A cell's squared distance, to its box clipped to the mesh's box (a flat floor's cells have
  // no thickness), is the sum of its per-axis parts: a row of cells whose y and z parts alone
  // exceed the reach is skipped whole (a floor's query keeps one row of the cube's).
  const auto axis_part = [&](std::int64_t c, int a) {
    const double cell_lo = axis_of(origin_, a) + static_cast<double>(c) * cell_;
    const double clip_lo = std::max(cell_lo, axis_of(bounds_.lo, a));
    const double clip_hi = std::min(cell_lo + cell_, axis_of(bounds_.hi, a));
    const double x = axis_of(centre, a);
    const double d = std::max({clip_lo - x, 0.0, x - clip_hi});
    return d * d;
  };
  for (std::int64_t k = k0; k <= k1; ++k) {
    const double dz2 = axis_part(k, 2);
    if (dz2 > reach2) continue;
    for (std::int64_t j = j0; j <= j1; ++j) {
      const double dy2 = axis_part(j, 1);
      if (dy2 + dz2 > reach2) continue;  // then every cell of the row is beyond
      for (std::int64_t i = i0; i <= i1; ++i) {
        if (axis_part(i, 0) + dy2 + dz2 > reach2) continue;
        const auto c = static_cast<std::size_t>(i + n_[0] * (j + n_[1] * k));
        for (std::uint32_t s = start_[c]; s < start_[c + 1]; ++s) {
          const std::uint32_t t = triangles_[s];
          const Box& b = boxes_[t];
          if (distance2(b.lo, b.hi) <= reach2) out.push_back(t);
        }
      }
    }
  }
  // A triangle is in every cell its box covers.
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

}  // namespace pendular
