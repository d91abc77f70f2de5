#include "pendular/reports/track_writer.hpp"

#include <fmt/format.h>

#include <sstream>

#include "pendular/core/error.hpp"
#include "pendular/io/config.hpp"
#include "pendular/version.hpp"

namespace pendular {

std::string synthetic_tracks_csv(const SyntheticTracks& s, const TrackSynthesisOptions& o,
                                 const Config& config, const TrackFileUnits& units) {
  double time_scale = 0.0;
  int time_digits = 0;
  if (units.time_unit == "s") {
    time_scale = 1.0;
    time_digits = 8;
  } else if (units.time_unit == "ms") {
    time_scale = 1e3;
    time_digits = 5;
  } else {
    throw InputError(
        fmt::format("--time-unit {}: error: unknown unit; valid: s, ms", units.time_unit));
  }
  double length_scale = 0.0;
  int length_digits = 0;
  if (units.length_unit == "m") {
    length_scale = 1.0;
    length_digits = 9;
  } else if (units.length_unit == "mm") {
    length_scale = 1e3;
    length_digits = 6;
  } else if (units.length_unit == "px") {
    if (!(units.px_per_mm > 0.0))
      throw InputError("--px-per-mm: error: the scale must be positive");
    length_scale = 1e3 * units.px_per_mm;
    length_digits = 4;
  } else {
    throw InputError(
        fmt::format("--length-unit {}: error: unknown unit; valid: m, mm, px", units.length_unit));
  }
  const CollisionResult& r = s.truth;
  std::string out = fmt::format(
      "# pendular {} synth-tracks: synthetic tracks of a simulated collision, as a PTV tool "
      "would export them\n",
      version);
  out += fmt::format(
      "# truth: model {}, St {}, e {:.6f}, outcome {}, v1i {:.6f} m/s, v1f {:.6f} m/s, v2f "
      "{:.6f} m/s\n",
      config.text("model.name"), r.stokes ? fmt::format("{:.6f}", *r.stokes) : "n/a", r.restitution,
      to_string(r.outcome), r.v1_initial, r.v1_final, r.v2_final);
  out += fmt::format(
      "# camera: {} fps, Gaussian position noise {} mm (seed {}); the films touch at t = {:.6f} "
      "ms\n",
      o.fps, o.noise * 1e3, o.seed, s.film_touch_time * 1e3);
  if (units.length_unit == "px") out += fmt::format("# scale: {} px per mm\n", units.px_per_mm);
  std::istringstream cfg{config.to_toml()};
  for (std::string line; std::getline(cfg, line);) out += line.empty() ? "#\n" : "# " + line + "\n";
  out += fmt::format("frame,t [{}],x1 [{}],x2 [{}]\n", units.time_unit, units.length_unit,
                     units.length_unit);
  const Tracks& tr = s.tracks;
  for (std::size_t k = 0; k < tr.t.size(); ++k) {
    out +=
        fmt::format("{},{:.{}f},{:.{}f},{:.{}f}\n", k, tr.t[k] * time_scale, time_digits,
                    tr.x1[k] * length_scale, length_digits, tr.x2[k] * length_scale, length_digits);
  }
  return out;
}

}  // namespace pendular
