#pragma once
// Candidate pairs by brute force: every i < j. Adequate for the few-body experiments; the cell
// list of the many-particle engine offers the same `update` / `pairs` interface.
#include <cstddef>
#include <vector>

#include "pendular/core/particle_store.hpp"

namespace pendular {

struct CandidatePair {
  std::size_t i;
  std::size_t j;
};

class AllPairsSearch {
 public:
  /// Refreshes the candidate list; `cutoff_gap` is unused (all pairs are candidates).
  void update(const ParticleStore& particles, double /*cutoff_gap*/) {
    if (particles.size() == built_for_) return;
    pairs_.clear();
    for (std::size_t i = 0; i < particles.size(); ++i)
      for (std::size_t j = i + 1; j < particles.size(); ++j) pairs_.push_back({i, j});
    built_for_ = particles.size();
  }
  [[nodiscard]] const std::vector<CandidatePair>& pairs() const noexcept { return pairs_; }

 private:
  std::vector<CandidatePair> pairs_;
  std::size_t built_for_ = 0;
};

}  // namespace pendular
