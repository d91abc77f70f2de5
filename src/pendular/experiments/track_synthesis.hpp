#pragma once
// Synthetic track files: what a high-speed camera and a PTV tool would record of a simulated
// collision. A pendular collision is run, both sphere centres are sampled at the camera's frame
// rate (with a random phase between the frames and the film touch), free flight is extended
// before the start and after the end of the run, and Gaussian position noise is added. The
// analysis (track_analysis.hpp) is tested against these (the round trip), and
// `pendular synth-tracks` writes them for the worked example.
#include <cstdint>
#include <random>

#include "pendular/experiments/collision.hpp"
#include "pendular/experiments/track_analysis.hpp"

namespace pendular {

struct TrackSynthesisOptions {
  double fps = 5000.0;   ///< frames per second (the paper's camera)
  double noise = 1e-4;   ///< m, standard deviation of the position noise (0.1 mm ~ 1 px)
  double before = 0.02;  ///< s of free flight recorded before the run starts (before any force)
  double after = 0.03;   ///< s recorded after the run ended (free flight at the final velocities)
  std::uint64_t seed = 1;
};

struct SyntheticTracks {
  Tracks tracks;               ///< SI, t = 0 at the first frame
  CollisionResult truth;       ///< the simulated collision
  double film_touch_time = 0;  ///< s on the tracks' time axis
};

/// Runs the collision of `spec` and records it as a camera would. Throws InputError for
/// non-positive fps or negative noise/durations (and whatever run_collision throws).
SyntheticTracks synthesize_tracks(const CollisionSpec& spec, const TrackSynthesisOptions& options);

/// Gaussian and uniform numbers that are the same on every platform and standard library
/// (Box-Muller on std::mt19937_64, whose output the standard fixes).
class PortableRandom {
 public:
  explicit PortableRandom(std::uint64_t seed) : engine_(seed) {}
  /// Uniform in [0, 1).
  double uniform();
  /// Standard normal.
  double gaussian();

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace pendular
