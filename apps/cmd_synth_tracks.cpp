// `pendular synth-tracks`: track files of simulated collisions, as a high-speed camera and a PTV
// tool would record them (frame rate, position noise), for testing the analysis and for the
// worked example of docs/workflow.md.
#include <fmt/format.h>

#include <charconv>
#include <filesystem>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "pendular/core/atomic_file.hpp"
#include "pendular/core/error.hpp"
#include "pendular/experiments/sweep.hpp"
#include "pendular/experiments/track_synthesis.hpp"
#include "pendular/reports/track_writer.hpp"

namespace pendular::cli {

namespace {

namespace fs = std::filesystem;

struct SynthArgs {
  std::optional<std::string> config;
  std::vector<std::string> overrides;
  std::string stokes;
  std::string out = "out/tracks";
  double fps = 5000.0;
  double noise_mm = 0.1;
  std::uint64_t seed = 1;
  double before_ms = 20.0;
  double after_ms = 30.0;
  TrackFileUnits units;
};

std::vector<double> parse_stokes_list(const std::string& text) {
  if (text.find(':') != std::string::npos) return stokes_values(parse_stokes_range(text));
  std::vector<double> out;
  std::string_view rest = text;
  while (!rest.empty()) {
    const auto comma = rest.find(',');
    const std::string_view f = rest.substr(0, comma);
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
    if (f.empty() || ec != std::errc{} || ptr != f.data() + f.size() || !(v > 0.0) ||
        !std::isfinite(v)) {
      throw InputError(
          fmt::format("--stokes {}: error: '{}' is not a positive number; give a "
                      "list (2.7,3.1) or MIN:MAX:N",
                      text, f));
    }
    out.push_back(v);
    rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
  }
  return out;
}

int run_synth(const SynthArgs& a) {
  const Config base = load_config(a.config, a.overrides);
  TrackSynthesisOptions o;
  o.fps = a.fps;
  o.noise = a.noise_mm * 1e-3;
  o.before = a.before_ms * 1e-3;
  o.after = a.after_ms * 1e-3;
  std::vector<Config> configs;
  std::vector<double> targets;
  if (a.stokes.empty()) {
    configs.push_back(base);
  } else {
    if (!(base.real("liquid.viscosity") > 0.0))
      throw InputError("--stokes: error: needs liquid.viscosity > 0");
    for (const double st : parse_stokes_list(a.stokes)) {
      Config c = base;
      c.apply_override(fmt::format("sphere1.speed={:.17g}", speed_for_stokes(base, st)));
      c.validate();
      configs.push_back(std::move(c));
      targets.push_back(st);
    }
  }
  const fs::path dir{a.out};
  create_output_directory(dir);
  std::cout << fmt::format(
      "pendular synth-tracks — {} record{} of case '{}', model {}: {} fps, noise {} mm\n",
      configs.size(), configs.size() == 1 ? "" : "s", base.case_name(), base.text("model.name"),
      a.fps, a.noise_mm);
  std::cout << fmt::format("  {:<32} {:>8} {:>9} {:>12} {:>7}\n", "file", "St", "e (true)",
                           "outcome", "frames");
  for (std::size_t i = 0; i < configs.size(); ++i) {
    o.seed = a.seed + i;
    const CollisionSpec spec = collision_spec_from(configs[i]);
    const SyntheticTracks s = synthesize_tracks(spec, o);
    const double st = s.truth.stokes.value_or(targets.empty() ? 0.0 : targets[i]);
    const fs::path file =
        dir / (configs.size() == 1 && targets.empty()
                   ? fs::path{"track.csv"}
                   : fs::path{fmt::format("track-{:02}-st{:.2f}.csv", i + 1, st)});
    write_file_atomically(file, synthetic_tracks_csv(s, o, configs[i], a.units));
    std::cout << fmt::format("  {:<32} {:>8.4g} {:>9.4f} {:>12} {:>7}\n", file.string(), st,
                             s.truth.restitution, to_string(s.truth.outcome), s.tracks.t.size());
  }
  return 0;
}

}  // namespace

Command add_synth_tracks(CLI::App& app) {
  auto args = std::make_shared<SynthArgs>();
  CLI::App* sub = app.add_subcommand(
      "synth-tracks",
      "track files of simulated collisions, sampled like a high-speed camera with position "
      "noise (for `pendular analyze`)");
  sub->add_option("config", args->config, "TOML case file (default: the built-in case)");
  sub->add_option("--set", args->overrides, "override a config key (repeatable)")
      ->allow_extra_args(false);
  sub->add_option("--stokes", args->stokes,
                  "Stokes numbers: a list 2.7,3.1 or MIN:MAX:N (log-spaced); default: the "
                  "config's sphere1.speed");
  sub->add_option("--out", args->out, "output folder (track.csv, or track-NN-stST.csv per St)")
      ->capture_default_str();
  sub->add_option("--fps", args->fps, "frames per second")->capture_default_str();
  sub->add_option("--noise", args->noise_mm, "standard deviation of the position noise (mm)")
      ->capture_default_str();
  sub->add_option("--seed", args->seed, "random seed of the first record (then +1 each)")
      ->capture_default_str();
  sub->add_option("--before", args->before_ms, "ms of free flight recorded before the run starts")
      ->capture_default_str();
  sub->add_option("--after", args->after_ms, "ms recorded after the run ends")
      ->capture_default_str();
  sub->add_option("--time-unit", args->units.time_unit, "s or ms")->capture_default_str();
  sub->add_option("--length-unit", args->units.length_unit, "m, mm or px")->capture_default_str();
  sub->add_option("--px-per-mm", args->units.px_per_mm, "pixels per mm, for px")
      ->capture_default_str();
  return [args] { return run_synth(*args); };
}

}  // namespace pendular::cli
