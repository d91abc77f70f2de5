#pragma once
// How the many-particle pair list lays out its pairs (neighbor/verlet_list.hpp builds it): the
// pairs grouped by their lower slot, slot i's being [first_pair[i], first_pair[i + 1]), each with
// one word holding its higher slot and the index of its periodic image shift. The list, the pair
// loop, the vectorised kernels and the checkpoints all walk the pairs through these definitions.
#include <algorithm>
#include <cstddef>
#include <cstdint>

namespace pendular {

/// A pair's higher slot and the index of its periodic image shift share one word: the slot in
/// the low 27 bits, the shift (one of 27) above them, 1 B per pair less than a byte of its own.
inline constexpr unsigned pair_slot_bits = 27;
inline constexpr std::uint32_t pair_slot_mask = (1U << pair_slot_bits) - 1U;
/// The most particles a list holds (134 217 728: ~60 GB at this engine's memory per particle).
inline constexpr std::size_t max_list_particles = std::size_t{pair_slot_mask} + 1;

/// The lower slot of pair k, where slot i's pairs are [first_pair[i], first_pair[i + 1]) for the
/// `particles` slots: a search, for a single pair.
[[nodiscard]] inline std::uint32_t lower_slot_of_pair(const std::uint32_t* first_pair,
                                                      std::size_t particles,
                                                      std::size_t k) noexcept {
  const std::uint32_t* after = std::upper_bound(first_pair, first_pair + particles + 1, k);
  return static_cast<std::uint32_t>(after - first_pair - 1);
}

/// The lower slot of pair k from `lower`, that of an earlier pair: the cursor of the loops over
/// the pairs. The next slot's pairs begin every few pairs in no pattern: one step without a
/// branch, then a loop only over slots without pairs of their own (rare). A plain loop was
/// mispredicted every few pairs.
[[nodiscard]] inline std::uint32_t advance_lower_slot(const std::uint32_t* first_pair,
                                                      std::uint32_t lower, std::size_t k) noexcept {
  lower += first_pair[lower + 1] <= k ? 1U : 0U;
  while (first_pair[lower + 1] <= k) ++lower;
  return lower;
}

}  // namespace pendular
