// Particle insertion: lattice and random fills are overlap-free and inside the region, the radius
// samplers have the right statistics, everything is reproducible from the seed, and sphere files
// round-trip exactly and reject bad input with file:line.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "pendular/core/error.hpp"
#include "pendular/scenario/insertion.hpp"
#include "test_support.hpp"

namespace pendular {
namespace {

using Kind = RadiusDistribution::Kind;

RadiusDistribution mono(double r) {
  RadiusDistribution d;
  d.radius = r;
  return d;
}

RadiusDistribution log_normal(double median, double sigma) {
  RadiusDistribution d;
  d.kind = Kind::log_normal;
  d.median_radius = median;
  d.sigma = sigma;
  return d;
}

InsertionRegion box(Vec3 lo, Vec3 hi) {
  InsertionRegion r;
  r.lo = lo;
  r.hi = hi;
  return r;
}

InsertionRegion cylinder(Vec3 base, Vec3 axis, double radius, double height) {
  InsertionRegion r;
  r.kind = InsertionRegion::Kind::cylinder;
  r.base_center = base;
  r.axis = axis;
  r.radius = radius;
  r.height = height;
  return r;
}

/// Containment computed independently of contains_sphere, with a relative allowance for the
/// rounding of spheres set against the wall.
bool inside(const InsertionRegion& region, const InsertedSphere& s) {
  const double r = s.radius * (1.0 - 1e-9);
  const Vec3& p = s.position;
  if (region.kind == InsertionRegion::Kind::box) {
    return p.x - r >= region.lo.x && p.x + r <= region.hi.x && p.y - r >= region.lo.y &&
           p.y + r <= region.hi.y && p.z - r >= region.lo.z && p.z + r <= region.hi.z;
  }
  const Vec3 a = region.axis * (1.0 / norm(region.axis));
  const Vec3 d = p - region.base_center;
  const double h = dot(d, a);
  const Vec3 radial = d - a * h;
  return h >= r && h <= region.height - r && norm(radial) <= region.radius - r;
}

/// Brute force over all pairs: touching allowed up to rounding.
void expect_valid_packing(const InsertionRegion& region, const std::vector<InsertedSphere>& s,
                          const std::vector<InsertedSphere>& others = {}) {
  std::size_t outside = 0;
  for (const auto& si : s) {
    if (!inside(region, si) || !region.contains_sphere(si.position, si.radius)) ++outside;
  }
  EXPECT_EQ(outside, 0U);
  std::size_t overlapping = 0;
  auto overlap = [](const InsertedSphere& a, const InsertedSphere& b) {
    return norm(a.position - b.position) < (a.radius + b.radius) * (1.0 - 1e-9);
  };
  for (std::size_t i = 0; i < s.size(); ++i) {
    for (std::size_t j = i + 1; j < s.size(); ++j) overlapping += overlap(s[i], s[j]) ? 1U : 0U;
    for (const auto& o : others) overlapping += overlap(s[i], o) ? 1U : 0U;
  }
  EXPECT_EQ(overlapping, 0U);
}

double volume_of(const std::vector<InsertedSphere>& s) {
  double v = 0.0;
  for (const auto& si : s) v += 4.0 / 3.0 * std::numbers::pi * std::pow(si.radius, 3);
  return v;
}

bool identical(const std::vector<InsertedSphere>& a, const std::vector<InsertedSphere>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!(a[i].position == b[i].position) || a[i].radius != b[i].radius) return false;
  }
  return true;
}

TEST(InsertLattice, BoxThatFitsExactlyNCubed) {
  // Exactly representable: spacing 1, 8 per side.
  EXPECT_EQ(insert_lattice(box({0, 0, 0}, {8, 8, 8}), mono(0.5), 0, 0.0, 1).size(), 512U);
  // Not representable (0.01 / 0.002): rounding must not lose a layer.
  const auto fill =
      insert_lattice(box({-0.005, 0, 0.1}, {0.005, 0.01, 0.11}), mono(1e-3), 0, 0.0, 1);
  EXPECT_EQ(fill.size(), 125U);
  expect_valid_packing(box({-0.005, 0, 0.1}, {0.005, 0.01, 0.11}), fill);
  // A gap makes a side hold one fewer.
  EXPECT_EQ(insert_lattice(box({0, 0, 0}, {8, 8, 8}), mono(0.5), 0, 0.01, 1).size(), 343U);
}

TEST(InsertLattice, OrderIsXFastestLowestZFirstAndCountLimits) {
  const auto s = insert_lattice(box({0, 0, 0}, {3, 2, 5}), mono(0.5), 7, 0.0, 1);
  ASSERT_EQ(s.size(), 7U);
  EXPECT_EQ(s[0].position, (Vec3{0.5, 0.5, 0.5}));
  EXPECT_EQ(s[1].position, (Vec3{1.5, 0.5, 0.5}));
  EXPECT_EQ(s[3].position, (Vec3{0.5, 1.5, 0.5}));
  EXPECT_EQ(s[6].position, (Vec3{0.5, 0.5, 1.5}));
  // More requested than fit: all that fit.
  EXPECT_EQ(insert_lattice(box({0, 0, 0}, {3, 2, 5}), mono(0.5), 1000, 0.0, 1).size(), 30U);
}

TEST(InsertLattice, NoOverlapsAndInsideForBoxAndCylinder) {
  const InsertionRegion regions[] = {
      box({0.0, 0.0, 0.0}, {0.02, 0.03, 0.05}),
      cylinder({0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, 0.012, 0.03),
      cylinder({0.01, -0.02, 0.003}, {1.0, 1.0, 2.0}, 0.01, 0.025),
  };
  const RadiusDistribution dists[] = {mono(1e-3), log_normal(8e-4, 0.2)};
  for (const auto& region : regions) {
    for (const auto& dist : dists) {
      const auto s = insert_lattice(region, dist, 0, 0.05, 7);
      EXPECT_GT(s.size(), 50U);
      expect_valid_packing(region, s);
    }
  }
  // 15 layers of the same disc, each holding about the area open to centres over s^2.
  const auto c = insert_lattice(regions[1], mono(1e-3), 0, 0.0, 1);
  EXPECT_EQ(c.size() % 15, 0U);
  EXPECT_NEAR(static_cast<double>(c.size()) / 15.0, std::numbers::pi * 5.5 * 5.5, 10.0);
}

TEST(InsertRandom, ReachesTwentyPercentInBoxAndCylinder) {
  const InsertionRegion regions[] = {
      box({0.0, 0.0, 0.0}, {0.02, 0.02, 0.04}),
      cylinder({0.0, 0.0, 0.0}, {0.3, 0.0, 1.0}, 0.012, 0.04),
  };
  const RadiusDistribution dists[] = {mono(1e-3), log_normal(8e-4, 0.25)};
  for (const auto& region : regions) {
    for (const auto& dist : dists) {
      // Count for 20 % from the mean sphere volume (estimated from a sample of the radii).
      std::mt19937_64 rng(3);
      double mean_volume = 0.0;
      for (int i = 0; i < 5000; ++i) mean_volume += std::pow(dist.sample(rng), 3) / 5000.0;
      mean_volume *= 4.0 / 3.0 * std::numbers::pi;
      const auto n = static_cast<std::size_t>(0.2 * region.volume() / mean_volume);
      const auto s = insert_random(region, dist, n, {}, 11);
      ASSERT_EQ(s.size(), n);
      EXPECT_NEAR(volume_of(s) / region.volume(), 0.2, 0.02);
      expect_valid_packing(region, s);
      for (std::size_t i = 1; i < s.size(); ++i) EXPECT_LE(s[i].radius, s[i - 1].radius);
    }
  }
}

TEST(InsertRandom, RespectsExistingSpheres) {
  const InsertionRegion region = box({0.0, 0.0, 0.0}, {0.02, 0.02, 0.02});
  // A large obstacle (beyond the grid's reach) and one sphere outside the region, for good
  // measure, beside a first random group.
  const InsertedSphere obstacle{{0.01, 0.01, 0.01}, 4e-3};
  std::vector<InsertedSphere> first;
  for (const auto& s : insert_random(region, mono(1e-3), 150, {}, 1)) {
    if (norm(s.position - obstacle.position) >= s.radius + obstacle.radius) first.push_back(s);
  }
  first.push_back(obstacle);
  first.push_back({{0.5, 0.5, 0.5}, 1e-3});
  const auto second = insert_random(region, mono(6e-4), 400, first, 2);
  ASSERT_EQ(second.size(), 400U);
  expect_valid_packing(region, second, first);
}

TEST(InsertRandom, JamThrowsWithAdvice) {
  const InsertionRegion region = box({0.0, 0.0, 0.0}, {0.02, 0.02, 0.02});
  // 50 % by volume: beyond what random addition reaches.
  const double v = 4.0 / 3.0 * std::numbers::pi * 1e-9;
  const auto n = static_cast<std::size_t>(0.5 * region.volume() / v);
  try {
    (void)insert_random(region, mono(1e-3), n, {}, 1, 200);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("placed"), std::string::npos) << what;
    EXPECT_NE(what.find("volume fraction"), std::string::npos) << what;
    EXPECT_NE(what.find("0.3-0.38"), std::string::npos) << what;
    EXPECT_NE(what.find("lattice"), std::string::npos) << what;
  }
  // A sphere larger than the region is refused at once.
  EXPECT_THROW((void)insert_random(region, mono(0.011), 1, {}, 1), InputError);
}

TEST(InsertRadii, SampleStatistics) {
  std::mt19937_64 rng(2024);
  RadiusDistribution uni;
  uni.kind = Kind::uniform;
  uni.min_radius = 1e-3;
  uni.max_radius = 3e-3;
  double sum = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const double r = uni.sample(rng);
    ASSERT_GE(r, 1e-3);
    ASSERT_LE(r, 3e-3);
    sum += r;
  }
  EXPECT_NEAR(sum / 20000.0, 2e-3, 0.01 * 2e-3);

  const RadiusDistribution ln = log_normal(1e-3, 0.3);
  EXPECT_DOUBLE_EQ(ln.max_possible_radius(), 1e-3 * std::exp(1.2));
  std::vector<double> r(20000);
  double log_sum = 0.0;
  double log_sq = 0.0;
  for (double& ri : r) {
    ri = ln.sample(rng);
    ASSERT_LE(ri, ln.max_possible_radius());
    log_sum += std::log(ri / 1e-3);
    log_sq += std::pow(std::log(ri / 1e-3), 2);
  }
  std::nth_element(r.begin(), r.begin() + 10000, r.end());
  EXPECT_NEAR(r[10000], 1e-3, 0.02 * 1e-3);
  EXPECT_NEAR(std::sqrt(log_sq / 20000.0 - std::pow(log_sum / 20000.0, 2)), 0.3, 0.01);

  RadiusDistribution truncated = ln;
  truncated.min_radius = 0.9e-3;
  truncated.max_radius = 1.2e-3;
  EXPECT_EQ(truncated.max_possible_radius(), 1.2e-3);
  for (int i = 0; i < 1000; ++i) {
    const double ri = truncated.sample(rng);
    ASSERT_GE(ri, 0.9e-3);
    ASSERT_LE(ri, 1.2e-3);
  }
}

TEST(InsertRadii, PortableUniformFromRawEngineOutput) {
  // The standard fixes the 10000th output of a default-constructed mt19937_64.
  std::mt19937_64 rng;
  rng.discard(9999);
  EXPECT_EQ(uniform01(rng), static_cast<double>(9981545732273789042ULL >> 11U) * 0x1.0p-53);
}

TEST(InsertDeterminism, SameSeedSameSpheresOtherSeedOthers) {
  const InsertionRegion region = cylinder({0.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, 0.01, 0.03);
  const RadiusDistribution dist = log_normal(7e-4, 0.2);
  EXPECT_TRUE(
      identical(insert_lattice(region, dist, 0, 0.1, 5), insert_lattice(region, dist, 0, 0.1, 5)));
  EXPECT_FALSE(
      identical(insert_lattice(region, dist, 0, 0.1, 5), insert_lattice(region, dist, 0, 0.1, 6)));
  EXPECT_TRUE(
      identical(insert_random(region, dist, 300, {}, 5), insert_random(region, dist, 300, {}, 5)));
  EXPECT_FALSE(
      identical(insert_random(region, dist, 300, {}, 5), insert_random(region, dist, 300, {}, 6)));
}

TEST(InsertValidation, BadArgumentsNameTheProblem) {
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const InputError& e) {
      return std::string{e.what()};
    }
    return std::string{"(no error)"};
  };
  const InsertionRegion ok_box = box({0, 0, 0}, {1, 1, 1});
  RadiusDistribution bad_uniform;
  bad_uniform.kind = Kind::uniform;
  bad_uniform.min_radius = 2e-3;
  bad_uniform.max_radius = 1e-3;
  EXPECT_NE(message([&] {
              (void)insert_lattice(ok_box, bad_uniform, 0, 0.0, 1);
            }).find("min_radius <= max_radius"),
            std::string::npos);
  EXPECT_NE(message([&] { (void)insert_lattice(ok_box, mono(0.0), 0, 0.0, 1); }).find("radius > 0"),
            std::string::npos);
  EXPECT_NE(message([&] {
              (void)insert_lattice(ok_box, log_normal(1e-3, -1), 0, 0.0, 1);
            }).find("sigma >= 0"),
            std::string::npos);
  EXPECT_NE(message([&] {
              (void)insert_lattice(box({0, 0, 0}, {1, 0, 1}), mono(0.1), 0, 0.0, 1);
            }).find("hi > lo"),
            std::string::npos);
  EXPECT_NE(message([&] {
              (void)insert_random(cylinder({0, 0, 0}, {0, 0, 0}, 1, 1), mono(0.1), 1, {}, 1);
            }).find("axis"),
            std::string::npos);
  EXPECT_NE(message([&] {
              (void)insert_random(cylinder({0, 0, 0}, {0, 0, 1}, 1, -1), mono(0.1), 1, {}, 1);
            }).find("height > 0"),
            std::string::npos);
  EXPECT_NE(
      message([&] { (void)insert_lattice(ok_box, mono(0.1), 0, -0.5, 1); }).find("gap_fraction"),
      std::string::npos);
  RadiusDistribution far_tail = log_normal(1e-3, 0.1);
  far_tail.min_radius = 5e-3;
  far_tail.max_radius = 6e-3;
  EXPECT_NE(message([&] { (void)insert_lattice(ok_box, far_tail, 0, 0.0, 1); }).find("keeps only"),
            std::string::npos);
  EXPECT_NE(message([&] {
              (void)insert_lattice(box({0, 0, 0}, {1, 1, 1}), mono(1e-6), 0, 0.0, 1);
            }).find("limit"),
            std::string::npos);
}

TEST(InsertSphereFile, RoundTripIsBitwiseExact) {
  const std::vector<SphereFileRow> rows = {
      {{1.0 / 3.0, -0.0, 6.02214076e23}, 1e-3 / 7.0, {0.1, -2.5e-300, 4.9e-324}, std::nullopt},
      {{-1e-17, 0.1 + 0.2, std::nextafter(1.0, 2.0)}, 0.5, {0.0, 0.0, -1.0}, std::nullopt},
  };
  const testing::TempFile tmp("unused", "");
  const auto path = tmp.dir() / "spheres.csv";
  write_sphere_file(path, rows);
  const auto back = read_sphere_file(path);
  ASSERT_EQ(back.size(), rows.size());
  auto bits = [](const SphereFileRow& r) {
    return std::vector<std::uint64_t>{
        std::bit_cast<std::uint64_t>(r.position.x), std::bit_cast<std::uint64_t>(r.position.y),
        std::bit_cast<std::uint64_t>(r.position.z), std::bit_cast<std::uint64_t>(r.radius),
        std::bit_cast<std::uint64_t>(r.velocity.x), std::bit_cast<std::uint64_t>(r.velocity.y),
        std::bit_cast<std::uint64_t>(r.velocity.z)};
  };
  for (std::size_t i = 0; i < rows.size(); ++i) EXPECT_EQ(bits(back[i]), bits(rows[i]));
}

TEST(InsertSphereFile, ColumnsInAnyOrderExtrasIgnoredVelocityOptional) {
  const testing::TempFile f("s.csv", "# a comment\nid,radius,z [m],y,x\n7,0.5,3,2,1\n");
  const auto rows = read_sphere_file(f.path());
  ASSERT_EQ(rows.size(), 1U);
  EXPECT_EQ(rows[0].position, (Vec3{1, 2, 3}));
  EXPECT_EQ(rows[0].radius, 0.5);
  EXPECT_EQ(rows[0].velocity, (Vec3{0, 0, 0}));
}

TEST(InsertSphereFile, OptionalLiquidContentPerParticle) {
  const testing::TempFile f("s.csv", "x,y,z,radius,liquid_content\n1,2,3,0.5,0.01\n4,5,6,0.5,0\n");
  const auto rows = read_sphere_file(f.path());
  ASSERT_EQ(rows.size(), 2U);
  ASSERT_TRUE(rows[0].liquid_content.has_value());
  EXPECT_EQ(*rows[0].liquid_content, 0.01);
  EXPECT_EQ(*rows[1].liquid_content, 0.0);
  const testing::TempFile bad("b.csv", "x,y,z,radius,liquid_content\n1,2,3,0.5,2\n");
  try {
    (void)read_sphere_file(bad.path());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(bad.path().string() + ":2:"), std::string::npos)
        << e.what();
  }
}

TEST(InsertSphereFile, BadFilesPointAtFileAndLine) {
  auto message = [](const std::string& contents) {
    const testing::TempFile f("bad.csv", contents);
    try {
      (void)read_sphere_file(f.path());
    } catch (const InputError& e) {
      return std::pair{std::string{e.what()}, f.path().string()};
    }
    return std::pair{std::string{"(no error)"}, f.path().string()};
  };
  {
    const auto [what, file] = message("x,y,z\n1,2,3\n");
    EXPECT_NE(what.find(file + ":1:"), std::string::npos) << what;
    EXPECT_NE(what.find("'radius'"), std::string::npos) << what;
  }
  {
    const auto [what, file] = message("x,y,z,radius\n1,2,3,0.1\n1,nan,3,0.1\n");
    EXPECT_NE(what.find(file + ":3:"), std::string::npos) << what;
    EXPECT_NE(what.find("'y'"), std::string::npos) << what;
  }
  {
    const auto [what, file] = message("x,y,z,radius\n1,2,3,-0.1\n");
    EXPECT_NE(what.find(file + ":2:"), std::string::npos) << what;
    EXPECT_NE(what.find("'radius'"), std::string::npos) << what;
  }
  {
    const auto [what, file] = message("x,y,z,radius,vx,vy,vz\n1,2,3,0.1,inf,0,0\n");
    EXPECT_NE(what.find(file + ":2:"), std::string::npos) << what;
    EXPECT_NE(what.find("'vx'"), std::string::npos) << what;
  }
  {
    const auto [what, file] = message("x [mm],y,z,radius\n1,2,3,0.1\n");
    EXPECT_NE(what.find(file + ":1:"), std::string::npos) << what;
    EXPECT_NE(what.find("SI units"), std::string::npos) << what;
  }
  {
    const auto [what, file] = message("x,y,z,radius,vx,vy\n1,2,3,0.1,0,0\n");
    EXPECT_NE(what.find("'vz'"), std::string::npos) << what;
  }
}

TEST(InsertSphereFile, WriteRefusesNonFinite) {
  const testing::TempFile tmp("unused", "");
  const std::vector<SphereFileRow> rows = {{{std::nan(""), 0, 0}, 1.0, {}, std::nullopt}};
  EXPECT_THROW(write_sphere_file(tmp.dir() / "s.csv", rows), InputError);
  EXPECT_FALSE(std::filesystem::exists(tmp.dir() / "s.csv"));
}

}  // namespace
}  // namespace pendular
