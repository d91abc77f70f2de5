// The vectorised easo/washino kernel against the scalar pair loop it replaces: forces, torques,
// films and every pair state equal bit for bit over several evaluations of a wet random packing
// in which bridges form, rupture, stay in contact and apart, carry too little liquid to act and
// run particles short of liquid, for each capillary law, with the capillary force off, for
// compositions of the presets' parts (tangential lubrication off, another bridge or law), on one
// and two threads and for both instruction sets where the processor has them; and a whole
// `pendular run` of the wet bed example gives the same files with the kernel and without.
#include <gtest/gtest.h>

#include <array>
#include <random>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "pendular/force/nase_contact_simd.hpp"
#include "pendular/neighbor/domain.hpp"
#include "pendular/neighbor/list_pair_loop.hpp"
#include "pendular/setup/model_setup.hpp"
#include "simd_test_support.hpp"
#include "test_support.hpp"

namespace pendular {
namespace {

using testing::processor_simd;
using testing::same_bytes;

constexpr double time_step = 1e-6;
constexpr double reach = 1.2e-4;  ///< beyond every bridge's rupture distance here

struct WetPacking {
  ParticleStore particles;
  VerletList list;
  MaterialPairTable materials;
};

/// 1500 spheres of radius 0.4-0.6 mm at random in a periodic 11.5 mm cube (solid fraction ~0.55)
/// with random velocities and spins. Most carry 1 % liquid, a tenth none and a tenth a trace
/// (their bridges hold less than min_active_bridge_volume). Half the contacts start with a
/// bridge and a tangential spring, and two fifths of the pairs apart within the reach with a
/// bridge of random volume, many of them beyond their rupture distance, a few large enough for
/// filling angles beyond pi/4.
WetPacking make_wet_packing(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto symmetric = [&](double scale) { return scale * (2.0 * unit(rng) - 1.0); };
  WetPacking pk;
  pk.materials = MaterialPairTable({{2500.0, 1e7, 0.3}}, {{0.5}});
  pk.materials.set_friction(0, 0, 0.5, 0.02);
  constexpr double side = 11.5e-3;
  for (int k = 0; k < 1500; ++k) {
    ParticleInit init;
    init.position = {side * unit(rng), side * unit(rng), side * unit(rng)};
    init.velocity = {symmetric(0.1), symmetric(0.1), symmetric(0.1)};
    if (unit(rng) > 0.2)
      init.angular_velocity = {symmetric(50.0), symmetric(50.0), symmetric(50.0)};
    init.radius = 4e-4 + 2e-4 * unit(rng);
    init.density = 2500.0;
    const double kind = unit(rng);
    const double solid = sphere_volume(init.radius);
    init.liquid_volume = kind < 0.1 ? 0.0 : kind < 0.2 ? 1e-19 : 0.01 * solid;
    pk.particles.add(init);
  }
  const Domain domain{{0.0, 0.0, 0.0}, {side, side, side}, {true, true, true}};
  pk.list.build(pk.particles, domain, reach, 0.0);
  for (std::size_t k = 0; k < pk.list.pair_count(); ++k) {
    const ParticleStore& p = pk.particles;
    const std::uint32_t i = pk.list.first(k);
    const std::uint32_t j = pk.list.second(k);
    const Vec3 d = p.position[j] + pk.list.shift(k) - p.position[i];
    const double gap = norm(d) - p.radius[i] - p.radius[j];
    PairState s = pk.list.state(k);
    if (gap < 0.0 && unit(rng) < 0.5) {
      s.active = true;
      s.in_contact = true;
      s.ever_touched = true;
      s.bridge_formed = true;
      s.bridge_volume = std::min(p.liquid_volume[i], p.liquid_volume[j]) * 0.1;
      const double size = unit(rng) < 0.3 ? 1e-4 : 1e-7;  // the large ones slide
      s.tangential_spring = {symmetric(size), symmetric(size), symmetric(size)};
    } else if (gap >= 0.0 && gap < reach && unit(rng) < 0.4) {
      s.active = true;
      s.ever_touched = true;
      s.bridge_formed = true;
      // A twentieth hold 1e-10 m^3: Rabinovich's filling angle beyond the series' reach.
      s.bridge_volume = unit(rng) < 0.05 ? 1e-10 : std::pow(10.0, -14.5 + 2.5 * unit(rng));
    }
    pk.list.set_state(k, s);
  }
  return pk;
}

/// `evaluations` force evaluations, moving the particles between them; returns the particles
/// that ran short of liquid.
template <class Model>
std::uint64_t evaluate(const Model& model, WetPacking& pk, DryContactSimd simd, int threads,
                       int evaluations) {
  set_dry_contact_simd_limit(simd);
  ListLoopScratch scratch;
  ParticleStore& p = pk.particles;
  for (int e = 0; e < evaluations; ++e) {
    std::fill(p.force.begin(), p.force.end(), Vec3{});
    std::fill(p.torque.begin(), p.torque.end(), Vec3{});
    accumulate_list_pair_forces(model, HertzContact{}, p, p.velocity, p.angular_velocity, pk.list,
                                pk.materials, time_step, reach, true, threads, scratch,
                                [](std::size_t, std::size_t, std::size_t) {});
    // 20 steps' motion between evaluations, so that bridges form and rupture.
    for (std::size_t q = 0; q < p.size(); ++q) p.position[q] += p.velocity[q] * (20 * time_step);
  }
  set_dry_contact_simd_limit(DryContactSimd::avx512);
  return scratch.shortages;
}

template <class Model>
void expect_kernel_matches_scalar_loop(const Model& model, DryContactSimd simd, int threads) {
  if (processor_simd() < simd) GTEST_SKIP() << "this processor lacks the instruction set";
  const WetPacking start = make_wet_packing(7);
  WetPacking scalar = start;
  WetPacking vector = start;
  const std::uint64_t shortages = evaluate(model, scalar, DryContactSimd::none, threads, 4);
  evaluate(model, vector, simd, threads, 4);
  const ParticleStore& a = scalar.particles;
  const ParticleStore& b = vector.particles;
  EXPECT_TRUE(same_bytes(a.force, b.force));
  EXPECT_TRUE(same_bytes(a.torque, b.torque));
  EXPECT_TRUE(same_bytes(a.liquid_volume, b.liquid_volume));
  EXPECT_TRUE(same_bytes(scalar.list.snapshot().state_values, vector.list.snapshot().state_values));
  EXPECT_TRUE(same_bytes(scalar.list.snapshot().state_flags, vector.list.snapshot().state_flags));
  // The packing exercises what it should: bridges that stay in contact and apart, new ones,
  // ruptured ones, particles short of liquid.
  std::size_t in_contact = 0;
  std::size_t apart = 0;
  std::size_t formed = 0;
  std::size_t ruptured = 0;
  for (std::size_t k = 0; k < scalar.list.pair_count(); ++k) {
    const PairState& s = scalar.list.state(k);
    const PairState& s0 = start.list.state(k);
    if (s.bridge_formed && s0.bridge_formed) (s.in_contact ? in_contact : apart) += 1;
    formed += s.bridge_formed && !s0.bridge_formed ? 1 : 0;
    ruptured += !s.bridge_formed && s0.bridge_formed ? 1 : 0;
  }
  EXPECT_GT(scalar.list.pair_count(), 4096u);  // two threads take part
  EXPECT_GT(in_contact, 1000u);
  EXPECT_GT(apart, 150u);
  EXPECT_GT(formed, 1000u);
  EXPECT_GT(ruptured, 150u);
  // An easo cap is below a seventh of the film here: only washino's shares run films short.
  if constexpr (std::is_same_v<Model, WashinoModel>) {
    EXPECT_GT(shortages, 10u);
  }
}

NaseParameters parameters(CapillaryLaw law, bool capillary = true, double contact_angle = 0.3) {
  NaseParameters p;
  p.liquid.viscosity = 0.1;
  p.liquid.surface_tension = 0.02;
  p.liquid.contact_angle = contact_angle;
  p.capillary = capillary;
  p.capillary_law = law;
  p.bridge_volume_fraction = 0.4;  // washino: three new bridges take more than a film holds
  // The viscous floor S_min r_eff at ~10 um: most bridges apart lie beyond it (the Nase force's
  // division, the tangential damping's logarithm), the closer ones and every contact at it.
  p.min_separation_ratio = 0.04;
  return p;
}

/// The kernel of every instruction set this processor has against the scalar loop (skipped
/// without AVX2): the laws' coverage does not depend on the machine having AVX-512.
template <class Model>
void expect_kernels_match_scalar_loop(const Model& model, int threads) {
  if (processor_simd() == DryContactSimd::none) GTEST_SKIP() << "no AVX2 on this processor";
  for (const DryContactSimd simd : {DryContactSimd::avx2, DryContactSimd::avx512}) {
    if (processor_simd() < simd) continue;
    SCOPED_TRACE(simd == DryContactSimd::avx2 ? "avx2" : "avx512");
    expect_kernel_matches_scalar_loop(model, simd, threads);
  }
}

TEST(NaseContactSimd, EasoAvx512EqualsTheScalarLoopBitForBit) {
  expect_kernel_matches_scalar_loop(EasoModel{parameters(CapillaryLaw::model_default)},
                                    DryContactSimd::avx512, 1);
}

TEST(NaseContactSimd, WashinoAvx512EqualsTheScalarLoopBitForBit) {
  expect_kernel_matches_scalar_loop(WashinoModel{parameters(CapillaryLaw::model_default)},
                                    DryContactSimd::avx512, 1);
}

// A contact angle of 0 takes Rabinovich's filling term without cos alpha (sin theta = 0).
TEST(NaseContactSimd, WashinoAtZeroContactAngleEqualsTheScalarLoopBitForBit) {
  expect_kernels_match_scalar_loop(WashinoModel{parameters(CapillaryLaw::model_default, true, 0.0)},
                                   1);
}

TEST(NaseContactSimd, EasoAvx2EqualsTheScalarLoopBitForBit) {
  expect_kernel_matches_scalar_loop(EasoModel{parameters(CapillaryLaw::model_default)},
                                    DryContactSimd::avx2, 1);
}

TEST(NaseContactSimd, WashinoAvx2EqualsTheScalarLoopBitForBit) {
  expect_kernel_matches_scalar_loop(WashinoModel{parameters(CapillaryLaw::model_default)},
                                    DryContactSimd::avx2, 1);
}

TEST(NaseContactSimd, BothModelsEqualTheScalarLoopOnTwoThreads) {
  expect_kernels_match_scalar_loop(EasoModel{parameters(CapillaryLaw::model_default)}, 2);
  expect_kernels_match_scalar_loop(WashinoModel{parameters(CapillaryLaw::model_default)}, 2);
}

TEST(NaseContactSimd, EveryCapillaryLawEqualsTheScalarLoop) {
  for (const CapillaryLaw law :
       {CapillaryLaw::soulie, CapillaryLaw::rabinovich, CapillaryLaw::willett,
        CapillaryLaw::lian_seville, CapillaryLaw::mikami}) {
    SCOPED_TRACE(static_cast<int>(law));
    expect_kernels_match_scalar_loop(EasoModel{parameters(law)}, 1);
    expect_kernels_match_scalar_loop(WashinoModel{parameters(law)}, 1);
  }
}

/// The composition of `parts` (lubrication, rebound, bridge, capillary, tangential) with the
/// packing's liquid, as a config builds it.
CustomModel custom_model(const std::array<const char*, 5>& parts) {
  ModelSelection s;
  s.pair_model = "washino";
  s.nase = parameters(CapillaryLaw::model_default);
  s.lubrication = parts[0];
  s.rebound = parts[1];
  s.bridge_volume = parts[2];
  s.capillary = parts[3];
  s.tangential = parts[4];
  return std::get<CustomModel>(make_pair_model(s));
}

TEST(NaseContactSimd, CompositionsOfThePresetsPartsEqualTheScalarLoop) {
  for (const auto& parts : {std::array{"nase", "contact", "washino", "rabinovich", "none"},
                            std::array{"nase", "contact", "easo", "mikami", "none"},
                            std::array{"nase", "contact", "washino", "none", "none"}}) {
    SCOPED_TRACE(std::string{parts[2]} + "+" + parts[3] + "+" + parts[4]);
    const CustomModel model = custom_model(parts);
    ASSERT_TRUE(nase_kernel_takes(model));  // else both runs would take the scalar loop
    expect_kernels_match_scalar_loop(model, 1);
  }
  expect_kernels_match_scalar_loop(custom_model({"nase", "contact", "washino", "soulie", "none"}),
                                   2);
  // The kernel knows only the presets' lubrication and rebound.
  EXPECT_FALSE(nase_kernel_takes(custom_model({"davis", "contact", "washino", "soulie", "none"})));
  EXPECT_FALSE(
      nase_kernel_takes(custom_model({"nase", "glass-transition", "washino", "soulie", "none"})));
}

TEST(NaseContactSimd, WithoutCapillaryForceEqualsTheScalarLoop) {
  expect_kernels_match_scalar_loop(EasoModel{parameters(CapillaryLaw::model_default, false)}, 1);
  expect_kernels_match_scalar_loop(WashinoModel{parameters(CapillaryLaw::model_default, false)}, 1);
}

// Washino's onset reach takes the largest film from eight running maxima: the same value as
// one maximum, wherever the largest sits and for sizes around multiples of eight.
TEST(ListPairLoop, LargestFilmIsTheMaximumForEverySize) {
  EXPECT_EQ(largest_non_negative({}), 0.0);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> film(0.0, 1e-12);
  for (std::size_t size = 1; size <= 35; ++size) {
    for (std::size_t at = 0; at < size; ++at) {
      std::vector<double> films(size);
      for (double& v : films) v = film(rng);
      films[at] = 2e-12;  // the largest, at every place in turn
      ASSERT_EQ(largest_non_negative(films), 2e-12) << size << " " << at;
    }
  }
  EXPECT_EQ(largest_non_negative(std::vector<double>(9, 0.0)), 0.0);
}

/// The shipped settling bed's set-up with 1 % liquid on every sphere under `model`.
std::string wet_settling_bed(const std::string& model) {
  return R"(name = "wet-settling-bed"
[domain]
lo = [0.0, 0.0, -0.001]
hi = [0.012, 0.012, 0.03]
periodic = [true, true, false]
[particles]
density = 2500.0
youngs_modulus = 1e7
poisson_ratio = 0.3
restitution = 0.5
friction = 0.5
rolling_friction = 0.01
[contact]
model = "hertz"
[model]
name = ")" +
         model +
         R"("
[liquid]
viscosity = 0.1
surface_tension = 0.02
contact_angle = 0.2
[simulation]
time_step = 4e-6
steps = 6000
gravity = [0.0, 0.0, -9.81]
[output]
vtk_interval = 0.024
series_interval = 0.001
checkpoint_interval = 0.024
[[wall]]
type = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
[[insert]]
method = "lattice"
region = "box"
lo = [0.0, 0.0, 0.0005]
hi = [0.012, 0.012, 0.028]
radius = 0.0005
gap_fraction = 0.15
count = 1200
liquid_content = 0.01
)";
}

TEST(NaseContactSimd, WetSettlingBedRunWritesTheSameFilesAsTheScalarLoop) {
  if (processor_simd() == DryContactSimd::none) GTEST_SKIP() << "no AVX2 on this processor";
  for (const std::string model : {"easo", "washino"}) {
    SCOPED_TRACE(model);
    testing::TempFile scenario("bed.toml", wet_settling_bed(model));
    const auto run = [&](const std::string& environment, const std::string& name) {
      const auto out = scenario.dir() / name;
      const auto r = testing::run_command(environment + std::string{PENDULAR_BINARY} + " run " +
                                          scenario.path().string() + " --quiet --set " +
                                          "'output.directory=\"" + out.string() + "\"'");
      EXPECT_EQ(r.exit_code, 0) << r.output;
      return out;
    };
    const auto vector = run("", "vector");
    const auto scalar = run("PENDULAR_SIMD=0 ", "scalar");
    for (const char* file : {"checkpoint.bin", "series.csv", "particles_0000006000.vtp"}) {
      const std::string a = testing::slurp(vector / file);
      EXPECT_FALSE(a.empty()) << file;
      EXPECT_TRUE(a == testing::slurp(scalar / file)) << file;
    }
    // The bed has landed, and bridges join it: the last row's contacts (column 7) and bridges
    // (column 8) are in the hundreds.
    const std::string series = testing::slurp(vector / "series.csv");
    std::stringstream row(series.substr(series.rfind('\n', series.size() - 2) + 1));
    std::vector<std::string> cells;
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    ASSERT_GT(cells.size(), 7u) << series;
    EXPECT_GT(std::stoi(cells[6]), 200);
    EXPECT_GT(std::stoi(cells[7]), 500);
  }
}

}  // namespace
}  // namespace pendular
