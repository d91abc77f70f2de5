// Track analysis: the synthetic round trip (a pendular collision filmed at 5000 fps with 0.1 mm
// noise must give back e within 2 sigma in >= 90% of 50 seeded trials), invariances (axis
// direction, units, relabelling), window overrides, every malformed-file error with its
// FILE:ROW:COL, and the `analyze` / `synth-tracks` commands.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "pendular/core/error.hpp"
#include "pendular/experiments/sweep.hpp"
#include "pendular/experiments/track_analysis.hpp"
#include "pendular/experiments/track_synthesis.hpp"
#include "pendular/reports/analysis_output.hpp"
#include "pendular/reports/plot.hpp"
#include "pendular/reports/track_reader.hpp"
#include "pendular/reports/track_writer.hpp"
#include "test_support.hpp"

namespace pendular {
namespace {

using testing::run_pendular;
using testing::TempFile;

const std::string example =
    std::string{PENDULAR_SOURCE_DIR} + "/examples/stokes-cradle-ss-3000cp.toml";

Config case_at(double stokes, const std::string& model = "davis-pgt") {
  Config c = Config::load(example);
  c.apply_override("model.name=" + model);
  c.apply_override(fmt::format("sphere1.speed={:.17g}", speed_for_stokes(c, stokes)));
  c.validate();
  return c;
}

PairProperties pair_of(const Config& c) {
  return {effective_mass(c), effective_radius(c), c.real("liquid.viscosity")};
}

using testing::slurp;

/// The message of the InputError `f` throws (fails the test if it throws none).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError thrown";
  return {};
}

// --- the round trip ---------------------------------------------------------------------------

TEST(TrackRoundTrip, RecoversEWithinTwoSigmaInAtLeast90PercentOf50Trials) {
  // Davis PGT (the paper's best model, P_GT = 5 MPa), SS 316 spheres, 3000 cP / 0.20 mm: two
  // agglomerates and three rebounds of increasing e, ten seeds each; each trial has its own
  // noise and camera phase.
  const std::vector<double> stokes = {1.5, 2.0, 2.7, 3.1, 4.5};
  std::vector<CollisionSpec> specs;
  std::vector<PairProperties> pairs;
  for (const double st : stokes) {
    const Config c = case_at(st);
    specs.push_back(collision_spec_from(c));
    pairs.push_back(pair_of(c));
  }
  int e_within = 0;
  int st_within = 0;
  int outcome_right = 0;
  constexpr int trials = 50;
  for (int trial = 0; trial < trials; ++trial) {
    const std::size_t k = static_cast<std::size_t>(trial) % stokes.size();
    TrackSynthesisOptions o;  // 5000 fps, 0.1 mm
    o.seed = 1000 + static_cast<std::uint64_t>(trial);
    const SyntheticTracks s = synthesize_tracks(specs[k], o);
    AnalysisOptions ao;
    ao.pair = pairs[k];
    const TrackAnalysis a = analyze_tracks(s.tracks, ao);
    ASSERT_GT(a.restitution.error, 0.0);
    if (std::abs(a.restitution.value - s.truth.restitution) <= 2.0 * a.restitution.error)
      ++e_within;
    ASSERT_TRUE(a.stokes && s.truth.stokes);
    if (std::abs(a.stokes->value - *s.truth.stokes) <= 2.0 * a.stokes->error) ++st_within;
    if (a.outcome == s.truth.outcome) ++outcome_right;
  }
  std::cout << fmt::format(
      "[ round trip ] e within 2 sigma: {}/{}; St within 2 sigma: {}/{}; outcome right: {}/{}\n",
      e_within, trials, st_within, trials, outcome_right, trials);
  RecordProperty("e_within_2_sigma", e_within);
  RecordProperty("stokes_within_2_sigma", st_within);
  EXPECT_GE(e_within, 45);
  EXPECT_GE(st_within, 45);
  EXPECT_GE(outcome_right, 45);
}

TEST(TrackRoundTrip, NoiseFreeTracksGiveTheSimulatedValues) {
  const Config c = case_at(3.1);
  TrackSynthesisOptions o;
  o.noise = 0.0;
  const SyntheticTracks s = synthesize_tracks(collision_spec_from(c), o);
  AnalysisOptions ao;
  ao.pair = pair_of(c);
  const TrackAnalysis a = analyze_tracks(s.tracks, ao);
  EXPECT_NEAR(a.restitution.value, s.truth.restitution, 1e-6);
  EXPECT_NEAR(a.stokes->value, *s.truth.stokes, 1e-6);
  EXPECT_NEAR(a.v1_initial.value, s.truth.v1_initial, 1e-9);
  EXPECT_NEAR(a.v1_final.value, s.truth.v1_final, 1e-7);
  EXPECT_NEAR(a.v2_final.value, s.truth.v2_final, 1e-7);
  EXPECT_NEAR(a.v2_initial.value, 0.0, 1e-9);
  EXPECT_EQ(a.outcome, CollisionOutcome::rebound);
  EXPECT_TRUE(a.warnings.empty());
  // The collision lies between the film touch and 3 ms after it.
  EXPECT_GT(a.collision_time, s.film_touch_time);
  EXPECT_LT(a.collision_time, s.film_touch_time + 3e-3);
}

TEST(TrackRoundTrip, AgglomerateIsRecognised) {
  const Config c = case_at(1.3);
  TrackSynthesisOptions o;
  o.seed = 7;
  const SyntheticTracks s = synthesize_tracks(collision_spec_from(c), o);
  ASSERT_EQ(s.truth.outcome, CollisionOutcome::agglomerate);
  const TrackAnalysis a = analyze_tracks(s.tracks);
  EXPECT_EQ(a.outcome, CollisionOutcome::agglomerate);
  EXPECT_LT(std::abs(a.restitution.value), 3.0 * a.restitution.error);
  EXPECT_FALSE(a.stokes.has_value());  // no pair properties given
}

TEST(TrackRoundTrip, GaussianNumbersArePortableAndNormal) {
  PortableRandom a(42);
  PortableRandom b(42);
  double sum = 0.0;
  double sum2 = 0.0;
  constexpr int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double x = a.gaussian();
    EXPECT_EQ(x, b.gaussian());
    sum += x;
    sum2 += x * x;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.03);
  EXPECT_NEAR(sum2 / n, 1.0, 0.03);
}

// --- invariances ------------------------------------------------------------------------------

SyntheticTracks noisy_rebound(std::uint64_t seed = 3) {
  TrackSynthesisOptions o;
  o.seed = seed;
  return synthesize_tracks(collision_spec_from(case_at(2.7)), o);
}

TEST(TrackAnalysis, AxisDirectionDoesNotMatter) {
  const SyntheticTracks s = noisy_rebound();
  Tracks flipped = s.tracks;
  for (double& x : flipped.x1) x = -x;
  for (double& x : flipped.x2) x = -x;
  const TrackAnalysis a = analyze_tracks(s.tracks);
  const TrackAnalysis b = analyze_tracks(flipped);
  EXPECT_EQ(a.direction, 1.0);
  EXPECT_EQ(b.direction, -1.0);
  EXPECT_NEAR(a.restitution.value, b.restitution.value, 1e-12);
  EXPECT_NEAR(a.restitution.error, b.restitution.error, 1e-12);
  EXPECT_NEAR(a.v1_initial.value, b.v1_initial.value, 1e-12);
}

TEST(TrackAnalysis, SwappedSpheresGiveTheSameEAndAWarning) {
  const SyntheticTracks s = noisy_rebound();
  Tracks swapped = s.tracks;
  std::swap(swapped.x1, swapped.x2);
  const TrackAnalysis a = analyze_tracks(s.tracks);
  const TrackAnalysis b = analyze_tracks(swapped);
  EXPECT_NEAR(a.restitution.value, b.restitution.value, 1e-9);
  ASSERT_FALSE(b.warnings.empty());
  EXPECT_NE(b.warnings.front().find("sphere 2 moves before the collision"), std::string::npos);
}

TEST(TrackAnalysis, FileUnitsRoundTripThroughTheWriterAndReader) {
  const Config c = case_at(2.7);
  TrackSynthesisOptions o;
  o.seed = 11;
  const SyntheticTracks s = synthesize_tracks(collision_spec_from(c), o);
  const TrackAnalysis reference = analyze_tracks(s.tracks);
  for (const TrackFileUnits& units :
       {TrackFileUnits{"ms", "mm", 10.0}, TrackFileUnits{"s", "m", 10.0},
        TrackFileUnits{"ms", "px", 9.87}}) {
    const std::string text = synthetic_tracks_csv(s, o, c, units);
    TrackFormat f;
    f.px_per_mm = units.px_per_mm;
    const Tracks tr = parse_tracks(text, "synthetic.csv", f);
    EXPECT_EQ(tr.time_unit, units.time_unit);
    EXPECT_EQ(tr.length_unit, units.length_unit);
    ASSERT_EQ(tr.t.size(), s.tracks.t.size());
    const TrackAnalysis a = analyze_tracks(tr);
    EXPECT_NEAR(a.restitution.value, reference.restitution.value, 1e-4) << units.length_unit;
    EXPECT_NEAR(a.v1_initial.value, reference.v1_initial.value, 1e-5) << units.length_unit;
  }
}

TEST(TrackAnalysis, FrameNumbersWithFpsAndOtherDelimiters) {
  std::string text =
      "\xEF\xBB\xBF# a PTV export\n\"Frame\";\"Point 1.X [mm]\";\"Point 2.X [mm]\"\n";
  const SyntheticTracks s = noisy_rebound();
  for (std::size_t k = 0; k < s.tracks.t.size(); ++k) {
    text += fmt::format("{};{:.6f};{:.6f}\n", k, s.tracks.x1[k] * 1e3, s.tracks.x2[k] * 1e3);
  }
  TrackFormat f;
  f.time_column = "frame";
  f.x1_column = "Point 1.X";
  f.x2_column = "Point 2.X";
  f.time_unit = "frame";
  f.fps = 5000.0;
  const Tracks tr = parse_tracks(text, "ptv.csv", f);
  EXPECT_EQ(tr.length_unit, "mm");
  EXPECT_NEAR(tr.t[10], 10 / 5000.0, 1e-15);
  const TrackAnalysis a = analyze_tracks(tr);
  const TrackAnalysis b = analyze_tracks(s.tracks);
  EXPECT_NEAR(a.restitution.value, b.restitution.value, 1e-5);
  EXPECT_EQ(tr.comments.front(), "a PTV export");
}

TEST(TrackAnalysis, GivenWindowsAndCollisionTime) {
  const SyntheticTracks s = noisy_rebound();
  const TrackAnalysis automatic = analyze_tracks(s.tracks);
  AnalysisOptions o;
  const double tc = automatic.collision_time;
  o.pre_window = std::pair{0.0, tc - 3e-3};
  o.post_window = std::pair{tc + 4e-3, s.tracks.t.back()};
  const TrackAnalysis given = analyze_tracks(s.tracks, o);
  EXPECT_TRUE(given.pre_window_given);
  EXPECT_TRUE(given.post_window_given);
  EXPECT_NEAR(given.pre1.t_end, tc - 3e-3, 2e-4);
  EXPECT_NEAR(given.restitution.value, automatic.restitution.value, 2.0 * given.restitution.error);

  AnalysisOptions across;
  across.pre_window = std::pair{0.0, tc + 1e-3};
  EXPECT_NE(error_of([&] {
              (void)analyze_tracks(s.tracks, across);
            }).find("the pre-collision window 0.00 ms to"),
            std::string::npos);
  AnalysisOptions tiny;
  tiny.post_window = std::pair{tc + 2e-3, tc + 2.5e-3};
  EXPECT_NE(error_of([&] { (void)analyze_tracks(s.tracks, tiny); }).find("it needs at least 5"),
            std::string::npos);
  AnalysisOptions at;
  at.collision_time = tc + 1e-4;
  const TrackAnalysis fixed = analyze_tracks(s.tracks, at);
  EXPECT_TRUE(fixed.collision_given);
  EXPECT_DOUBLE_EQ(fixed.collision_time, tc + 1e-4);
}

// --- malformed files: clear errors naming file, row and column ---------------------------------

std::string read_error(const std::string& text, const TrackFormat& f = {}) {
  return error_of([&] { (void)parse_tracks(text, "bad.csv", f); });
}

TEST(TrackFileErrors, MissingColumnNamesTheHeaderLine) {
  EXPECT_EQ(read_error("# c\nt,x1\n0,1\n"),
            "bad.csv:2: error: no column 'x2' (the header, ',' separated, has: t, x1); name the "
            "columns with --time-column, --x1-column and --x2-column");
}

TEST(TrackFileErrors, NonNumericCellNamesRowAndColumn) {
  EXPECT_EQ(read_error("t,x1,x2\n0,0.001,0.03\n0.001,abc,0.03\n"),
            "bad.csv:3:7: error: column 'x1': 'abc' is not a number");
  EXPECT_EQ(read_error("t,x1,x2\n0,0.001,\n"),
            "bad.csv:2:9: error: column 'x2': the cell is empty");
  EXPECT_EQ(read_error("t,x1,x2\n0,nan,1\n"),
            "bad.csv:2:3: error: column 'x1': 'nan' is not a finite number");
  EXPECT_NE(read_error("t;x1;x2\n0;0,5;1\n").find("(a decimal comma? write 0.5, not 0,5)"),
            std::string::npos);
}

TEST(TrackFileErrors, NonMonotonicTime) {
  EXPECT_EQ(read_error("t,x1,x2\n0,1,2\n0.002,1,2\n0.001,1,2\n"),
            "bad.csv:4:1: error: column 't': time 0.001 does not increase (the previous frame, "
            "line 3, is at 0.002); frames must be in time order, each once");
  EXPECT_NE(read_error("t,x1,x2\n0,1,2\n0,1,2\n")
                .find("bad.csv:3:1: error: column 't': time 0 "
                      "does not increase"),
            std::string::npos);
}

TEST(TrackFileErrors, RowsOfTheWrongLengthAndEmptyFiles) {
  EXPECT_EQ(read_error("t,x1,x2\n0,1\n"),
            "bad.csv:2: error: 2 cells, but the header (line 1) has 3 columns (',' separated)");
  EXPECT_EQ(read_error(""),
            "bad.csv: error: the file is empty (expected a header line and data "
            "rows)");
  EXPECT_EQ(read_error("t,x1,x2\n"), "bad.csv: error: no frames after the header (line 1)");
  EXPECT_EQ(read_error("t,x1,x1\n0,1,2\n"),
            "bad.csv:1:6: error: column 'x1' appears twice (also at column 3)");
}

TEST(TrackFileErrors, Units) {
  EXPECT_EQ(read_error("t [min],x1,x2\n0,1,2\n"),
            "bad.csv:1:1: error: column 't [min]': unknown unit 'min'; valid: s, ms, frame (or "
            "give --time-unit)");
  EXPECT_NE(read_error("t,x1 [px],x2 [px]\n0,1,2\n")
                .find("bad.csv:1:3: error: the positions are "
                      "in pixels: give the scale with "
                      "--px-per-mm"),
            std::string::npos);
  TrackFormat f;
  f.length_unit = "px";
  f.px_per_mm = 10;
  EXPECT_EQ(read_error("t,x1 [mm],x2 [mm]\n0,1,2\n", f),
            "bad.csv:1:3: error: column 'x1 [mm]' is in mm but --length-unit says px");
  TrackFormat frames;
  frames.time_unit = "frame";
  EXPECT_NE(read_error("t,x1,x2\n0,1,2\n", frames).find("give the frame rate with --fps"),
            std::string::npos);
  TrackFormat bogus;
  bogus.time_unit = "hours";
  EXPECT_EQ(read_error("t,x1,x2\n0,1,2\n", bogus),
            "--time-unit hours: error: unknown unit 'hours'; valid: s, ms, frame");
}

TEST(TrackFileErrors, MissingFile) {
  EXPECT_EQ(error_of([] { (void)read_tracks("/no/such/tracks.csv"); }),
            "/no/such/tracks.csv: error: cannot read the file: no such file");
}

TEST(TrackAnalysisErrors, TooFewFrames) {
  const std::string text = "t,x1,x2\n0,0,0.03\n0.001,0.0001,0.03\n0.002,0.0002,0.03\n";
  const Tracks tr = parse_tracks(text, "few.csv");
  EXPECT_EQ(error_of([&] { (void)analyze_tracks(tr); }),
            "few.csv: error: only 3 frames; a record needs at least 20 (free flight before and "
            "after the collision)");
}

TEST(TrackAnalysisErrors, NoVisibleCollision) {
  // Two spheres in parallel flight, and a striker that never reaches the target.
  PortableRandom random(5);
  for (const double v2 : {0.1, 0.0}) {
    Tracks tr;
    tr.source = "flight.csv";
    for (int k = 0; k < 200; ++k) {
      const double t = k * 2e-4;
      tr.t.push_back(t);
      tr.x1.push_back(0.01 + 0.1 * t + 1e-4 * random.gaussian());
      tr.x2.push_back(0.05 + v2 * t + 1e-4 * random.gaussian());
    }
    const std::string e = error_of([&] { (void)analyze_tracks(tr); });
    EXPECT_TRUE(e.starts_with("flight.csv: error: no visible collision")) << e;
  }
}

TEST(TrackAnalysisErrors, SpheresStillApproachingAfterTheKink) {
  // The striker slows from 0.2 to 0.15 m/s and the target starts at 0.05 m/s: a kink, but they
  // still close in on each other, so it is no collision that e could describe.
  PortableRandom random(9);
  Tracks tr;
  tr.source = "kink.csv";
  for (int k = 0; k < 200; ++k) {
    const double t = k * 2e-4;
    const double after = std::max(0.0, t - 0.02);
    tr.t.push_back(t);
    tr.x1.push_back(0.2 * t - 0.05 * after + 1e-4 * random.gaussian());
    tr.x2.push_back(0.05 + 0.05 * after + 1e-4 * random.gaussian());
  }
  const std::string e = error_of([&] { (void)analyze_tracks(tr); });
  EXPECT_TRUE(
      e.starts_with("kink.csv: error: the spheres still approach each other after the "
                    "collision found at"))
      << e;
}

TEST(TrackAnalysisErrors, CollisionAtTheEdgeOfTheRecord) {
  const SyntheticTracks s = noisy_rebound();
  const TrackAnalysis full = analyze_tracks(s.tracks);
  Tracks cut = s.tracks;
  const auto keep =
      static_cast<std::size_t>(std::lower_bound(cut.t.begin(), cut.t.end(), full.collision_time) -
                               cut.t.begin()) +
      3;
  cut.t.resize(keep);
  cut.x1.resize(keep);
  cut.x2.resize(keep);
  cut.source = "cut.csv";
  const std::string e = error_of([&] { (void)analyze_tracks(cut); });
  EXPECT_TRUE(e.starts_with("cut.csv: error:")) << e;
  EXPECT_TRUE(e.find("end of the record") != std::string::npos ||
              e.find("no visible collision") != std::string::npos ||
              e.find("post-collision window") != std::string::npos)
      << e;
}

// --- the commands -------------------------------------------------------------------------------

TEST(AnalyzeCommand, SynthTracksThenAnalyzeOneFileAndAFolder) {
  TempFile dir("unused", "");
  const auto tracks = dir.dir() / "tracks";
  auto r = run_pendular(
      fmt::format("synth-tracks {} --stokes 1.4,3.1 --out {}", example, tracks.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto first = tracks / "track-01-st1.40.csv";
  const auto second = tracks / "track-02-st3.10.csv";
  ASSERT_TRUE(std::filesystem::exists(first)) << r.output;
  ASSERT_TRUE(std::filesystem::exists(second)) << r.output;
  EXPECT_NE(slurp(second).find("frame,t [ms],x1 [mm],x2 [mm]\n"), std::string::npos);
  EXPECT_NE(slurp(second).find("# truth: model davis-pgt, St 3.1"), std::string::npos);

  r = run_pendular(fmt::format("analyze {} --config {} --json", second.string(), example));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  for (const char* key : {"v1_initial", "v1_initial_error", "v1_final", "v1_final_error",
                          "v2_final", "v2_final_error", "restitution", "restitution_error",
                          "stokes", "stokes_error", "outcome", "collision_time", "noise"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["outcome"], "rebound");
  EXPECT_NEAR(j["stokes"].get<double>(), 3.1, 4.0 * j["stokes_error"].get<double>());

  r = run_pendular(fmt::format("analyze {} --config {}", first.string(), example));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("outcome         agglomerate"), std::string::npos) << r.output;

  // A folder, with one broken file beside the good ones: reported, the rest still tabulated.
  std::ofstream(tracks / "broken.csv") << "t,x1,x2\n0,1,oops\n";
  const auto table = dir.dir() / "out" / "measurements.csv";
  r = run_pendular(fmt::format("analyze {} --config {} --table {} --no-plot", tracks.string(),
                               example, table.string()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("broken.csv:2:5: error: column 'x2': 'oops' is not a number"),
            std::string::npos)
      << r.output;
  const std::string csv = slurp(table);
  EXPECT_NE(csv.find(std::string{measurements_csv_header} + "\n"), std::string::npos);
  EXPECT_NE(csv.find("track-01-st1.40.csv"), std::string::npos);
  EXPECT_NE(csv.find("track-02-st3.10.csv"), std::string::npos);
  EXPECT_EQ(csv.find("broken.csv"), std::string::npos);
  const std::vector<Measurement> m = read_measurements(table);
  ASSERT_EQ(m.size(), 2U);
  EXPECT_NEAR(m[1].stokes, 3.1, 0.2);
  EXPECT_GT(m[1].stokes_error, 0.0);
}

TEST(AnalyzeCommand, ShippedExampleTracksAnalyseToTheirTruth) {
  // examples/tracks: 12 records of `pendular synth-tracks` (davis-pgt, P_GT = 5 MPa); each file
  // states the simulated e in its "# truth:" line.
  const std::filesystem::path dir = std::filesystem::path{PENDULAR_SOURCE_DIR} / "examples/tracks";
  std::size_t files = 0;
  std::size_t within = 0;
  const Config c = Config::load(example);
  AnalysisOptions o;
  o.pair = pair_of(c);
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".csv") continue;
    ++files;
    const Tracks tr = read_tracks(entry.path());
    const TrackAnalysis a = analyze_tracks(tr, o);
    double truth = -1.0;
    for (const std::string& line : tr.comments) {
      const auto at = line.find(", e ");
      if (line.starts_with("truth:") && at != std::string::npos)
        truth = std::stod(line.substr(at + 4));
    }
    ASSERT_GE(truth, 0.0) << entry.path();
    if (std::abs(a.restitution.value - truth) <= 2.0 * a.restitution.error) ++within;
  }
  EXPECT_EQ(files, 12U);
  EXPECT_GE(within, 11U);
}

TEST(AnalyzeCommand, PlotsOneRecordAndTheBatch) {
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot not installed";
  TempFile dir("unused", "");
  const auto tracks = dir.dir() / "tracks";
  auto r =
      run_pendular(fmt::format("synth-tracks {} --stokes 2.7 --out {}", example, tracks.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto png = dir.dir() / "fig" / "tracks.png";
  r = run_pendular(
      fmt::format("analyze {} --plot {}", (tracks / "track-01-st2.70.csv").string(), png.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(slurp(png).starts_with("\x89PNG"));
  EXPECT_TRUE(std::filesystem::exists(dir.dir() / "fig" / "tracks.svg"));
  const auto table = dir.dir() / "batch" / "measurements.csv";
  r = run_pendular(fmt::format("analyze {} --table {}", tracks.string(), table.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(slurp(dir.dir() / "batch" / "e_st.png").starts_with("\x89PNG"));
}

TEST(AnalyzeCommand, BadInputExitsWithCode2) {
  auto r = run_pendular("analyze /no/such/file.csv");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("/no/such/file.csv: error: cannot read the file: no such file"),
            std::string::npos)
      << r.output;
  TempFile empty_dir("unused", "");
  std::filesystem::remove(empty_dir.path());
  r = run_pendular("analyze " + empty_dir.dir().string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("no .csv track files"), std::string::npos) << r.output;
  TempFile f("t.csv", "t,x1,x2\n0,1,2\n");
  r = run_pendular("analyze " + f.path().string() + " --pre 5");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--pre 5: error: expected BEGIN:END"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace pendular
