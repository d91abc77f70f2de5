#include "pendular/integrate/verlet_passes_simd.hpp"

#include <cstdlib>

#include "pendular/core/instruction_set.hpp"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace pendular {

bool verlet_passes_simd_available() noexcept {
  return dry_contact_simd() == DryContactSimd::avx512;
}

#if defined(__x86_64__)

// As the dry kernel: AVX-512F without contraction into fused multiply-adds (-ffp-contract=off
// for the whole library), so each lane rounds as the scalar pass.
#define PENDULAR_PASS_INLINE __attribute__((target("avx512f"), always_inline)) inline

// GCC 12's AVX-512 intrinsics start from _mm512_undefined_pd(), which -Wmaybe-uninitialized and
// -Wuninitialized take for an uninitialised read (a false positive in the compiler's own header).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif

namespace {

using V = __m512d;

/// Eight particles' Vec3s: components 0-7, 8-15 and 16-23 of x0 y0 z0 x1 y1 z1 ...
struct Triplets {
  V part[3];
};

PENDULAR_PASS_INLINE Triplets load(const Vec3* p) {
  const auto* d = reinterpret_cast<const double*>(p);
  return {{_mm512_loadu_pd(d), _mm512_loadu_pd(d + 8), _mm512_loadu_pd(d + 16)}};
}
PENDULAR_PASS_INLINE void store(Vec3* p, const Triplets& t) {
  auto* d = reinterpret_cast<double*>(p);
  _mm512_storeu_pd(d, t.part[0]);
  _mm512_storeu_pd(d + 8, t.part[1]);
  _mm512_storeu_pd(d + 16, t.part[2]);
}
PENDULAR_PASS_INLINE Triplets add(const Triplets& a, const Triplets& b) {
  return {{_mm512_add_pd(a.part[0], b.part[0]), _mm512_add_pd(a.part[1], b.part[1]),
           _mm512_add_pd(a.part[2], b.part[2])}};
}
PENDULAR_PASS_INLINE Triplets sub(const Triplets& a, const Triplets& b) {
  return {{_mm512_sub_pd(a.part[0], b.part[0]), _mm512_sub_pd(a.part[1], b.part[1]),
           _mm512_sub_pd(a.part[2], b.part[2])}};
}
PENDULAR_PASS_INLINE Triplets mul(const Triplets& a, const Triplets& b) {
  return {{_mm512_mul_pd(a.part[0], b.part[0]), _mm512_mul_pd(a.part[1], b.part[1]),
           _mm512_mul_pd(a.part[2], b.part[2])}};
}
/// Each particle's scalar s[l] in its three components.
PENDULAR_PASS_INLINE Triplets spread(V s) {
  return {{_mm512_permutexvar_pd(_mm512_set_epi64(2, 2, 1, 1, 1, 0, 0, 0), s),
           _mm512_permutexvar_pd(_mm512_set_epi64(5, 4, 4, 4, 3, 3, 3, 2), s),
           _mm512_permutexvar_pd(_mm512_set_epi64(7, 7, 7, 6, 6, 6, 5, 5), s)}};
}
/// One Vec3 in every particle's components.
PENDULAR_PASS_INLINE Triplets repeat(const Vec3& v) {
  return {{_mm512_set_pd(v.y, v.x, v.z, v.y, v.x, v.z, v.y, v.x),
           _mm512_set_pd(v.x, v.z, v.y, v.x, v.z, v.y, v.x, v.z),
           _mm512_set_pd(v.z, v.y, v.x, v.z, v.y, v.x, v.z, v.y)}};
}
/// The eight particles' x, y or z (component c): lanes from the three parts.
PENDULAR_PASS_INLINE V component(const Triplets& t, int c) {
  // Component c of particle l is element 3 l + c; the first permute takes those in parts 0 and
  // 1 (indices 0-15), the second the rest from part 2 (indices 8-15 there).
  const __m512i from_first_two[3] = {_mm512_set_epi64(0, 0, 15, 12, 9, 6, 3, 0),
                                     _mm512_set_epi64(0, 0, 0, 13, 10, 7, 4, 1),
                                     _mm512_set_epi64(0, 0, 0, 14, 11, 8, 5, 2)};
  const __m512i with_last[3] = {_mm512_set_epi64(13, 10, 5, 4, 3, 2, 1, 0),
                                _mm512_set_epi64(14, 11, 8, 4, 3, 2, 1, 0),
                                _mm512_set_epi64(15, 12, 9, 4, 3, 2, 1, 0)};
  const V first_two = _mm512_permutex2var_pd(t.part[0], from_first_two[c], t.part[1]);
  return _mm512_permutex2var_pd(first_two, with_last[c], t.part[2]);
}

/// h / m and h / I of the block's particles, spread to their components.
struct KickFactors {
  Triplets kick, spin_kick;
};

PENDULAR_PASS_INLINE KickFactors kick_factors(const VerletPassArrays& a, std::size_t first) {
  const double h = 0.5 * a.time_step;
  // 1/m as ParticleStore::inverse_mass (a correctly rounded division, the same bits).
  const V inverse_mass = _mm512_div_pd(_mm512_set1_pd(1.0), _mm512_loadu_pd(a.mass + first));
  const V radius = _mm512_loadu_pd(a.radius + first);
  // I^-1 = 2.5 m^-1 / (r r) as ParticleStore::inverse_inertia.
  const V inverse_inertia = _mm512_div_pd(_mm512_mul_pd(_mm512_set1_pd(2.5), inverse_mass),
                                          _mm512_mul_pd(radius, radius));
  return {spread(_mm512_mul_pd(_mm512_set1_pd(h), inverse_mass)),
          spread(_mm512_mul_pd(_mm512_set1_pd(h), inverse_inertia))};
}

}  // namespace

__attribute__((target("avx512f"))) bool open_step_block(const VerletPassArrays& a,
                                                        std::size_t first) noexcept {
  const auto [kick, spin_kick] = kick_factors(a, first);
  const Triplets force = load(a.force + first);
  const Triplets torque = load(a.torque + first);
  const Triplets velocity = add(load(a.velocity + first), mul(force, kick));
  const Triplets spin = add(load(a.angular_velocity + first), mul(torque, spin_kick));
  const V dt = _mm512_set1_pd(a.time_step);
  const Triplets position = add(load(a.position + first), mul(velocity, Triplets{{dt, dt, dt}}));
  store(a.velocity + first, velocity);
  store(a.angular_velocity + first, spin);
  store(a.position + first, position);

  // VerletList::moved_too_far: (x - origin) - x_build in double, its squared length against
  // (skin/2)^2.
  const auto* at_build = reinterpret_cast<const float*>(a.position_at_build + first);
  const Triplets built{{_mm512_cvtps_pd(_mm256_loadu_ps(at_build)),
                        _mm512_cvtps_pd(_mm256_loadu_ps(at_build + 8)),
                        _mm512_cvtps_pd(_mm256_loadu_ps(at_build + 16))}};
  const Triplets moved = sub(sub(position, repeat(a.build_origin)), built);
  const Triplets squares = mul(moved, moved);
  const V squared = _mm512_add_pd(_mm512_add_pd(component(squares, 0), component(squares, 1)),
                                  component(squares, 2));
  const __mmask8 too_far =
      _mm512_cmp_pd_mask(squared, _mm512_set1_pd(0.25 * a.skin * a.skin), _CMP_GT_OQ);

  // start_force_evaluation: the velocity estimates, then the force restarts from gravity.
  store(a.velocity_estimate + first, add(velocity, mul(force, kick)));
  store(a.angular_velocity_estimate + first, add(spin, mul(torque, spin_kick)));
  store(a.force + first, mul(repeat(a.gravity), spread(_mm512_loadu_pd(a.mass + first))));
  const V zero = _mm512_setzero_pd();
  store(a.torque + first, Triplets{{zero, zero, zero}});
  return too_far != 0;
}

__attribute__((target("avx512f"))) void close_step_block(const VerletPassArrays& a,
                                                         std::size_t first) noexcept {
  const auto [kick, spin_kick] = kick_factors(a, first);
  store(a.velocity + first, add(load(a.velocity + first), mul(load(a.force + first), kick)));
  store(a.angular_velocity + first,
        add(load(a.angular_velocity + first), mul(load(a.torque + first), spin_kick)));
}

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

#else

bool open_step_block(const VerletPassArrays&, std::size_t) noexcept {
  std::abort();  // never called: verlet_passes_simd_available() is false off x86-64
}

void close_step_block(const VerletPassArrays&, std::size_t) noexcept {
  std::abort();
}

#endif

}  // namespace pendular
