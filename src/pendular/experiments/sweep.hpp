#pragma once
// The e–St sweep (the paper's Fig. 4): many head-on collisions, one per (case × model × point),
// run in parallel on all cores. A point is either an impact speed or a target Stokes number that
// is turned into the speed giving it.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pendular/experiments/collision.hpp"
#include "pendular/io/config.hpp"

namespace pendular {

/// One set-up of the sweep: a validated configuration and the name it is tabulated and plotted
/// under (normally Config::case_name()).
struct SweepCase {
  std::string name;
  Config config;
};

/// One collision of the sweep, as tabulated in sweep.csv. Quantities that do not exist for a run
/// are NaN.
struct SweepPoint {
  std::string case_name;
  std::string model;             ///< the pair model that ran (model.name)
  double viscosity = 0.0;        ///< Pa s, liquid.viscosity of the run's config
  double film_thickness1 = 0.0;  ///< m, sphere 1 (derived from liquid_content where given)
  double film_thickness2 = 0.0;  ///< m, sphere 2
  double speed = 0.0;            ///< m/s, impact speed of sphere 1
  /// St = m_eff u0 / (6 pi mu r_eff^2) as the run reports it (wet models), else the target St of
  /// a --stokes point; NaN for a dry run at a given speed.
  double stokes = 0.0;
  double restitution = 0.0;  ///< e = (v2f - v1f) / v1i
  CollisionOutcome outcome = CollisionOutcome::undecided;
  /// s from film touch to the reversal of the approach (CollisionResult::rebound_time); NaN if
  /// the approach never reversed.
  double rebound_time = 0.0;
  std::uint64_t steps = 0;
};

/// The Stokes axis of a sweep, `MIN:MAX:N`: N values from MIN to MAX inclusive, spaced evenly in
/// log(St) (the paper's axis spans 0.2–12, so equal ratios give every decade the same density).
struct StokesRange {
  double min = 0.0;
  double max = 0.0;
  std::size_t count = 0;
};

/// Parses "MIN:MAX:N" (0 < MIN <= MAX, N >= 1 an integer, N = 1 only with MIN = MAX);
/// throws InputError with a message naming `--stokes` and the expected form.
StokesRange parse_stokes_range(std::string_view text);

/// The N log-spaced Stokes numbers of the range; the first is MIN and the last MAX exactly.
std::vector<double> stokes_values(const StokesRange& range);

/// What each case × model is run at: a list of impact speeds, a list of target Stokes numbers, or
/// (both empty) the case's own sphere1.speed. Giving both is an InputError.
struct SweepPoints {
  std::vector<double> speeds;  ///< m/s
  std::vector<double> stokes;  ///< target St; needs liquid.viscosity > 0
};

/// Effective mass m1 m2 / (m1 + m2) (kg) and radius r1 r2 / (r1 + r2) (m) of a config's spheres.
double effective_mass(const Config& config);
double effective_radius(const Config& config);

/// The impact speed u0 = St 6 pi mu r_eff^2 / m_eff that gives Stokes number `stokes`, with mu =
/// liquid.viscosity (read through Config::real, so a build without that key throws
/// std::logic_error; sweep_jobs checks for the key first and reports an InputError instead).
double speed_for_stokes(const Config& config, double stokes);

/// One prepared collision of a sweep.
struct SweepJob {
  std::string case_name;
  CollisionSpec spec;
  double viscosity = 0.0;               ///< Pa s; NaN without liquid.viscosity
  std::optional<double> target_stokes;  ///< the St this job's speed was chosen for (--stokes)
  /// 16 hex digits identifying the job's effective configuration and pendular's version: what
  /// a resumed sweep matches finished points by.
  std::string fingerprint;
  /// The model as the sweep names it (sweep.csv's `model`): the --models entry, else the case's
  /// own model.name.
  std::string model;
};

/// Builds every (case × model × point) job, in that nesting order (cases outermost). An empty
/// model list runs each case's own model; otherwise each model name is applied with
/// `model.name=<m>`. Every job is validated here (keys, ranges, time step), so bad input fails
/// before anything runs; errors are InputErrors naming the case, model and point.
/// With `allow_unsafe_time_step` (--force) a too-large run.time_step is accepted.
std::vector<SweepJob> sweep_jobs(const std::vector<SweepCase>& cases,
                                 const std::vector<std::string>& models, const SweepPoints& points,
                                 bool allow_unsafe_time_step = false);

/// Called after each finished job with (jobs done, jobs in total); calls are serialized but come
/// from the worker threads.
using SweepProgress = std::function<void(std::size_t done, std::size_t total)>;

/// Runs one job and tabulates it (the serial reference of run_sweep).
SweepPoint run_sweep_job(const SweepJob& job);

/// The row of sweep.csv for a job's collision result (what run_sweep_job tabulates).
SweepPoint sweep_point(const SweepJob& job, const CollisionResult& result);

/// Runs all jobs on `threads` threads (0: std::thread::hardware_concurrency()), each thread taking
/// the next job from an atomic counter, slowest impacts first (they take the most steps); results
/// are stored by job index, so the output order is that of `jobs` whatever the scheduling. The
/// first failure stops the sweep and is rethrown (InputError or RuntimeFailure, its message
/// prefixed with the job it came from).
std::vector<SweepPoint> run_sweep(const std::vector<SweepJob>& jobs, unsigned threads = 0,
                                  const SweepProgress& progress = {});

class SweepJournal;

class ProcessGroup;

/// How a resumable sweep runs: threads, progress, where finished points are recorded and found
/// again, and a flag that, once set (e.g. by SIGINT), stops workers from starting new jobs.
struct SweepRunOptions {
  unsigned threads = 0;  ///< per process
  SweepProgress progress;
  const SweepJournal* journal = nullptr;
  const std::atomic<bool>* cancel = nullptr;
  /// The processes that share the jobs (nullptr: this one alone). Each runs its share on its
  /// own threads; the root's journal says what is left, and the root's result holds every
  /// point (the others' results hold no points).
  const ProcessGroup* group = nullptr;
};

/// What a resumable sweep produced: one entry per job, empty where the job did not run.
struct SweepRunResult {
  std::vector<std::optional<SweepPoint>> points;
  std::size_t resumed = 0;   ///< jobs taken from the journal
  std::size_t repeated = 0;  ///< jobs equal to an earlier job of the list, computed once
  bool interrupted = false;  ///< `cancel` stopped it before every job ran
};

/// run_sweep with a journal (each finished point recorded as it finishes; recorded points
/// skipped) and cancellation. Failures are rethrown as in run_sweep.
SweepRunResult run_sweep_resumable(const std::vector<SweepJob>& jobs,
                                   const SweepRunOptions& options);

/// A viscous liquid and a film on a sphere: the case has a Stokes number, and a sweep given it
/// without models or points runs the paper's grid.
bool is_wet_case(const Config& config);

/// The cases `pendular sweep` runs when given no CONFIG: the paper's two oils.
std::vector<SweepCase> default_sweep_cases();
/// The models it runs without --models (the built-in cases, or wet cases): the paper's four.
std::vector<std::string> default_sweep_models();
/// The points it runs without --stokes or --speeds (the built-in cases, or wet cases): the
/// paper's Fig. 4 axis, 40 Stokes numbers from 0.2 to 12.
SweepPoints default_sweep_points();

}  // namespace pendular
