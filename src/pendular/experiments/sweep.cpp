#include "pendular/experiments/sweep.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <charconv>
#include <cmath>
#include <exception>
#include <filesystem>
#include <limits>
#include <mutex>
#include <optional>
#include <thread>
#include <tuple>
#include <unordered_map>
#include <utility>

#include "pendular/core/constants.hpp"
#include "pendular/core/error.hpp"
#include "pendular/core/real_from_chars.hpp"
#include "pendular/experiments/sweep_distribution.hpp"
#include "pendular/experiments/sweep_journal.hpp"
#include "pendular/liquid/parts/registry.hpp"
#include "pendular/version.hpp"

namespace pendular {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr std::string_view viscosity_key = "liquid.viscosity";
constexpr std::string_view model_key = "model.name";

[[noreturn]] void bad_range(std::string_view text, std::string_view why) {
  throw InputError(fmt::format(
      "--stokes {}: error: {}; expected MIN:MAX:N, e.g. --stokes 0.2:12:16 (N log-spaced Stokes "
      "numbers from MIN to MAX, 0 < MIN <= MAX)",
      text, why));
}

double parse_real(std::string_view whole, std::string_view field, std::string_view what) {
  double v = 0.0;
  const char* end = field.data() + field.size();
  const auto [ptr, ec] = real_from_chars(field.data(), end, v);
  if (field.empty() || ec != std::errc{} || ptr != end)
    bad_range(whole, fmt::format("{} '{}' is not a number", what, field));
  if (!std::isfinite(v) || v <= 0.0)
    bad_range(whole, fmt::format("{} {} is not a positive finite number", what, field));
  return v;
}

/// The overrides that run a --models entry: a preset's name sets model.name; a composition
/// "LUBRICATION+REBOUND+BRIDGE_VOLUME+CAPILLARY+TANGENTIAL" (the name results give it) sets every
/// slot, from the dry preset, so that nothing of the case's own model remains.
std::vector<std::string> model_assignments(const std::string& model) {
  if (model.empty()) return {};
  if (model.find('+') == std::string::npos) return {fmt::format("{}={}", model_key, model)};
  constexpr std::array<std::string_view, 5> slots = {slot_key::lubrication, slot_key::rebound,
                                                     slot_key::bridge, slot_key::capillary,
                                                     slot_key::tangential};
  std::vector<std::string> parts;
  for (std::size_t from = 0;;) {
    const std::size_t plus = model.find('+', from);
    parts.push_back(model.substr(from, plus == std::string::npos ? plus : plus - from));
    if (plus == std::string::npos) break;
    from = plus + 1;
  }
  if (parts.size() != slots.size()) {
    throw InputError(
        fmt::format("--models: error: '{}' has {} parts; a composition names one part per slot, "
                    "lubrication+rebound+bridge_volume+capillary+tangential (e.g. "
                    "davis+glass-transition+washino+rabinovich+none; docs/models.md)",
                    model, parts.size()));
  }
  std::vector<std::string> out = {fmt::format("{}=dry", model_key)};
  for (std::size_t k = 0; k < slots.size(); ++k) {
    const OptionSpec* spec = find_option(slots[k]);
    if (spec != nullptr && !spec->choices.empty() &&
        std::find(spec->choices.begin(), spec->choices.end(), parts[k]) == spec->choices.end()) {
      throw InputError(fmt::format("--models: error: '{}': part {} ({}) is '{}'; valid: {}", model,
                                   k + 1, slots[k], parts[k], describe_valid(*spec)));
    }
    out.push_back(fmt::format("{}={}", slots[k], parts[k]));
  }
  return out;
}

bool has_key(const Config& c, std::string_view key) {
  return find_option(key) != nullptr && c.has_value(key);
}

double mass_of(const Config& c, const std::string& sphere) {
  return sphere_volume(c.real(sphere + ".radius")) * c.real(sphere + ".density");
}

std::string job_label(const std::string& case_name, const std::string& model, double speed) {
  return fmt::format("case '{}', model '{}', speed {:.6g} m/s", case_name, model, speed);
}

/// Re-throws the current exception with `label` in front, keeping its pendular error type.
[[noreturn]] void rethrow_with(const std::string& label) {
  try {
    throw;
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", label, e.what()));
  } catch (const RuntimeFailure& e) {
    throw RuntimeFailure(fmt::format("{}: {}", label, e.what()));
  } catch (const std::exception& e) {
    throw RuntimeFailure(fmt::format("{}: {}", label, e.what()));
  }
}

/// FNV-1a (64 bit) of the case name, pendular's version and the job's effective values.
/// Identifies the running build: a rebuilt program (new physics, same version string) must not
/// reuse the points of the old one, so the executable's modification time enters the fingerprint.
const std::string& build_identity() {
  static const std::string identity = [] {
    std::error_code ec;
    const auto stamp = std::filesystem::last_write_time("/proc/self/exe", ec);
    // libc++ counts file times in a 128-bit integer, which std::to_string does not take.
    return ec ? std::string{"unknown build"}
              : std::to_string(static_cast<long long>(stamp.time_since_epoch().count()));
  }();
  return identity;
}

std::string fingerprint_of(const std::string& case_name, const Config& config) {
  const std::string text =
      fmt::format("{} {}\n{}\n{}", version, build_identity(), case_name, config.to_json().dump());
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char ch : text) {
    h ^= static_cast<unsigned char>(ch);
    h *= 0x100000001b3ULL;
  }
  return fmt::format("{:016x}", h);
}

}  // namespace

StokesRange parse_stokes_range(std::string_view text) {
  const auto first = text.find(':');
  const auto second = first == std::string_view::npos ? first : text.find(':', first + 1);
  if (second == std::string_view::npos || text.find(':', second + 1) != std::string_view::npos)
    bad_range(text, "need exactly three fields separated by ':'");
  StokesRange r;
  r.min = parse_real(text, text.substr(0, first), "MIN");
  r.max = parse_real(text, text.substr(first + 1, second - first - 1), "MAX");
  const std::string_view n = text.substr(second + 1);
  long long count = 0;
  const auto [ptr, ec] = std::from_chars(n.data(), n.data() + n.size(), count);
  if (n.empty() || ec != std::errc{} || ptr != n.data() + n.size() || count < 1)
    bad_range(text, fmt::format("N '{}' is not a positive integer", n));
  if (count > 100000) bad_range(text, fmt::format("N = {} is more than 100000 points", count));
  r.count = static_cast<std::size_t>(count);
  if (r.min > r.max) bad_range(text, fmt::format("MIN {} is larger than MAX {}", r.min, r.max));
  if (r.count == 1 && r.min != r.max) bad_range(text, "N = 1 needs MIN = MAX");
  return r;
}

std::vector<double> stokes_values(const StokesRange& range) {
  std::vector<double> v;
  v.reserve(range.count);
  if (range.count == 0) return v;
  if (range.count == 1) return {range.min};
  const double lo = std::log(range.min);
  const double step = (std::log(range.max) - lo) / static_cast<double>(range.count - 1);
  for (std::size_t i = 0; i < range.count; ++i)
    v.push_back(std::exp(lo + step * static_cast<double>(i)));
  v.front() = range.min;
  v.back() = range.max;
  return v;
}

double effective_mass(const Config& config) {
  const double m1 = mass_of(config, "sphere1");
  const double m2 = mass_of(config, "sphere2");
  return m1 * m2 / (m1 + m2);
}

double effective_radius(const Config& config) {
  const double r1 = config.real("sphere1.radius");
  const double r2 = config.real("sphere2.radius");
  return r1 * r2 / (r1 + r2);
}

double speed_for_stokes(const Config& config, double stokes) {
  const double mu = config.real(std::string{viscosity_key});
  const double r = effective_radius(config);
  return stokes * 6.0 * pi * mu * r * r / effective_mass(config);
}

bool is_wet_case(const Config& config) {
  if (!config.has_value(viscosity_key) || !(config.real(viscosity_key) > 0.0)) return false;
  const CollisionSpec spec = collision_spec_from(config);
  return spec.striker.film_thickness + spec.target.film_thickness > 0.0;
}

std::vector<SweepJob> sweep_jobs(const std::vector<SweepCase>& cases,
                                 const std::vector<std::string>& models, const SweepPoints& points,
                                 bool allow_unsafe_time_step) {
  if (!points.speeds.empty() && !points.stokes.empty())
    throw InputError("error: give either impact speeds (--speeds) or Stokes numbers (--stokes)");
  if (!models.empty() && find_option(model_key) == nullptr) {
    throw InputError(fmt::format(
        "--models {}: error: this build has no key '{}' to choose the pair model by; run each "
        "case with its own model (omit --models)",
        fmt::join(models, ","), model_key));
  }
  if (const OptionSpec* spec = find_option(model_key); spec != nullptr) {
    for (const std::string& m : models) {
      if (m.find('+') != std::string::npos) continue;  // a composition: checked part by part
      if (!spec->choices.empty() &&
          std::find(spec->choices.begin(), spec->choices.end(), m) == spec->choices.end()) {
        throw InputError(fmt::format("--models: error: unknown model '{}'; valid: {}", m,
                                     describe_valid(*spec)));
      }
    }
  }
  for (const double u : points.speeds) {
    if (!std::isfinite(u) || u <= 0.0)
      throw InputError(fmt::format("--speeds: error: {} is not a positive impact speed (m/s)", u));
  }
  // An empty model list means "the case's own": one pass with no override.
  const std::vector<std::string> passes = models.empty() ? std::vector<std::string>{""} : models;

  std::vector<SweepJob> jobs;
  for (const SweepCase& c : cases) {
    for (const std::string& model : passes) {
      Config base = c.config;
      const std::string model_label = !model.empty()             ? model
                                      : has_key(base, model_key) ? base.text(model_key)
                                                                 : std::string{"(own)"};
      try {
        for (const std::string& assignment : model_assignments(model))
          base.apply_override(assignment);
        base.validate();
      } catch (const InputError& e) {
        throw InputError(fmt::format("case '{}', model '{}': {}", c.name, model_label, e.what()));
      }
      const double viscosity = has_key(base, viscosity_key) ? base.real(viscosity_key) : nan;

      // (speed, the St it was chosen for) of each point.
      std::vector<std::pair<double, std::optional<double>>> targets;
      for (const double u : points.speeds) targets.emplace_back(u, std::nullopt);
      if (!points.stokes.empty()) {
        if (find_option(viscosity_key) == nullptr) {
          throw InputError(fmt::format(
              "--stokes: error: this build has no key '{}', so no Stokes number can be turned "
              "into a speed; give impact speeds with --speeds",
              viscosity_key));
        }
        if (!(viscosity > 0.0)) {
          throw InputError(fmt::format(
              "case '{}', model '{}': --stokes needs {} > 0 (it is {}); give impact speeds with "
              "--speeds",
              c.name, model_label, viscosity_key, viscosity));
        }
        for (const double st : points.stokes) targets.emplace_back(speed_for_stokes(base, st), st);
      }
      if (targets.empty()) targets.emplace_back(base.real("sphere1.speed"), std::nullopt);

      for (const auto& [u, st] : targets) {
        Config config = base;
        try {
          if (const OptionSpec* speed = find_option("sphere1.speed");
              speed != nullptr && !speed->range.contains(u)) {
            throw InputError(
                fmt::format("error: {}speed {:.6g} m/s is outside the valid impact speeds {}",
                            st ? fmt::format("St {:.6g} needs ", *st) : std::string{}, u,
                            describe_valid(*speed)));
          }
          if (!points.speeds.empty() || !points.stokes.empty())
            config.apply_override(fmt::format("sphere1.speed={}", u));
          config.validate();
          SweepJob job{c.name, collision_spec_from(config),    viscosity,
                       st,     fingerprint_of(c.name, config), model_label};
          job.spec.case_name = c.name;
          job.spec.allow_unsafe_time_step = allow_unsafe_time_step;
          if (const auto problem = time_step_problem(job.spec); problem && !allow_unsafe_time_step)
            config.fail("run.time_step", *problem);
          jobs.push_back(std::move(job));
        } catch (const InputError& e) {
          throw InputError(fmt::format("{}: {}", job_label(c.name, model_label, u), e.what()));
        }
      }
    }
  }
  return jobs;
}

SweepPoint run_sweep_job(const SweepJob& job) {
  return sweep_point(job, run_collision(job.spec));
}

SweepPoint sweep_point(const SweepJob& job, const CollisionResult& r) {
  SweepPoint p;
  p.case_name = job.case_name;
  p.model = job.model;
  p.viscosity = job.viscosity;
  p.film_thickness1 = job.spec.striker.film_thickness;
  p.film_thickness2 = job.spec.target.film_thickness;
  p.speed = job.spec.impact_speed;
  p.stokes = r.stokes ? *r.stokes : job.target_stokes.value_or(nan);
  p.restitution = r.restitution;
  p.outcome = r.outcome;
  p.rebound_time = r.rebound_time.value_or(nan);
  p.steps = r.steps;
  return p;
}

std::vector<SweepPoint> run_sweep(const std::vector<SweepJob>& jobs, unsigned threads,
                                  const SweepProgress& progress) {
  SweepRunResult run = run_sweep_resumable(jobs, {threads, progress, nullptr, nullptr});
  std::vector<SweepPoint> results;
  results.reserve(run.points.size());
  for (std::optional<SweepPoint>& p : run.points) results.push_back(std::move(*p));
  return results;
}

SweepRunResult run_sweep_resumable(const std::vector<SweepJob>& jobs,
                                   const SweepRunOptions& options) {
  const ProcessGroup& group = ProcessGroup::or_alone(options.group);
  const std::size_t total = jobs.size();
  SweepRunResult run;
  run.points.resize(total);
  if (total == 0) return run;
  unsigned threads = options.threads;
  if (threads == 0) threads = std::max(1U, std::thread::hardware_concurrency());

  // Points finished by an earlier run of the same sweep are taken as they are, and a point
  // asked for twice (a speed or model given twice) is computed once: equal fingerprints are
  // equal configurations.
  std::vector<std::size_t> order;
  std::vector<std::pair<std::size_t, std::size_t>> repeats;  // (job, the earlier equal job)
  std::unordered_map<std::string, std::size_t> first_with;
  for (std::size_t i = 0; i < total; ++i) {
    if (const auto [at, fresh] = first_with.emplace(jobs[i].fingerprint, i); !fresh) {
      repeats.emplace_back(i, at->second);
      continue;
    }
    if (options.journal != nullptr && group.is_root()) {
      if (auto p = options.journal->find(jobs[i])) {
        run.points[i] = std::move(*p);
        ++run.resumed;
        continue;
      }
    }
    order.push_back(i);
  }
  if (group.distributed()) order = shared_job_order(group, order);  // the root's journal's
  // Slow impacts take the most steps (approach and bridge both last ~1/u): start them first so
  // that no long run is left alone at the end. Results still go to their job's index. Several
  // processes deal the sorted list out in turn, so that each gets slow and fast ones alike.
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return jobs[a].spec.impact_speed < jobs[b].spec.impact_speed;
  });
  if (group.distributed()) {
    std::vector<std::size_t> mine;
    for (const std::size_t k : group.share_of(order.size())) mine.push_back(order[k]);
    order = std::move(mine);
  }
  const std::size_t to_run = order.size();
  const auto workers =
      static_cast<unsigned>(std::max<std::size_t>(1, std::min<std::size_t>(threads, to_run)));

  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex mutex;  // guards `done`, `error` and the progress callback
  // Several processes: each shows its own share's progress.
  std::size_t done = group.distributed() ? 0 : run.resumed + repeats.size();
  const std::size_t progress_total = group.distributed() ? to_run : total;
  std::exception_ptr error;
  std::size_t error_job = 0;
  const auto cancelled = [&] {
    return options.cancel != nullptr && options.cancel->load(std::memory_order_relaxed);
  };

  const auto work = [&] {
    for (;;) {
      if (failed.load(std::memory_order_relaxed) || cancelled()) return;
      const std::size_t k = next.fetch_add(1, std::memory_order_relaxed);
      if (k >= to_run) return;
      const std::size_t i = order[k];
      try {
        try {
          SweepPoint p = run_sweep_job(jobs[i]);
          if (options.journal != nullptr) options.journal->record(jobs[i], p);
          run.points[i] = std::move(p);
        } catch (...) {
          rethrow_with(job_label(jobs[i].case_name, jobs[i].model, jobs[i].spec.impact_speed));
        }
      } catch (...) {
        const std::lock_guard lock(mutex);
        if (!error) {
          error = std::current_exception();
          error_job = i;
        }
        failed.store(true, std::memory_order_relaxed);
        return;
      }
      const std::lock_guard lock(mutex);
      ++done;
      if (options.progress) options.progress(done, progress_total);
    }
  };

  if (options.progress) options.progress(done, progress_total);
  std::vector<std::thread> pool;
  pool.reserve(workers - 1);
  try {
    for (unsigned t = 1; t < workers; ++t) pool.emplace_back(work);
  } catch (...) {
    failed.store(true);  // could not start a thread: stop the others and report
    for (std::thread& th : pool) th.join();
    throw RuntimeFailure("sweep: cannot start worker threads");
  }
  work();  // the calling thread is a worker too
  for (std::thread& th : pool) th.join();
  if (group.distributed()) {
    SweepShare share{{}, error, error_job};
    for (const std::size_t i : order)
      if (run.points[i]) share.finished.push_back(i);
    collect_sweep_points(group, run, share);
    if (!group.is_root()) return run;  // the root holds the points and tells the results
  } else if (error) {
    std::rethrow_exception(error);
  }
  for (const auto& [job, earlier] : repeats) {
    run.points[job] = run.points[earlier];
    ++run.repeated;
  }
  run.interrupted = std::any_of(run.points.begin(), run.points.end(),
                                [](const std::optional<SweepPoint>& p) { return !p; });
  return run;
}

std::vector<SweepCase> default_sweep_cases() {
  // The paper's Fig. 4: SS 316 spheres, sphere 2 coated with 3000 cP / 0.20 mm or
  // 10000 cP / 0.28 mm silicone oil (examples/stokes-cradle-ss-*.toml hold the same cases).
  std::vector<SweepCase> cases;
  for (const auto& [name, viscosity, film] :
       {std::tuple{"ss-3000cp", "3.0", "0.20e-3"}, std::tuple{"ss-10000cp", "10.0", "0.28e-3"}}) {
    Config config = Config::defaults();
    config.apply_override(std::string{"name=\""} + name + "\"");
    config.apply_override(std::string{"liquid.viscosity="} + viscosity);
    config.apply_override(std::string{"sphere2.film_thickness="} + film);
    config.validate();
    cases.push_back(SweepCase{name, std::move(config)});
  }
  return cases;
}

std::vector<std::string> default_sweep_models() {
  return {"easo", "washino", "davis-og", "davis-pgt"};
}

SweepPoints default_sweep_points() {
  // The paper's Fig. 4 axis: St 0.2-12, 40 log-spaced points.
  return {.speeds = {}, .stokes = stokes_values({0.2, 12.0, 40})};
}

}  // namespace pendular
