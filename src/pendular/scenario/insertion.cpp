#include "pendular/scenario/insertion.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <iterator>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>

#include "pendular/core/atomic_file.hpp"
#include "pendular/core/error.hpp"
#include "pendular/core/input_file.hpp"
#include "pendular/io/csv_table.hpp"

namespace pendular {

namespace {

/// How far (relative to r) a sphere may poke through the wall and still count as inside: enough
/// for the rounding of lattice and sampled positions, far below any contact overlap.
constexpr double contains_tolerance = 1e-9;
/// The untruncated log-normal is cut at median * exp(4 sigma).
constexpr double log_normal_cut_sigmas = 4.0;
/// A truncation keeping less than this of the log-normal would make rejection sampling crawl.
constexpr double min_truncated_mass = 1e-3;
/// More lattice spheres than this is a unit mistake rather than a scenario.
constexpr double max_lattice_spheres = 1e8;

/// Bytes a particle takes from insertion to the end of a run, with room to spare: the set-up's
/// transient arrays and the run's store and lists peak below 700 B (docs/decisions.md, Memory).
constexpr double bytes_per_particle = 1000.0;

/// Refuses `spheres` particles that would not fit in this machine's memory, before any is
/// allocated (instead of a std::bad_alloc after minutes).
void check_memory_for(double spheres, std::string_view insertion) {
  const auto physical = static_cast<double>(physical_memory());
  const double needed = spheres * bytes_per_particle;
  if (needed <= physical) return;
  throw InputError(fmt::format(
      "{} insertion: {:.3g} spheres need about {:.3g} GB ({:g} B per particle), more than the "
      "{:.3g} GB of this machine; give a smaller count or region",
      insertion, spheres, needed / 1e9, bytes_per_particle, physical / 1e9));
}

std::string vec_text(const Vec3& v) {
  return fmt::format("({:g}, {:g}, {:g})", v.x, v.y, v.z);
}

double normal_cdf(double x) {
  return 0.5 * std::erfc(-x / std::numbers::sqrt2);
}

double sphere_volume(double r) {
  return 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

bool positive_finite(double v) {
  return std::isfinite(v) && v > 0.0;
}

/// A right-handed orthonormal frame (e1, e2, e3 = a) around the unit vector a. e1 comes from the
/// coordinate axis least aligned with a, so that a = z gives the global x, y, z.
struct Frame {
  Vec3 e1, e2, e3;
};

Frame frame_around(const Vec3& a) {
  const double ax = std::abs(a.x);
  const double ay = std::abs(a.y);
  const double az = std::abs(a.z);
  Vec3 pick{1.0, 0.0, 0.0};
  if (ay < ax && ay <= az) {
    pick = {0.0, 1.0, 0.0};
  } else if (az < ax && az < ay) {
    pick = {0.0, 0.0, 1.0};
  }
  Vec3 e1 = pick - a * dot(pick, a);
  e1 *= 1.0 / norm(e1);
  return {e1, cross(a, e1), a};
}

Vec3 unit_axis(const InsertionRegion& region) {
  return region.axis * (1.0 / norm(region.axis));
}

/// Sampling without validation, for loops that validated once.
double draw(const RadiusDistribution& d, std::mt19937_64& rng) {
  using Kind = RadiusDistribution::Kind;
  switch (d.kind) {
    case Kind::monodisperse:
      return d.radius;
    case Kind::uniform:
      return d.min_radius + (d.max_radius - d.min_radius) * uniform01(rng);
    case Kind::log_normal: {
      const double hi = d.max_possible_radius();
      // validate() keeps >= 0.1 % of the mass inside, so this fails with probability < e^-1000.
      for (int attempt = 0; attempt < 1'000'000; ++attempt) {
        const double r = d.median_radius * std::exp(d.sigma * standard_normal(rng));
        if (r >= d.min_radius && r <= hi) return r;
      }
      break;
    }
  }
  throw InputError("radius distribution: could not draw a radius inside the truncation");
}

/// Lattice nodes of spacing s whose spheres of radius r fit in a length; the allowance lets an
/// exact fit (length = n s, r = s / 2) give n despite rounding. Capped, as a double, just past
/// the lattice limit so that the count never overflows.
double nodes_along(double length, double r, double s) {
  const double free = length - 2.0 * r;
  if (free < -contains_tolerance * r) return 0.0;
  return std::min(std::floor(std::max(free, 0.0) / s + 1e-9) + 1.0, 2.0 * max_lattice_spheres);
}

/// Where the first of n nodes of spacing s sits: centred in the length.
double centred_start(double length, double n, double s) {
  return 0.5 * (length - (n - 1.0) * s);
}

/// The nodes (u, v) of a square grid of spacing s, offset by `offset` from the axis, whose
/// spheres of radius r fit in a disc of radius `disc`; v slowest, u fastest.
std::vector<std::array<double, 2>> disc_grid(double disc, double r, double s, double offset) {
  std::vector<std::array<double, 2>> nodes;
  const auto m = static_cast<long long>(std::ceil(disc / s)) + 1;
  for (long long j = -m; j <= m; ++j) {
    const double v = offset + static_cast<double>(j) * s;
    for (long long i = -m; i <= m; ++i) {
      const double u = offset + static_cast<double>(i) * s;
      if (std::hypot(u, v) + r * (1.0 - contains_tolerance) <= disc) nodes.push_back({u, v});
    }
  }
  return nodes;
}

/// A uniform grid of cells holding sphere indices (head/next lists), for O(1) overlap tests of
/// spheres no larger than cell_size - (largest radius tested). Points outside the bounds are
/// clamped into the edge cells, which keeps every pair within one cell of each other.
class SphereGrid {
 public:
  SphereGrid(const Vec3& lo, const Vec3& hi, double cell_size, std::size_t expected_spheres)
      : lo_(lo), cell_(cell_size) {
    // Bound the number of cells (a tiny sphere in a huge region) by coarsening: larger cells
    // stay correct, only slower.
    const double max_cells = std::max(double{1 << 20}, 8.0 * static_cast<double>(expected_spheres));
    const Vec3 ext = hi - lo;
    while (true) {
      double cells = 1.0;
      for (std::size_t k = 0; k < 3; ++k) {
        const double len = k == 0 ? ext.x : (k == 1 ? ext.y : ext.z);
        dims_[k] = std::max(1.0, std::ceil(len / cell_));
        cells *= dims_[k];
      }
      if (cells <= max_cells) {
        head_.assign(static_cast<std::size_t>(cells), end_of_chain);
        break;
      }
      cell_ *= std::cbrt(cells / max_cells) * 1.01;
    }
    pos_.reserve(expected_spheres);
    rad_.reserve(expected_spheres);
    next_.reserve(expected_spheres);
  }

  [[nodiscard]] double cell_size() const noexcept { return cell_; }

  void insert(const Vec3& p, double r) {
    const std::size_t c = flat(cell_of(p));
    next_.push_back(head_[c]);
    head_[c] = pos_.size();
    pos_.push_back(p);
    rad_.push_back(r);
  }

  [[nodiscard]] bool overlaps(const Vec3& p, double r) const noexcept {
    const std::array<std::size_t, 3> c = cell_of(p);
    std::array<std::size_t, 3> from{};
    std::array<std::size_t, 3> to{};
    for (std::size_t k = 0; k < 3; ++k) {
      from[k] = c[k] == 0 ? 0 : c[k] - 1;
      to[k] = std::min(c[k] + 1, static_cast<std::size_t>(dims_[k]) - 1);
    }
    for (std::size_t z = from[2]; z <= to[2]; ++z) {
      for (std::size_t y = from[1]; y <= to[1]; ++y) {
        for (std::size_t x = from[0]; x <= to[0]; ++x) {
          for (std::size_t i = head_[flat({x, y, z})]; i != end_of_chain; i = next_[i]) {
            const Vec3 d = pos_[i] - p;
            const double reach = r + rad_[i];
            if (dot(d, d) < reach * reach) return true;
          }
        }
      }
    }
    return false;
  }

 private:
  static constexpr std::size_t end_of_chain = std::numeric_limits<std::size_t>::max();

  [[nodiscard]] std::array<std::size_t, 3> cell_of(const Vec3& p) const noexcept {
    const std::array<double, 3> rel{p.x - lo_.x, p.y - lo_.y, p.z - lo_.z};
    std::array<std::size_t, 3> c{};
    for (std::size_t k = 0; k < 3; ++k) {
      const double t = std::floor(rel[k] / cell_);
      c[k] = static_cast<std::size_t>(std::clamp(t, 0.0, dims_[k] - 1.0));
    }
    return c;
  }

  [[nodiscard]] std::size_t flat(const std::array<std::size_t, 3>& c) const noexcept {
    const auto nx = static_cast<std::size_t>(dims_[0]);
    const auto ny = static_cast<std::size_t>(dims_[1]);
    return (c[2] * ny + c[1]) * nx + c[0];
  }

  Vec3 lo_;
  double cell_;
  std::array<double, 3> dims_{};
  std::vector<std::size_t> head_;
  std::vector<std::size_t> next_;
  std::vector<Vec3> pos_;
  std::vector<double> rad_;
};

/// The axis-aligned bounding box of the region.
std::array<Vec3, 2> bounding_box(const InsertionRegion& region) {
  if (region.kind == InsertionRegion::Kind::box) return {region.lo, region.hi};
  const Vec3 a = unit_axis(region);
  const Vec3 top = region.base_center + a * region.height;
  // A disc of radius R normal to a reaches R sqrt(1 - a_k^2) along coordinate k.
  const Vec3 half{region.radius * std::sqrt(std::max(0.0, 1.0 - a.x * a.x)),
                  region.radius * std::sqrt(std::max(0.0, 1.0 - a.y * a.y)),
                  region.radius * std::sqrt(std::max(0.0, 1.0 - a.z * a.z))};
  const Vec3 lo{std::min(region.base_center.x, top.x), std::min(region.base_center.y, top.y),
                std::min(region.base_center.z, top.z)};
  const Vec3 hi{std::max(region.base_center.x, top.x), std::max(region.base_center.y, top.y),
                std::max(region.base_center.z, top.z)};
  return {lo - half, hi + half};
}

bool may_touch_box(const InsertedSphere& s, const std::array<Vec3, 2>& box) {
  const double r = s.radius;
  const Vec3& p = s.position;
  return p.x >= box[0].x - r && p.x <= box[1].x + r && p.y >= box[0].y - r && p.y <= box[1].y + r &&
         p.z >= box[0].z - r && p.z <= box[1].z + r;
}

/// Uniformly random centres of spheres of radius r wholly inside the region.
class CentreSampler {
 public:
  explicit CentreSampler(const InsertionRegion& region) : region_(region) {
    if (region.kind == InsertionRegion::Kind::cylinder) frame_ = frame_around(unit_axis(region));
  }

  /// Whether a sphere of radius r fits at all.
  [[nodiscard]] bool fits(double r) const noexcept {
    if (region_.kind == InsertionRegion::Kind::box) {
      const Vec3 ext = region_.hi - region_.lo;
      return 2.0 * r <= std::min({ext.x, ext.y, ext.z});
    }
    return r <= region_.radius && 2.0 * r <= region_.height;
  }

  Vec3 operator()(double r, std::mt19937_64& rng) const {
    if (region_.kind == InsertionRegion::Kind::box) {
      const Vec3 lo = region_.lo + Vec3{r, r, r};
      const Vec3 ext = region_.hi - region_.lo - Vec3{2.0 * r, 2.0 * r, 2.0 * r};
      const double ux = uniform01(rng);
      const double uy = uniform01(rng);
      const double uz = uniform01(rng);
      return lo + Vec3{ext.x * ux, ext.y * uy, ext.z * uz};
    }
    // Uniform in the shrunken disc: radius ~ sqrt(u), so that area, not radius, is uniform.
    const double rho = (region_.radius - r) * std::sqrt(uniform01(rng));
    const double theta = 2.0 * std::numbers::pi * uniform01(rng);
    const double h = r + (region_.height - 2.0 * r) * uniform01(rng);
    return region_.base_center + frame_.e1 * (rho * std::cos(theta)) +
           frame_.e2 * (rho * std::sin(theta)) + frame_.e3 * h;
  }

 private:
  const InsertionRegion& region_;
  Frame frame_{};
};

std::string region_text(const InsertionRegion& region) {
  if (region.kind == InsertionRegion::Kind::box)
    return fmt::format("box from {} to {} m", vec_text(region.lo), vec_text(region.hi));
  return fmt::format("cylinder of radius {:g} m and height {:g} m", region.radius, region.height);
}

}  // namespace

double standard_normal(std::mt19937_64& rng) noexcept {
  const double u1 = 1.0 - uniform01(rng);  // in (0, 1], so the log is finite
  const double u2 = uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

// ---------------------------------------------------------------------------------------------
// RadiusDistribution

void RadiusDistribution::validate() const {
  switch (kind) {
    case Kind::monodisperse:
      if (!positive_finite(radius)) {
        throw InputError(
            fmt::format("radius distribution: monodisperse needs radius > 0 (got {:g} m)", radius));
      }
      return;
    case Kind::uniform:
      if (!positive_finite(min_radius) || !std::isfinite(max_radius) || max_radius < min_radius) {
        throw InputError(fmt::format(
            "radius distribution: uniform needs 0 < min_radius <= max_radius (got min_radius "
            "{:g} m, max_radius {:g} m)",
            min_radius, max_radius));
      }
      return;
    case Kind::log_normal: {
      if (!positive_finite(median_radius)) {
        throw InputError(fmt::format(
            "radius distribution: log_normal needs median_radius > 0 (got {:g} m)", median_radius));
      }
      if (!std::isfinite(sigma) || sigma < 0.0) {
        throw InputError(
            fmt::format("radius distribution: log_normal needs sigma >= 0 (got {:g})", sigma));
      }
      if (!std::isfinite(min_radius) || min_radius < 0.0 || !std::isfinite(max_radius) ||
          max_radius < 0.0) {
        throw InputError(fmt::format(
            "radius distribution: log_normal truncation min_radius and max_radius must be >= 0 "
            "(0 = none; got {:g} m and {:g} m)",
            min_radius, max_radius));
      }
      const double hi = max_possible_radius();
      if (!std::isfinite(hi)) {
        throw InputError(fmt::format(
            "radius distribution: log_normal with sigma {:g} has no usable largest radius "
            "(median * exp(4 sigma) overflows); give max_radius",
            sigma));
      }
      const std::string range =
          fmt::format("[{:g}, {:g}] m{}", min_radius, hi,
                      max_radius > 0.0 ? "" : " (the upper end is median * exp(4 sigma))");
      if (min_radius > hi) {
        throw InputError(
            fmt::format("radius distribution: log_normal truncation {} is empty", range));
      }
      double mass = 0.0;
      if (sigma == 0.0) {
        mass = min_radius <= median_radius && median_radius <= hi ? 1.0 : 0.0;
      } else {
        const double ln_median = std::log(median_radius);
        mass = normal_cdf((std::log(hi) - ln_median) / sigma) -
               (min_radius > 0.0 ? normal_cdf((std::log(min_radius) - ln_median) / sigma) : 0.0);
      }
      if (mass < min_truncated_mass) {
        throw InputError(fmt::format(
            "radius distribution: log_normal truncation {} keeps only {:.3g} of the distribution "
            "(median {:g} m, sigma {:g}); widen it or move the median into it",
            range, mass, median_radius, sigma));
      }
      return;
    }
  }
  throw InputError("radius distribution: unknown kind");
}

double RadiusDistribution::max_possible_radius() const {
  switch (kind) {
    case Kind::monodisperse:
      return radius;
    case Kind::uniform:
      return max_radius;
    case Kind::log_normal:
      return max_radius > 0.0 ? max_radius
                              : median_radius * std::exp(log_normal_cut_sigmas * sigma);
  }
  return 0.0;
}

double RadiusDistribution::sample(std::mt19937_64& rng) const {
  validate();
  return draw(*this, rng);
}

// ---------------------------------------------------------------------------------------------
// InsertionRegion

void InsertionRegion::validate() const {
  switch (kind) {
    case Kind::box:
      if (!is_finite(lo) || !is_finite(hi) || !(hi.x > lo.x && hi.y > lo.y && hi.z > lo.z)) {
        throw InputError(fmt::format(
            "insertion region: a box needs finite corners with hi > lo in x, y and z (got lo {}, "
            "hi {} m)",
            vec_text(lo), vec_text(hi)));
      }
      return;
    case Kind::cylinder: {
      if (!is_finite(base_center)) {
        throw InputError(fmt::format("insertion region: cylinder base_center {} is not finite",
                                     vec_text(base_center)));
      }
      const double n = norm(axis);
      if (!is_finite(axis) || !std::isfinite(n) || !(n > 0.0)) {
        throw InputError(fmt::format(
            "insertion region: cylinder axis {} is not a direction; give a non-zero vector such "
            "as (0, 0, 1)",
            vec_text(axis)));
      }
      if (!positive_finite(radius) || !positive_finite(height)) {
        throw InputError(fmt::format(
            "insertion region: a cylinder needs radius > 0 and height > 0 (got radius {:g} m, "
            "height {:g} m)",
            radius, height));
      }
      return;
    }
  }
  throw InputError("insertion region: unknown kind");
}

bool InsertionRegion::contains_sphere(const Vec3& centre, double r) const noexcept {
  const double reach = r * (1.0 - contains_tolerance);
  switch (kind) {
    case Kind::box:
      return centre.x - reach >= lo.x && centre.x + reach <= hi.x && centre.y - reach >= lo.y &&
             centre.y + reach <= hi.y && centre.z - reach >= lo.z && centre.z + reach <= hi.z;
    case Kind::cylinder: {
      const double n = norm(axis);
      if (!(n > 0.0)) return false;
      const Vec3 a = axis * (1.0 / n);
      const Vec3 d = centre - base_center;
      const double h = dot(d, a);
      return h - reach >= 0.0 && h + reach <= height && norm(d - a * h) + reach <= radius;
    }
  }
  return false;
}

double InsertionRegion::volume() const noexcept {
  if (kind == Kind::box) return (hi.x - lo.x) * (hi.y - lo.y) * (hi.z - lo.z);
  return std::numbers::pi * radius * radius * height;
}

// ---------------------------------------------------------------------------------------------
// Lattice

std::vector<InsertedSphere> insert_lattice(const InsertionRegion& region,
                                           const RadiusDistribution& radii, std::size_t count,
                                           double gap_fraction, std::uint64_t seed) {
  region.validate();
  radii.validate();
  if (!std::isfinite(gap_fraction) || gap_fraction < 0.0) {
    throw InputError(
        fmt::format("lattice insertion: gap_fraction must be >= 0 (got {:g})", gap_fraction));
  }
  const double r = radii.max_possible_radius();
  const double s = 2.0 * r * (1.0 + gap_fraction);

  // The region as a frame, a layer of nodes (box: a rectangle, cylinder: a disc) and the layer
  // heights along e3. Across, the lattice is centred; the bottom layer sits half a spacing above
  // the floor when that leaves room at the top (else centred), ready to settle.
  Vec3 origin;
  Frame frame{{1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}};
  double length = 0.0;  // along e3
  double nu = 0.0;      // box only: nodes along e1 and e2
  double nv = 0.0;
  double u0 = 0.0;
  double v0 = 0.0;
  std::vector<std::array<double, 2>> disc;
  double per_layer = 0.0;
  if (region.kind == InsertionRegion::Kind::box) {
    origin = region.lo;
    const Vec3 ext = region.hi - region.lo;
    nu = nodes_along(ext.x, r, s);
    nv = nodes_along(ext.y, r, s);
    u0 = centred_start(ext.x, nu, s);
    v0 = centred_start(ext.y, nv, s);
    length = ext.z;
    per_layer = nu * nv;
  } else {
    origin = region.base_center;
    frame = frame_around(unit_axis(region));
    length = region.height;
    const double side = 2.0 * region.radius / s + 1.0;
    if (side * side > max_lattice_spheres) {
      throw InputError(fmt::format(
          "lattice insertion: a layer of the {} would hold about {:.3g} spheres of radius {:g} "
          "m, more than the limit of {:g}; check the units",
          region_text(region), side * side * std::numbers::pi / 4.0, r, max_lattice_spheres));
    }
    disc = disc_grid(region.radius, r, s, 0.0);
    if (auto offset = disc_grid(region.radius, r, s, 0.5 * s); offset.size() > disc.size())
      disc = std::move(offset);
    per_layer = static_cast<double>(disc.size());
  }
  const double layers = nodes_along(length, r, s);
  const double w0 = std::min(0.5 * s, centred_start(length, layers, s));
  const double fit = per_layer * layers;
  const double wanted = count == 0 ? fit : std::min(fit, static_cast<double>(count));
  if (wanted > max_lattice_spheres) {
    throw InputError(fmt::format(
        "lattice insertion: the {} would hold {:.3g} spheres of radius {:g} m, more than the "
        "limit of {:g}; check the units or give a count",
        region_text(region), fit, r, max_lattice_spheres));
  }
  check_memory_for(wanted, "lattice");

  std::vector<InsertedSphere> out;
  out.reserve(static_cast<std::size_t>(wanted));
  const auto limit = static_cast<std::size_t>(wanted);
  std::mt19937_64 rng(seed);
  // Nodes are inside by construction; the containment test only guards against rounding.
  auto add = [&](double u, double v, double w) {
    const Vec3 p = origin + frame.e1 * u + frame.e2 * v + frame.e3 * w;
    const double radius = draw(radii, rng);
    if (region.contains_sphere(p, radius)) out.push_back({p, radius});
    return out.size() >= limit;
  };
  if (limit == 0) return out;
  const auto n_layers = static_cast<std::size_t>(layers);
  for (std::size_t k = 0; k < n_layers; ++k) {
    const double w = w0 + static_cast<double>(k) * s;
    if (region.kind == InsertionRegion::Kind::box) {
      const auto n_u = static_cast<std::size_t>(nu);
      const auto n_v = static_cast<std::size_t>(nv);
      for (std::size_t j = 0; j < n_v; ++j) {
        for (std::size_t i = 0; i < n_u; ++i) {
          if (add(u0 + static_cast<double>(i) * s, v0 + static_cast<double>(j) * s, w)) return out;
        }
      }
    } else {
      for (const auto& [u, v] : disc) {
        if (add(u, v, w)) return out;
      }
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Random sequential addition

std::vector<InsertedSphere> insert_random(const InsertionRegion& region,
                                          const RadiusDistribution& radii, std::size_t count,
                                          std::span<const InsertedSphere> existing,
                                          std::uint64_t seed, std::size_t max_attempts_per_sphere,
                                          bool allow_fewer) {
  region.validate();
  radii.validate();
  if (max_attempts_per_sphere == 0)
    throw InputError("random insertion: max_attempts_per_sphere must be >= 1");
  for (std::size_t i = 0; i < existing.size(); ++i) {
    if (!is_finite(existing[i].position) || !positive_finite(existing[i].radius)) {
      throw InputError(fmt::format(
          "random insertion: existing sphere {} (at {}, radius {:g} m) needs a finite position "
          "and radius > 0",
          i, vec_text(existing[i].position), existing[i].radius));
    }
  }
  if (count == 0) return {};
  check_memory_for(static_cast<double>(count), "random");

  std::mt19937_64 rng(seed);
  std::vector<double> r(count);
  for (double& ri : r) ri = draw(radii, rng);
  // Largest first: big spheres find room while the region is empty; small ones fill the gaps.
  std::stable_sort(r.begin(), r.end(), std::greater<>());
  const double r_largest = r.front();

  const CentreSampler sample_centre(region);
  if (!sample_centre.fits(r_largest)) {
    throw InputError(
        fmt::format("random insertion: a sphere of radius {:g} m does not fit in the {}", r_largest,
                    region_text(region)));
  }

  const std::array<Vec3, 2> box = bounding_box(region);
  SphereGrid grid(box[0], box[1], 2.0 * r_largest, count + existing.size());
  // Existing spheres too large for the grid's one-cell reach are tested one by one.
  std::vector<InsertedSphere> large;
  double existing_volume = 0.0;
  for (const InsertedSphere& e : existing) {
    if (!may_touch_box(e, box)) continue;
    if (e.radius <= grid.cell_size() - r_largest) {
      grid.insert(e.position, e.radius);
    } else {
      large.push_back(e);
    }
    if (region.contains_sphere(e.position, e.radius)) existing_volume += sphere_volume(e.radius);
  }
  auto overlaps_large = [&](const Vec3& p, double radius) {
    return std::any_of(large.begin(), large.end(), [&](const InsertedSphere& e) {
      const Vec3 d = e.position - p;
      const double reach = radius + e.radius;
      return dot(d, d) < reach * reach;
    });
  };

  std::vector<InsertedSphere> out;
  out.reserve(count);
  double placed_volume = 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    bool placed = false;
    for (std::size_t attempt = 0; attempt < max_attempts_per_sphere && !placed; ++attempt) {
      const Vec3 p = sample_centre(r[i], rng);
      if (grid.overlaps(p, r[i]) || overlaps_large(p, r[i])) continue;
      grid.insert(p, r[i]);
      out.push_back({p, r[i]});
      placed_volume += sphere_volume(r[i]);
      placed = true;
    }
    if (!placed && allow_fewer) break;
    if (!placed) {
      const double v = region.volume();
      const std::string from_existing =
          existing_volume > 0.0
              ? fmt::format(", of which {:.3f} are existing spheres", existing_volume / v)
              : std::string{};
      throw InputError(fmt::format(
          "random insertion: sphere {} of {} (radius {:g} m) found no free place in {} trials; "
          "{} placed, filling a volume fraction {:.3f} of the {} ({:g} m^3){}. Random sequential "
          "addition jams near a volume fraction of 0.3-0.38: use lattice insertion, or a taller "
          "region and let the particles settle",
          i + 1, count, r[i], max_attempts_per_sphere, i, (placed_volume + existing_volume) / v,
          region_text(region), v, from_existing));
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Sphere files

std::vector<SphereFileRow> read_sphere_file(const std::filesystem::path& file) {
  // Row by row: a million spheres as text cells would take several times their numbers.
  CsvReader table(file);
  constexpr std::string_view hint =
      "a sphere file needs columns x, y, z, radius (SI units) and optionally vx, vy, vz";
  // SI only: a silently ignored "[mm]" would make every sphere a thousand times too large.
  auto check_unit = [&](std::size_t c, std::string_view unit) {
    const std::string& text = table.header().cells[c].text;
    const ColumnName name = split_column_name(text);
    if (!name.unit.empty() && name.unit != unit) {
      table.fail(table.header(), c,
                 fmt::format("column '{}': unit '{}', but sphere files are in SI units ({}); "
                             "convert the values",
                             text, name.unit, unit));
    }
    return c;
  };
  const std::size_t cx = check_unit(table.column("x", hint), "m");
  const std::size_t cy = check_unit(table.column("y", hint), "m");
  const std::size_t cz = check_unit(table.column("z", hint), "m");
  const std::size_t cr = check_unit(table.column("radius", hint), "m");
  const std::array<std::optional<std::size_t>, 3> cv{
      table.find_column("vx"), table.find_column("vy"), table.find_column("vz")};
  const bool any_velocity = cv[0] || cv[1] || cv[2];
  if (any_velocity) {
    constexpr std::array<std::string_view, 3> names{"vx", "vy", "vz"};
    for (std::size_t k = 0; k < 3; ++k) {
      if (!cv[k]) {
        table.fail(table.header(), fmt::format("no column '{}' (the header has: {}); give all of "
                                               "vx, vy, vz or none (at rest)",
                                               names[k], table.header_names()));
      }
      check_unit(*cv[k], "m/s");
    }
  }

  const std::optional<std::size_t> cl = table.find_column("liquid_content");
  if (cl) check_unit(*cl, "-");

  std::vector<SphereFileRow> rows;
  CsvRow row;
  while (table.next(row)) {
    SphereFileRow s;
    s.position = {table.number(row, cx), table.number(row, cy), table.number(row, cz)};
    s.radius = table.number(row, cr);
    if (!(s.radius > 0.0)) {
      table.fail(row, cr,
                 fmt::format("column '{}': {} is not a radius (must be > 0 m)",
                             table.header().cells[cr].text, row.cells[cr].text));
    }
    if (any_velocity) {
      s.velocity = {table.number(row, *cv[0]), table.number(row, *cv[1]),
                    table.number(row, *cv[2])};
    }
    if (cl) {
      s.liquid_content = table.number(row, *cl);
      if (!(*s.liquid_content >= 0.0 && *s.liquid_content <= 1.0)) {
        table.fail(row, *cl,
                   fmt::format("column 'liquid_content': {} is outside [0, 1] (liquid volume / "
                               "solid volume)",
                               row.cells[*cl].text));
      }
    }
    rows.push_back(s);
  }
  return rows;
}

void write_sphere_file(const std::filesystem::path& file, std::span<const SphereFileRow> rows) {
  std::string out = "x,y,z,radius,vx,vy,vz\n";
  out.reserve(out.size() + rows.size() * 7 * 25);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const SphereFileRow& s = rows[i];
    if (!is_finite(s.position) || !is_finite(s.velocity) || !positive_finite(s.radius)) {
      throw InputError(fmt::format(
          "{}: error: sphere {} (position {}, radius {:g}, velocity {}) needs finite values and "
          "radius > 0; the file could not be read back",
          file.string(), i, vec_text(s.position), s.radius, vec_text(s.velocity)));
    }
    // 17 significant digits read back to the same double.
    fmt::format_to(std::back_inserter(out),
                   "{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n", s.position.x,
                   s.position.y, s.position.z, s.radius, s.velocity.x, s.velocity.y, s.velocity.z);
  }
  write_file_atomically(file, out);
}

}  // namespace pendular
