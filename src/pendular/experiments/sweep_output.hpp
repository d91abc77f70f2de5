#pragma once
// The table of a sweep, sweep.csv: '#' comment lines recording the command, the timing and each
// case's effective configuration, then a header row and one row per collision.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "pendular/experiments/sweep.hpp"

namespace pendular {

/// The header row of sweep.csv (without the newline).
inline constexpr std::string_view sweep_csv_header =
    "case,model,viscosity,film_thickness1,film_thickness2,speed,stokes,restitution,outcome,"
    "rebound_time,steps";

/// How a sweep was run, for the comment lines.
struct SweepRecord {
  std::string command;         ///< the command line that produced it
  double elapsed_seconds = 0;  ///< wall-clock time of the runs
  unsigned threads = 1;
};

/// The CSV text. Missing values (NaN) are written as "nan".
std::string sweep_csv(const std::vector<SweepPoint>& points, const std::vector<SweepCase>& cases,
                      const SweepRecord& record);

/// Reads a sweep.csv (comment lines skipped, header checked); throws InputError naming
/// file:line on malformed input.
std::vector<SweepPoint> read_sweep_csv(const std::filesystem::path& file);
/// The same for a table already read from `file`.
std::vector<SweepPoint> parse_sweep_csv(const std::string& text, const std::filesystem::path& file);

}  // namespace pendular
