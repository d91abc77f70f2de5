// permute_in_place reorders a field along the permutation's cycles without a second copy (the
// rebuild's transient memory); it must give what the copying reorder gave, for every shape of
// permutation.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

#include "pendular/core/permutation.hpp"
#include "pendular/core/vec3.hpp"

namespace pendular {
namespace {

std::vector<Vec3> copied(const std::vector<Vec3>& field, const std::vector<std::uint32_t>& order) {
  std::vector<Vec3> sorted(field.size());
  for (std::size_t k = 0; k < order.size(); ++k) sorted[k] = field[order[k]];
  return sorted;
}

TEST(PermuteInPlace, GivesTheCopyingReorderForEveryShapeOfPermutation) {
  std::mt19937_64 rng(11);
  std::vector<bool> visited;
  for (const std::size_t n :
       {std::size_t{0}, std::size_t{1}, std::size_t{2}, std::size_t{7}, std::size_t{1000}}) {
    std::vector<Vec3> field(n);
    for (std::size_t k = 0; k < n; ++k) {
      const auto x = static_cast<double>(k);
      field[k] = {x, -2.0 * x, 0.5 + x};
    }
    std::vector<std::uint32_t> identity(n);
    std::iota(identity.begin(), identity.end(), 0U);
    std::vector<std::uint32_t> random_order = identity;
    std::shuffle(random_order.begin(), random_order.end(), rng);
    std::vector<std::uint32_t> one_cycle(n);  // k takes k + 1: a single cycle through all
    for (std::size_t k = 0; k < n; ++k) one_cycle[k] = static_cast<std::uint32_t>((k + 1) % n);
    std::vector<std::uint32_t> swaps = identity;  // many cycles of two
    for (std::size_t k = 0; k + 1 < n; k += 2) std::swap(swaps[k], swaps[k + 1]);
    for (const auto& order : {identity, random_order, one_cycle, swaps}) {
      std::vector<Vec3> in_place = field;
      permute_in_place(in_place, order, visited);
      EXPECT_EQ(in_place, copied(field, order)) << n;
    }
  }
}

}  // namespace
}  // namespace pendular
