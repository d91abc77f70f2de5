#pragma once
// Initial packings for many-particle scenarios: radius distributions, the region to fill, a
// lattice fill, random sequential addition, and sphere files (CSV) to read or write a packing.
// Pure geometry: nothing here knows about the engine; the caller turns spheres into particles.
//
// Determinism: every function takes a seed and gives the same spheres on every platform and
// compiler. std::mt19937_64 is fully specified by the standard, but std::uniform_real_distribution
// and std::normal_distribution are not (libstdc++ and libc++ return different numbers), so the
// samplers below are written out: uniform from the top 53 bits of one engine output, normal by
// Box-Muller. Beyond that only std::sqrt/log/exp/cos are used, so results agree wherever the C
// math library agrees (glibc for both GCC and Clang on Linux).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <random>
#include <span>
#include <vector>

#include "pendular/core/vec3.hpp"

namespace pendular {

/// Uniform in [0, 1) with 53 random bits, the same on every standard library.
inline double uniform01(std::mt19937_64& rng) noexcept {
  return static_cast<double>(rng() >> 11U) * 0x1.0p-53;
}

/// Standard normal by Box-Muller from two uniform01 draws (the second variate of the pair is
/// discarded, so the sampler keeps no state between calls).
double standard_normal(std::mt19937_64& rng) noexcept;

struct RadiusDistribution {
  enum class Kind { monodisperse, uniform, log_normal };
  Kind kind = Kind::monodisperse;
  double radius = 0.0;  ///< monodisperse [m]
  /// uniform: the range [m]. log_normal: optional truncation, 0 = none on that side.
  double min_radius = 0.0;
  double max_radius = 0.0;
  double median_radius = 0.0;  ///< log_normal: ln r ~ N(ln median_radius, sigma^2) [m]
  double sigma = 0.0;          ///< log_normal: standard deviation of ln r

  /// Throws InputError naming the problem (radius <= 0, min > max, sigma < 0, a truncation that
  /// keeps less than 0.1 % of the log-normal, non-finite values).
  void validate() const;

  /// The largest radius sample() can return, for sizing cells and lattices. A log-normal without
  /// max_radius is cut at median_radius * exp(4 sigma) (the 99.997 % quantile) so that this bound
  /// exists; samples above it are redrawn, as are those below min_radius.
  [[nodiscard]] double max_possible_radius() const;

  /// One radius; validates first (cheap), so a bad distribution throws InputError here.
  double sample(std::mt19937_64& rng) const;
};

struct InsertionRegion {
  enum class Kind { box, cylinder };
  Kind kind = Kind::box;
  Vec3 lo, hi;  ///< box: opposite corners, lo < hi in x, y and z [m]
  /// cylinder: from base_center along axis (any non-zero length; it is normalised) for height.
  Vec3 base_center;
  Vec3 axis{0.0, 0.0, 1.0};
  double radius = 0.0;
  double height = 0.0;

  /// Throws InputError naming the problem (box with hi <= lo, cylinder radius or height <= 0,
  /// zero axis, non-finite values).
  void validate() const;

  /// Whether the whole sphere lies inside. A sphere touching the wall counts as inside, with a
  /// rounding allowance of 1e-9 r, so that the spheres a lattice sets against the wall pass.
  [[nodiscard]] bool contains_sphere(const Vec3& centre, double r) const noexcept;

  [[nodiscard]] double volume() const noexcept;
};

struct InsertedSphere {
  Vec3 position;
  double radius = 0.0;
};

/// Spheres on a simple-cubic lattice of spacing 2 * max_possible_radius * (1 + gap_fraction)
/// filling the region, each wholly inside: at most `count` of them (0 = as many as fit; check
/// the size when you need an exact number), radii drawn from `radii` in lattice order. Across,
/// the lattice is centred (in a cylinder: the square grid on the axis or offset by half a
/// spacing, whichever holds more); the bottom layer sits half a spacing above the floor (box:
/// lo.z, cylinder: the base) when that leaves room at the top, else the layers are centred.
/// Order: x fastest, then y, then z, lowest z first (in a cylinder x, y, z are a local frame
/// whose z is the axis; axis (0, 0, 1) gives the global one), so a truncated fill is the bottom.
/// Throws InputError for invalid arguments or more than 1e8 spheres.
std::vector<InsertedSphere> insert_lattice(const InsertionRegion& region,
                                           const RadiusDistribution& radii, std::size_t count,
                                           double gap_fraction, std::uint64_t seed);

/// Random sequential addition: `count` spheres at uniformly random positions wholly inside the
/// region, overlapping neither each other nor `existing` (e.g. an earlier group; touching is
/// allowed). All radii are drawn first and the spheres are placed largest first, which is also
/// the order returned. Overlap tests use a uniform grid of cell size 2 * (largest new radius),
/// O(1) per trial; existing spheres larger than that are tested one by one.
/// Throws InputError when one sphere fails `max_attempts_per_sphere` trials: the message gives
/// how many were placed and the volume fraction reached; with `allow_fewer` the spheres placed
/// until then are returned instead (a pour into a region that has filled up). Random addition jams
/// near a volume fraction of 0.3-0.38; for denser packings use insert_lattice or a taller region
/// and let the particles settle.
std::vector<InsertedSphere> insert_random(const InsertionRegion& region,
                                          const RadiusDistribution& radii, std::size_t count,
                                          std::span<const InsertedSphere> existing,
                                          std::uint64_t seed,
                                          std::size_t max_attempts_per_sphere = 1000,
                                          bool allow_fewer = false);

/// One sphere of a sphere file [m, m/s].
struct SphereFileRow {
  Vec3 position;
  double radius = 0.0;
  Vec3 velocity;
  /// Liquid of this particle's film (liquid volume / solid volume) from an optional
  /// `liquid_content` column; absent: the insertion group's liquid applies.
  std::optional<double> liquid_content;
};

/// Reads a CSV sphere file: a header naming at least x, y, z and radius in any order, optionally
/// vx, vy, vz (all three or none; absent = at rest); other columns are ignored. Values are SI; a
/// unit in the header ("x [m]") must be m (m/s for velocities). Lines starting with '#' are
/// comments. Throws InputError "FILE:LINE:COL: error: column 'radius': ..." for a missing
/// column, a cell that is not a finite number, or radius <= 0.
std::vector<SphereFileRow> read_sphere_file(const std::filesystem::path& file);

/// Writes `x,y,z,radius,vx,vy,vz` with 17 significant digits (reads back bit for bit),
/// atomically. Throws InputError for a non-finite value (the file could not be read back) and
/// RuntimeFailure if the file cannot be written.
void write_sphere_file(const std::filesystem::path& file, std::span<const SphereFileRow> rows);

}  // namespace pendular
