#include "pendular/experiments/track_synthesis.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "pendular/core/constants.hpp"
#include "pendular/core/error.hpp"

namespace pendular {

double PortableRandom::uniform() {
  return static_cast<double>(engine_() >> 11) * 0x1.0p-53;
}

double PortableRandom::gaussian() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u = 0.0;
  do {
    u = uniform();
  } while (u <= 0.0);
  const double v = uniform();
  const double radius = std::sqrt(-2.0 * std::log(u));
  spare_ = radius * std::sin(2.0 * pi * v);
  has_spare_ = true;
  return radius * std::cos(2.0 * pi * v);
}

SyntheticTracks synthesize_tracks(const CollisionSpec& spec, const TrackSynthesisOptions& o) {
  // The fastest high-speed cameras record about 1e7 frames per second.
  constexpr double max_fps = 1e7;
  if (!(o.fps > 0.0) || !(o.fps <= max_fps)) {
    throw InputError(fmt::format("--fps: error: {} is not a frame rate in (0, {:g}] per second",
                                 o.fps, max_fps));
  }
  // A camera's position noise is a fraction of the field of view, well below a metre.
  constexpr double max_noise = 1.0;  // m
  if (!(o.noise >= 0.0) || !(o.noise <= max_noise)) {
    throw InputError(fmt::format("--noise: error: {:g} mm is not a noise level in [0, {:g}] mm",
                                 o.noise * 1e3, max_noise * 1e3));
  }
  if (!(o.before >= 0.0) || !(o.after >= 0.0) || !std::isfinite(o.before) ||
      !std::isfinite(o.after))
    throw InputError("error: the recorded durations before and after must be finite and >= 0");

  SyntheticTracks out;
  std::vector<TrajectorySample> samples;
  out.truth = run_collision(spec, &samples);
  const CollisionResult& r = out.truth;

  if (samples.empty()) throw RuntimeFailure("synth-tracks: the collision produced no trajectory");
  // The path, in time since the films touched, starting from the initial state (no force acts
  // during the first step: the run starts outside the model's range).
  TrajectorySample start;
  start.time = -r.film_touch_time;
  start.v1 = spec.impact_speed;
  start.v2 = 0.0;
  start.x1 = samples.front().x1 - start.v1 * (samples.front().time - start.time);
  start.x2 = samples.front().x2;
  samples.insert(samples.begin(), start);
  const TrajectorySample& last = samples.back();
  const auto position = [&](double tau, bool first_sphere) {
    const auto x = [&](const TrajectorySample& s) { return first_sphere ? s.x1 : s.x2; };
    if (tau <= start.time)
      return x(start) + (first_sphere ? start.v1 : start.v2) * (tau - start.time);
    if (tau >= last.time) {
      return x(last) + (first_sphere ? r.v1_final : r.v2_final) * (tau - last.time);
    }
    const auto it =
        std::upper_bound(samples.begin(), samples.end(), tau,
                         [](double v, const TrajectorySample& s) { return v < s.time; });
    const TrajectorySample& b = *it;
    const TrajectorySample& a = *(it - 1);
    const double w = b.time > a.time ? (tau - a.time) / (b.time - a.time) : 1.0;
    return x(a) + w * (x(b) - x(a));
  };

  PortableRandom random(o.seed);
  const double frame = 1.0 / o.fps;
  // The camera's frames do not line up with the film touch: a random phase within one frame.
  // `before` is free flight ahead of the run's start, which lies just outside the model's force
  // range (for washino the bridge reaches millimetres beyond the films).
  out.film_touch_time = o.before + r.film_touch_time + random.uniform() * frame;
  const double end = out.film_touch_time + std::max(0.0, last.time) + o.after;
  // A frame is about 60 bytes of text and 24 in memory: 1e7 frames, 0.6 GB per record file.
  constexpr double max_frames = 1e7;
  const double frame_count = std::ceil(end * o.fps) + 1.0;
  if (!(frame_count <= max_frames)) {
    throw InputError(fmt::format(
        "--fps {:g}: error: a record of {:.3g} s would hold {:.3g} frames (about {:.2g} GB of "
        "text); at most {:g} frames per record: lower --fps, --before or --after",
        o.fps, end, frame_count, frame_count * 60e-9, max_frames));
  }
  const auto frames = static_cast<std::size_t>(frame_count);
  Tracks& tr = out.tracks;
  tr.source = "<synthetic>";
  tr.t.reserve(frames);
  tr.x1.reserve(frames);
  tr.x2.reserve(frames);
  // Positions as an image would give them: sphere 1 starts 20 mm from the origin.
  const double offset = 0.02 - position(-out.film_touch_time, true);
  for (std::size_t k = 0; k < frames; ++k) {
    const double t = static_cast<double>(k) * frame;
    const double tau = t - out.film_touch_time;
    tr.t.push_back(t);
    tr.x1.push_back(offset + position(tau, true) + o.noise * random.gaussian());
    tr.x2.push_back(offset + position(tau, false) + o.noise * random.gaussian());
  }
  return out;
}

}  // namespace pendular
