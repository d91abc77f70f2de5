#pragma once
// Writing track files as a PTV tool exports them (`pendular synth-tracks`): one row per frame,
// `frame,t [ms],x1 [mm],x2 [mm]` (units configurable), after `#` lines that record what was
// simulated (the truth the analysis should recover) and the effective configuration.
#include <string>

#include "pendular/experiments/track_synthesis.hpp"

namespace pendular {

class Config;

struct TrackFileUnits {
  std::string time_unit = "ms";    ///< "s" or "ms"
  std::string length_unit = "mm";  ///< "m", "mm" or "px"
  double px_per_mm = 10.0;         ///< for "px"
};

/// The CSV text; throws InputError for an unknown unit.
std::string synthetic_tracks_csv(const SyntheticTracks& tracks,
                                 const TrackSynthesisOptions& options, const Config& config,
                                 const TrackFileUnits& units = {});

}  // namespace pendular
