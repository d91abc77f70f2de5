#pragma once
// The scalar lane set: one pair per "vector", so that a law written once over lanes (V, M, V3
// and the operations below, as force/simd/lane_ops_*.inc give them for AVX2 and AVX-512) also
// is the scalar path's law. Every operation is the plain C++ one: a law compiled for this set is
// the law as it would be written by hand, operation for operation, and a vector set repeating
// the same operations gives the same bits.
//
// A law's header includes its lane source (a .inc without an include guard, as each lane set
// includes it once) inside namespace pendular::scalar_lanes, with PENDULAR_LANES_INLINE defined
// as PENDULAR_SCALAR_LANES_INLINE.
#include <cmath>
#include <cstddef>

#include "pendular/core/vec3.hpp"

namespace pendular::scalar_lanes {

constexpr std::size_t lanes = 1;
using V = double;
using M = bool;
using V3 = Vec3;

[[gnu::always_inline]] inline V broadcast(double a) noexcept {
  return a;
}
[[gnu::always_inline]] inline V zeros() noexcept {
  return 0.0;
}
[[gnu::always_inline]] inline V add(V a, V b) noexcept {
  return a + b;
}
[[gnu::always_inline]] inline V sub(V a, V b) noexcept {
  return a - b;
}
[[gnu::always_inline]] inline V mul(V a, V b) noexcept {
  return a * b;
}
[[gnu::always_inline]] inline V div(V a, V b) noexcept {
  return a / b;
}
[[gnu::always_inline]] inline V root(V a) noexcept {
  return std::sqrt(a);
}
[[gnu::always_inline]] inline V negate(V a) noexcept {
  return -a;
}
[[gnu::always_inline]] inline V magnitude(V a) noexcept {
  return std::abs(a);
}
[[gnu::always_inline]] inline M less(V a, V b) noexcept {
  return a < b;
}
[[gnu::always_inline]] inline M greater(V a, V b) noexcept {
  return a > b;
}
[[gnu::always_inline]] inline M at_least(V a, V b) noexcept {
  return a >= b;
}
[[gnu::always_inline]] inline M at_most(V a, V b) noexcept {
  return a <= b;
}
[[gnu::always_inline]] inline M differs(V a, V b) noexcept {
  return a != b;
}
[[gnu::always_inline]] inline M both_true(M a, M b) noexcept {
  return a && b;
}
[[gnu::always_inline]] inline M either(M a, M b) noexcept {
  return a || b;
}
[[gnu::always_inline]] inline int lane_bits(M a) noexcept {
  return a ? 1 : 0;
}
[[gnu::always_inline]] inline M mask_of(int bits) noexcept {
  return (bits & 1) != 0;
}
/// a where the mask is true, else +0.
[[gnu::always_inline]] inline V both(M mask, V a) noexcept {
  return mask ? a : 0.0;
}
[[gnu::always_inline]] inline V pick(M mask, V when_false, V when_true) noexcept {
  return mask ? when_true : when_false;
}
/// f(argument) in the lanes of `bits`, `current` in the others: how a law calls a scalar
/// function (libm's) that has no lane version.
template <class F>
[[gnu::always_inline]] inline V with_each_lane(int bits, V current, V argument, F f) noexcept {
  return (bits & 1) != 0 ? f(argument) : current;
}

// Vec3 is the three-component lane type; dot and cross are Vec3's own.
[[gnu::always_inline]] inline V3 add(const V3& a, const V3& b) noexcept {
  return a + b;
}
[[gnu::always_inline]] inline V3 sub(const V3& a, const V3& b) noexcept {
  return a - b;
}
[[gnu::always_inline]] inline V3 scale(const V3& a, V s) noexcept {
  return a * s;
}
[[gnu::always_inline]] inline V3 pick(M mask, const V3& when_false, const V3& when_true) noexcept {
  return mask ? when_true : when_false;
}
[[gnu::always_inline]] inline V3 both(M mask, const V3& a) noexcept {
  return mask ? a : V3{};
}

}  // namespace pendular::scalar_lanes

/// What a lane source's functions carry in the scalar set (the vector sets add their target).
#define PENDULAR_SCALAR_LANES_INLINE [[gnu::always_inline]] inline
