#pragma once
// Reading track files: the per-frame export of a particle-tracking (PTV) tool, one row per frame
// with a time column and one position column per sphere (along the line of centres). Column
// names and units are configurable; units may also be written in the header ("t [ms]",
// "x1 (mm)"). Every problem is an InputError naming file, row and column.
#include <filesystem>
#include <string>

#include "pendular/experiments/track_analysis.hpp"

namespace pendular {

struct TrackFormat {
  std::string time_column = "t";
  std::string x1_column = "x1";  ///< sphere 1, the striker
  std::string x2_column = "x2";  ///< sphere 2, the target
  /// "s", "ms" or "frame" (frame numbers, with `fps`); empty: the header's unit, else "s".
  std::string time_unit;
  /// "m", "mm" or "px" (with `px_per_mm`); empty: the header's unit, else "m".
  std::string length_unit;
  double px_per_mm = 0.0;  ///< pixels per millimetre, for "px"
  double fps = 0.0;        ///< frames per second, for "frame"
  char delimiter = 0;      ///< 0: the most frequent of ',', ';', tab in the header
};

/// The valid unit names, for messages and --help.
inline constexpr std::string_view time_units = "s, ms, frame";
inline constexpr std::string_view length_units = "m, mm, px";

/// Reads a track file into SI units. Errors (InputError): unreadable file, no header, a missing
/// column, a row with a wrong number of cells, an empty or non-numeric cell, time not strictly
/// increasing, an unknown unit, px without px_per_mm, frame without fps, a header unit that
/// contradicts the given one.
Tracks read_tracks(const std::filesystem::path& file, const TrackFormat& format = {});

/// The same from text in memory (`name` is what messages call it).
Tracks parse_tracks(std::string_view text, const std::string& name, const TrackFormat& format = {});

}  // namespace pendular
