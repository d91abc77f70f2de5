#include "pendular/force/dry_contact_simd.hpp"

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <cstring>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace pendular {

namespace {
std::atomic<bool> simd_enabled{true};

bool environment_allows_simd() noexcept {
  const char* value = std::getenv("PENDULAR_SIMD");
  return value == nullptr || std::strcmp(value, "0") != 0;
}
}  // namespace

void set_dry_contact_simd_enabled(bool enabled) noexcept {
  simd_enabled.store(enabled, std::memory_order_relaxed);
}

#if defined(__x86_64__)

bool dry_contact_simd_available() noexcept {
  static const bool usable = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0 && environment_allows_simd();
  }();
  return usable && simd_enabled.load(std::memory_order_relaxed);
}

// AVX2 only, no "fma": the compiler must not fuse a product into a sum, or the lanes would
// round differently from the scalar path.
#define PENDULAR_AVX2 __attribute__((target("avx2")))
#define PENDULAR_AVX2_INLINE __attribute__((target("avx2"), always_inline)) inline

namespace {

constexpr std::size_t lanes = 4;
/// Pairs filtered per block before the vector stage: long enough that the stage's vector loads
/// find the filter's scalar stores already written back.
constexpr std::size_t block = 64;

using V = __m256d;

PENDULAR_AVX2_INLINE V add(V a, V b) {
  return _mm256_add_pd(a, b);
}
PENDULAR_AVX2_INLINE V sub(V a, V b) {
  return _mm256_sub_pd(a, b);
}
PENDULAR_AVX2_INLINE V mul(V a, V b) {
  return _mm256_mul_pd(a, b);
}
PENDULAR_AVX2_INLINE V div(V a, V b) {
  return _mm256_div_pd(a, b);
}
PENDULAR_AVX2_INLINE V both(V mask, V a) {
  return _mm256_and_pd(mask, a);
}
PENDULAR_AVX2_INLINE V pick(V mask, V when_false, V when_true) {
  return _mm256_blendv_pd(when_false, when_true, mask);
}
/// -a exactly (the scalar unary minus flips the sign bit).
PENDULAR_AVX2_INLINE V negate(V a) {
  return _mm256_xor_pd(a, _mm256_set1_pd(-0.0));
}
PENDULAR_AVX2_INLINE V magnitude(V a) {
  return _mm256_andnot_pd(_mm256_set1_pd(-0.0), a);
}
/// Three lanes-wide components; every operation as Vec3's, component by component.
struct V3 {
  V x, y, z;
};
PENDULAR_AVX2_INLINE V3 add(const V3& a, const V3& b) {
  return {add(a.x, b.x), add(a.y, b.y), add(a.z, b.z)};
}
PENDULAR_AVX2_INLINE V3 sub(const V3& a, const V3& b) {
  return {sub(a.x, b.x), sub(a.y, b.y), sub(a.z, b.z)};
}
PENDULAR_AVX2_INLINE V3 scale(const V3& a, V s) {
  return {mul(a.x, s), mul(a.y, s), mul(a.z, s)};
}
PENDULAR_AVX2_INLINE V dot(const V3& a, const V3& b) {
  return add(add(mul(a.x, b.x), mul(a.y, b.y)), mul(a.z, b.z));
}
PENDULAR_AVX2_INLINE V3 cross(const V3& a, const V3& b) {
  return {sub(mul(a.y, b.z), mul(a.z, b.y)), sub(mul(a.z, b.x), mul(a.x, b.z)),
          sub(mul(a.x, b.y), mul(a.y, b.x))};
}
PENDULAR_AVX2_INLINE V3 pick(V mask, const V3& when_false, const V3& when_true) {
  return {pick(mask, when_false.x, when_true.x), pick(mask, when_false.y, when_true.y),
          pick(mask, when_false.z, when_true.z)};
}
PENDULAR_AVX2_INLINE V3 both(V mask, const V3& a) {
  return {both(mask, a.x), both(mask, a.y), both(mask, a.z)};
}
/// The Vec3s at four addresses as three lane vectors. Two 16-byte loads and a scalar per lane
/// and a transpose: cheaper than three gathers on processors whose gathers are microcoded.
PENDULAR_AVX2_INLINE V3 transpose_lanes(const Vec3* p0, const Vec3* p1, const Vec3* p2,
                                        const Vec3* p3) {
  const V xy02 =
      _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(&p0->x)), _mm_loadu_pd(&p2->x), 1);
  const V xy13 =
      _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(&p1->x)), _mm_loadu_pd(&p3->x), 1);
  return {_mm256_unpacklo_pd(xy02, xy13), _mm256_unpackhi_pd(xy02, xy13),
          _mm256_set_pd(p3->z, p2->z, p1->z, p0->z)};
}

/// The Vec3s of particles index[0..3] in `base`.
PENDULAR_AVX2_INLINE V3 load_lanes(const Vec3* base, const std::uint32_t* index) {
  return transpose_lanes(base + index[0], base + index[1], base + index[2], base + index[3]);
}

/// The doubles of particles index[0..3] in `base`.
PENDULAR_AVX2_INLINE V load_lanes(const double* base, const std::uint32_t* index) {
  return _mm256_set_pd(base[index[3]], base[index[2]], base[index[1]], base[index[0]]);
}

/// The pairs that passed the block's filter and then their geometry, structure of arrays;
/// padded to whole vectors.
constexpr std::size_t staged_size = block + lanes;

/// One staged vector quantity, component arrays side by side.
struct StagedVec3 {
  alignas(32) double x[staged_size];
  alignas(32) double y[staged_size];
  alignas(32) double z[staged_size];

  void set(std::size_t k, const Vec3& v) noexcept {
    x[k] = v.x;
    y[k] = v.y;
    z[k] = v.z;
  }
  [[nodiscard]] Vec3 at(std::size_t k) const noexcept { return {x[k], y[k], z[k]}; }
};

PENDULAR_AVX2_INLINE V3 load(const StagedVec3& v, std::size_t first) {
  return {_mm256_load_pd(v.x + first), _mm256_load_pd(v.y + first), _mm256_load_pd(v.z + first)};
}
PENDULAR_AVX2_INLINE void store(StagedVec3& v, std::size_t first, const V3& value) {
  _mm256_store_pd(v.x + first, value.x);
  _mm256_store_pd(v.y + first, value.y);
  _mm256_store_pd(v.z + first, value.z);
}

struct StagedPairs {
  static constexpr std::size_t size = staged_size;
  StagedVec3 separation;  ///< x_j + shift - x_i
  std::uint32_t i[size];  ///< particle slots
  std::uint32_t j[size];
  std::size_t slot[size];  ///< list index
  // PairGeometry's fields that the laws read.
  StagedVec3 normal;
  alignas(32) double overlap[size];  ///< -gap
  alignas(32) double contact_root[size];
  alignas(32) double contact_root_mass[size];
  alignas(32) double approach_speed[size];
  StagedVec3 sliding;
  alignas(32) double lever_i[size];
  alignas(32) double lever_j[size];
  alignas(32) double effective_radius[size];
};

/// Material constants of the four lanes' pairs, as the scalar laws combine them.
struct LaneMaterial {
  V normal_stiffness_scale;      ///< 4/3 E*
  V tangential_stiffness_scale;  ///< 8 G*
  V friction, rolling_friction, hertz_damping_scale, mindlin_damping_scale;
};

PENDULAR_AVX2_INLINE LaneMaterial lane_material(const PairMaterial* m) {
  // The scalar laws evaluate 4.0 / 3.0 * E* * root and 8.0 * G* * root left to right.
  return {_mm256_set1_pd(4.0 / 3.0 * m->effective_modulus),
          _mm256_set1_pd(8.0 * m->effective_shear_modulus),
          _mm256_set1_pd(m->friction),
          _mm256_set1_pd(m->rolling_friction),
          _mm256_set1_pd(m->hertz_damping_scale),
          _mm256_set1_pd(m->mindlin_damping_scale)};
}

/// One field of the four lanes' materials.
PENDULAR_AVX2_INLINE V lane_field(const PairMaterial* const (&m)[lanes],
                                  double PairMaterial::*member) {
  return _mm256_set_pd(m[3]->*member, m[2]->*member, m[1]->*member, m[0]->*member);
}

PENDULAR_AVX2_INLINE LaneMaterial lane_material(const PairMaterial* const (&m)[lanes]) {
  return {mul(_mm256_set1_pd(4.0 / 3.0), lane_field(m, &PairMaterial::effective_modulus)),
          mul(_mm256_set1_pd(8.0), lane_field(m, &PairMaterial::effective_shear_modulus)),
          lane_field(m, &PairMaterial::friction),
          lane_field(m, &PairMaterial::rolling_friction),
          lane_field(m, &PairMaterial::hertz_damping_scale),
          lane_field(m, &PairMaterial::mindlin_damping_scale)};
}

/// Stage 2 (after the filter): fill_pair_geometry and add_spin_sliding of the staged pairs from
/// `first`, lane by lane. The geometries of a block are computed before any force law: their
/// square-root chains are independent, so the processor overlaps them instead of waiting for each.
PENDULAR_AVX2_INLINE void geometry_lanes(const DryContactArrays& a, StagedPairs& s,
                                         std::size_t first) {
  const V3 d = load(s.separation, first);
  const V zero = _mm256_setzero_pd();
  const V one = _mm256_set1_pd(1.0);
  const V r_i = load_lanes(a.radius, s.i + first);
  const V r_j = load_lanes(a.radius, s.j + first);
  const V m_i = load_lanes(a.mass, s.i + first);
  const V m_j = load_lanes(a.mass, s.j + first);
  const V radius_sum = add(r_i, r_j);
  const V mass_sum = add(m_i, m_j);
  const V inverse_sums = div(one, mul(radius_sum, mass_sum));
  const V inverse_radius_sum = mul(inverse_sums, mass_sum);
  const V effective_radius = mul(mul(r_i, r_j), inverse_radius_sum);
  const V effective_mass = mul(mul(m_i, m_j), mul(inverse_sums, radius_sum));
  const V distance = _mm256_sqrt_pd(dot(d, d));
  const V gap = sub(sub(distance, r_i), r_j);
  const V contact = _mm256_cmp_pd(gap, zero, _CMP_LT_OQ);
  const V overlap = negate(gap);
  // Lanes apart take sqrt of a negative number here; the mask makes them 0, as the scalar path.
  const V contact_root = both(contact, _mm256_sqrt_pd(mul(effective_radius, overlap)));
  const V contact_root_mass = both(contact, _mm256_sqrt_pd(mul(contact_root, effective_mass)));
  const V3 normal = scale(d, div(one, distance));
  const V3 relative_velocity =
      sub(load_lanes(a.velocity, s.i + first), load_lanes(a.velocity, s.j + first));
  const V approach_speed = dot(relative_velocity, normal);
  const V lever_i = mul(mul(distance, r_i), inverse_radius_sum);
  const V lever_j = mul(mul(distance, r_j), inverse_radius_sum);
  const V3 spin_i = load_lanes(a.angular_velocity, s.i + first);
  const V3 spin_j = load_lanes(a.angular_velocity, s.j + first);
  const V3 sliding = add(sub(relative_velocity, scale(normal, approach_speed)),
                         cross(add(scale(spin_i, lever_i), scale(spin_j, lever_j)), normal));
  store(s.normal, first, normal);
  _mm256_store_pd(s.overlap + first, overlap);
  _mm256_store_pd(s.contact_root + first, contact_root);
  _mm256_store_pd(s.contact_root_mass + first, contact_root_mass);
  _mm256_store_pd(s.approach_speed + first, approach_speed);
  store(s.sliding, first, sliding);
  _mm256_store_pd(s.lever_i + first, lever_i);
  _mm256_store_pd(s.lever_j + first, lever_j);
  _mm256_store_pd(s.effective_radius + first, effective_radius);
}

/// Stage 3: the laws, pair states and forces of the staged pairs from `first`; `count` (1..4)
/// of the lanes are real pairs.
PENDULAR_AVX2_INLINE void force_lanes(const DryContactArrays& a, const StagedPairs& s,
                                      std::size_t first, std::size_t count,
                                      const LaneMaterial* uniform) {
  const V zero = _mm256_setzero_pd();
  const V3 normal = load(s.normal, first);
  const V overlap = _mm256_load_pd(s.overlap + first);
  const V contact = _mm256_cmp_pd(overlap, zero, _CMP_GT_OQ);  // gap < 0
  const V contact_root = _mm256_load_pd(s.contact_root + first);
  const V contact_root_mass = _mm256_load_pd(s.contact_root_mass + first);
  const V approach_speed = _mm256_load_pd(s.approach_speed + first);
  const V3 sliding = load(s.sliding, first);
  const V lever_i = _mm256_load_pd(s.lever_i + first);
  const V lever_j = _mm256_load_pd(s.lever_j + first);

  LaneMaterial per_lane;
  if (uniform == nullptr) {
    const PairMaterial* m[lanes];
    for (std::size_t l = 0; l < lanes; ++l) {
      m[l] =
          &a.materials[a.material[s.i[first + l]] * a.material_count + a.material[s.j[first + l]]];
    }
    per_lane = lane_material(m);
  }
  const LaneMaterial& mat = uniform != nullptr ? *uniform : per_lane;

  // HertzContact::normal_force (DryModel: the contact force alone, 0 apart).
  const V spring_force = mul(mul(mat.normal_stiffness_scale, contact_root), overlap);
  const V damping_force = mul(mul(mat.hertz_damping_scale, contact_root_mass), approach_speed);
  const V normal_force = both(contact, add(spring_force, damping_force));
  const V normal_magnitude = magnitude(normal_force);

  // mindlin_tangential_force where friction > 0 and the solids overlap.
  const std::size_t* slot = s.slot + first;
  const V3 spring_old =
      transpose_lanes(&a.state[slot[0]].tangential_spring, &a.state[slot[1]].tangential_spring,
                      &a.state[slot[2]].tangential_spring, &a.state[slot[3]].tangential_spring);
  const V3 spring_turned = sub(spring_old, scale(normal, dot(spring_old, normal)));
  const V3 spring = add(spring_turned, scale(sliding, _mm256_set1_pd(a.time_step)));
  const V stiffness = mul(mat.tangential_stiffness_scale, contact_root);
  const V3 elastic = scale(spring, negate(stiffness));
  const V limit = mul(mat.friction, normal_magnitude);
  const V squared = dot(elastic, elastic);
  const V slips = _mm256_cmp_pd(squared, mul(limit, limit), _CMP_GT_OQ);
  const V tangential_damping = mul(mat.mindlin_damping_scale, contact_root_mass);
  V3 mindlin = sub(elastic, scale(sliding, tangential_damping));
  V3 spring_new = spring;
  if (_mm256_movemask_pd(slips) != 0) {  // the Coulomb branch's root and division only if used
    const V coulomb_scale = div(limit, _mm256_sqrt_pd(squared));
    mindlin = pick(slips, mindlin, scale(elastic, coulomb_scale));
    spring_new = pick(slips, spring, scale(spring, coulomb_scale));
  }
  const V rubs = _mm256_and_pd(contact, _mm256_cmp_pd(mat.friction, zero, _CMP_GT_OQ));
  // The response's tangential force starts at +0 and the Mindlin force is added to it.
  const V3 tangential = both(rubs, add(V3{zero, zero, zero}, mindlin));
  const V3 spring_kept = pick(rubs, spring_old, spring_new);

  // rolling_resistance_torque where mu_r > 0, the solids overlap and the spins differ.
  V3 rolling{zero, zero, zero};
  const V resists = _mm256_and_pd(contact, _mm256_cmp_pd(mat.rolling_friction, zero, _CMP_GT_OQ));
  if (_mm256_movemask_pd(resists) != 0) {
    const V3 relative_spin = sub(load_lanes(a.angular_velocity, s.i + first),
                                 load_lanes(a.angular_velocity, s.j + first));
    const V spin = _mm256_sqrt_pd(dot(relative_spin, relative_spin));
    const V rolling_scale = div(mul(mul(negate(mat.rolling_friction), normal_magnitude),
                                    _mm256_load_pd(s.effective_radius + first)),
                                spin);
    const V rolls = _mm256_and_pd(resists, _mm256_cmp_pd(spin, zero, _CMP_NEQ_UQ));
    rolling = both(rolls, scale(relative_spin, rolling_scale));
  }

  // pair_forces: the normal total is contact + viscous (0) + capillary (0).
  const V normal_total = add(add(normal_force, zero), zero);
  const V3 on_i = sub(tangential, scale(normal, normal_total));
  const V3 arm_cross_force = cross(normal, tangential);
  const V3 torque_i = add(scale(arm_cross_force, lever_i), rolling);
  const V3 torque_j = sub(scale(arm_cross_force, lever_j), rolling);

  alignas(32) double out[12][lanes];
  const V* parts[12] = {&on_i.x,     &on_i.y,        &on_i.z,        &torque_i.x,
                        &torque_i.y, &torque_i.z,    &torque_j.x,    &torque_j.y,
                        &torque_j.z, &spring_kept.x, &spring_kept.y, &spring_kept.z};
  for (std::size_t c = 0; c < 12; ++c) _mm256_store_pd(out[c], *parts[c]);
  const int touching = _mm256_movemask_pd(contact);

  // Pair states and the scatter, in pair order as the scalar loop.
  for (std::size_t l = 0; l < count; ++l) {
    PairState& state = a.state[s.slot[first + l]];
    const bool in_contact = ((touching >> l) & 1) != 0;
    if (!state.active && !in_contact) continue;
    if (in_contact) {
      state.active = true;
      state.in_contact = true;
      state.ever_touched = true;
      state.tangential_spring = {out[9][l], out[10][l], out[11][l]};
    } else {
      state = PairState{};  // DryModel: a pair apart has finished
    }
    const std::uint32_t i = s.i[first + l];
    const std::uint32_t j = s.j[first + l];
    const Vec3 f{out[0][l], out[1][l], out[2][l]};
    a.force[i] += f;
    a.force[j] -= f;
    a.torque[i] += Vec3{out[3][l], out[4][l], out[5][l]};
    a.torque[j] += Vec3{out[6][l], out[7][l], out[8][l]};
  }
}

}  // namespace

PENDULAR_AVX2 void accumulate_dry_hertz_pairs_simd(const DryContactArrays& a, std::size_t begin,
                                                   std::size_t end) noexcept {
  LaneMaterial uniform_material;
  const bool uniform = a.material_count == 1;
  if (uniform) uniform_material = lane_material(a.materials);
  StagedPairs staged_pairs;
  StagedPairs& s = staged_pairs;
  for (std::size_t block_start = begin; block_start < end; block_start += block) {
    const std::size_t block_end = std::min(end, block_start + block);
    // Stage 1, the scalar loop's filter unchanged: a pair without history is skipped when its
    // centres are farther apart than the radii plus the reach.
    std::size_t staged = 0;
    for (std::size_t k = block_start; k < block_end; ++k) {
      const std::uint32_t i = a.pair_i[k];
      const std::uint32_t j = a.pair_j[k];
      const Vec3 d = a.position[j] + a.shifts[a.pair_shift[k]] - a.position[i];
      const double squared = pendular::dot(d, d);
      const double radius_sum = a.radius[i] + a.radius[j];
      // Written always and kept or overwritten: a quarter of a bed's candidates fail the test
      // in no pattern, and a branch on it would be mispredicted for many of them.
      s.separation.set(staged, d);
      s.i[staged] = i;
      s.j[staged] = j;
      s.slot[staged] = k;
      const bool keep =
          a.state[k].active || squared < (radius_sum + a.reach) * (radius_sum + a.reach);
      staged += keep ? 1 : 0;
    }
    if (staged == 0) continue;
    // Pad with copies of the last pair: the padding lanes are computed and never stored.
    for (std::size_t q = staged; q % lanes != 0; ++q) {
      s.separation.set(q, s.separation.at(staged - 1));
      s.i[q] = s.i[staged - 1];
      s.j[q] = s.j[staged - 1];
      s.slot[q] = s.slot[staged - 1];
    }
    for (std::size_t first = 0; first < staged; first += lanes) geometry_lanes(a, s, first);
    for (std::size_t first = 0; first < staged; first += lanes) {
      force_lanes(a, s, first, std::min(lanes, staged - first),
                  uniform ? &uniform_material : nullptr);
    }
  }
}

#else

bool dry_contact_simd_available() noexcept {
  return false;
}

void accumulate_dry_hertz_pairs_simd(const DryContactArrays&, std::size_t, std::size_t) noexcept {
  std::abort();  // never called: dry_contact_simd_available() is false off x86-64
}

#endif

}  // namespace pendular
