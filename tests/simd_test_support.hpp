#pragma once
// What the vector-kernel tests share: byte-for-byte comparison of arrays and the instruction set
// the processor gives the kernels.
#include <cstring>
#include <vector>

#include "pendular/force/dry_contact_simd.hpp"

namespace pendular::testing {

/// The same bytes (not merely equal values: -0 and +0, NaN payloads differ).
template <class T>
bool same_bytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

/// The instruction set the processor gives the kernels (none under PENDULAR_SIMD=0); leaves the
/// limit at its default.
inline DryContactSimd processor_simd() {
  set_dry_contact_simd_limit(DryContactSimd::avx512);
  return dry_contact_simd();
}

}  // namespace pendular::testing
