#include "pendular/experiments/sweep_journal.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <string_view>

#include "pendular/core/atomic_file.hpp"
#include "pendular/core/checksum.hpp"
#include "pendular/core/error.hpp"
#include "pendular/core/input_file.hpp"
#include "pendular/experiments/sweep_output.hpp"

namespace pendular {

namespace {
std::string fingerprint_line(const SweepJob& job) {
  return fmt::format("# fingerprint {}", job.fingerprint);
}

constexpr std::string_view checksum_prefix = "# xxh3 ";
/// A point file is a few hundred bytes; anything far larger is not one.
constexpr std::uintmax_t max_point_file_bytes = 1U << 20;

/// The last line of a point file: the XXH3-64 of every byte before it.
std::string checksum_line(std::string_view body) {
  return fmt::format("{}{}\n", checksum_prefix, xxh3_hex(body));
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
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) return std::nullopt;
  // A point is kept only whole and unchanged: its fingerprint first, its checksum last. Anything
  // else (a damaged, edited, foreign or oversized file, a FIFO or device in its place) runs the
  // point again.
  try {
    const std::string text = read_input_file(file, "the sweep point", max_point_file_bytes);
    const std::string head = fingerprint_line(job) + "\n";
    const std::size_t tail = text.rfind(checksum_prefix);
    if (text.rfind(head, 0) != 0 || tail == std::string::npos ||
        text.substr(tail) != checksum_line(std::string_view{text}.substr(0, tail))) {
      return std::nullopt;
    }
    const std::vector<SweepPoint> points = parse_sweep_csv(text.substr(0, tail), file);
    if (points.size() != 1 || points[0].case_name != job.case_name) return std::nullopt;
    return points[0];
  } catch (const InputError&) {
    return std::nullopt;
  }
}

void SweepJournal::record(const SweepJob& job, const SweepPoint& point) const {
  const std::string table = sweep_csv({point}, {}, {"(one point of a sweep)", 0.0, 1});
  const std::string body = fingerprint_line(job) + "\n" + table;
  write_file_atomically(path_of(job), body + checksum_line(body));
}

}  // namespace pendular
