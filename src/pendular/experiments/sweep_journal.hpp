#pragma once
// Sweeps survive interruption: every finished point is written at once, atomically, as its own
// small file DIR/points/<fingerprint>.csv (a one-row sweep table). Re-running the same sweep
// finds the points whose fingerprint (the job's effective configuration, pendular's version and
// the build of the executable) matches and skips them; a changed key or a rebuilt program gives a
// new fingerprint, so stale points are never reused. Each file ends in the XXH3-64 of its
// contents: a damaged point is computed again, never read.
#include <filesystem>
#include <optional>
#include <string>

#include "pendular/experiments/sweep.hpp"

namespace pendular {

class SweepJournal {
 public:
  /// Uses (and creates) `directory`; throws RuntimeFailure if it cannot.
  explicit SweepJournal(std::filesystem::path directory);

  /// The recorded result of `job`, if an intact one exists.
  [[nodiscard]] std::optional<SweepPoint> find(const SweepJob& job) const;
  /// Records a finished point (write-then-rename).
  void record(const SweepJob& job, const SweepPoint& point) const;

  [[nodiscard]] const std::filesystem::path& directory() const noexcept { return directory_; }

 private:
  [[nodiscard]] std::filesystem::path path_of(const SweepJob& job) const;
  std::filesystem::path directory_;
};

}  // namespace pendular
