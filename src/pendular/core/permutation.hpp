#pragma once
// Reordering an array by a permutation without a second copy of it: a neighbour-list rebuild
// reorders every particle field, and a copy per field had been the rebuild's transient memory
// (24 B per particle for a Vec3 field, at the moment the rest of the rebuild holds its most).
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace pendular {

/// Reorders `field` so that new slot k holds old slot order[k] (order is a permutation of
/// 0 .. field.size() - 1), in place along the permutation's cycles. `visited` is scratch, resized
/// to field.size() flags (an eighth of a byte per element).
template <class T>
void permute_in_place(std::vector<T>& field, const std::vector<std::uint32_t>& order,
                      std::vector<bool>& visited) {
  const std::size_t n = field.size();
  visited.assign(n, false);
  for (std::size_t start = 0; start < n; ++start) {
    if (visited[start]) continue;
    // Walk the cycle start -> order[start] -> ...: each slot takes its source's value before
    // that source is overwritten; the last takes the saved first.
    T first = std::move(field[start]);
    std::size_t k = start;
    while (true) {
      visited[k] = true;
      const std::size_t from = order[k];
      if (from == start) {
        field[k] = std::move(first);
        break;
      }
      field[k] = std::move(field[from]);
      k = from;
    }
  }
}

}  // namespace pendular
