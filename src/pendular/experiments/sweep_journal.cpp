#include "pendular/experiments/sweep_journal.hpp"

#include <fmt/format.h>

#include <fstream>
#include <sstream>

#include "pendular/core/atomic_file.hpp"
#include "pendular/core/error.hpp"
#include "pendular/experiments/sweep_output.hpp"

namespace pendular {

namespace {
std::string fingerprint_line(const SweepJob& job) {
  return fmt::format("# fingerprint {}", job.fingerprint);
}
}  // namespace

SweepJournal::SweepJournal(std::filesystem::path directory) : directory_(std::move(directory)) {
  create_output_directory(directory_);
}

std::filesystem::path SweepJournal::path_of(const SweepJob& job) const {
  return directory_ / (job.fingerprint + ".csv");
}

std::optional<SweepPoint> SweepJournal::find(const SweepJob& job) const {
  const std::filesystem::path file = path_of(job);
  std::ifstream in(file);
  if (!in) return std::nullopt;
  std::string first;
  std::getline(in, first);
  if (first != fingerprint_line(job)) return std::nullopt;
  try {
    const std::vector<SweepPoint> points = read_sweep_csv(file);
    if (points.size() != 1 || points[0].case_name != job.case_name) return std::nullopt;
    return points[0];
  } catch (const InputError&) {
    return std::nullopt;  // damaged (it cannot be half-written, but may be edited): run again
  }
}

void SweepJournal::record(const SweepJob& job, const SweepPoint& point) const {
  const std::string table = sweep_csv({point}, {}, {"(one point of a sweep)", 0.0, 1});
  write_file_atomically(path_of(job), fingerprint_line(job) + "\n" + table);
}

}  // namespace pendular
