#pragma once
// Reports of the track analysis (`pendular analyze`): the summary of one record, its JSON, the
// table of a batch (measurements.csv, which `pendular fit` reads), and reading such a table back
// as measured (St, e, sigma_e) points.
#include <nlohmann/json_fwd.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "pendular/experiments/model_fit.hpp"
#include "pendular/experiments/track_analysis.hpp"

namespace pendular {

/// The header row of measurements.csv (without the newline).
inline constexpr std::string_view measurements_csv_header =
    "file,stokes,stokes_error,restitution,restitution_error,outcome,v1_initial,v1_initial_error,"
    "v2_initial,v2_initial_error,v1_final,v1_final_error,v2_final,v2_final_error,collision_time,"
    "noise";

/// Human-readable summary of one analysis (velocities in m/s, times in ms, noise in mm).
std::string analysis_summary(const TrackAnalysis& a);

/// The analysis as a JSON object (SI units; `*_error` = standard error; stokes null without a
/// config's viscosity).
nlohmann::json analysis_json(const TrackAnalysis& a);

/// One row per analysis; `#` lines record the command and the material/liquid of the St.
std::string measurements_csv(const std::vector<TrackAnalysis>& analyses, const std::string& command,
                             const std::string& provenance);

/// Reads measured points from a CSV with a header: columns `stokes` (or `St`), `restitution` (or
/// `e`) and `restitution_error` (or `sigma_e`, `e_error`); optionally `stokes_error` (or
/// `sigma_St`; empty or nan = none); a `file` column, if present, labels the points. Throws
/// InputError naming file, row and column for a missing column, a non-numeric cell, St <= 0 or
/// sigma_e <= 0.
std::vector<Measurement> read_measurements(const std::filesystem::path& file);

}  // namespace pendular
