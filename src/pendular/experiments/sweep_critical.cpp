#include "pendular/experiments/sweep_critical.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "pendular/core/error.hpp"
#include "pendular/experiments/parallel_for.hpp"

namespace pendular {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

SweepCriticalStokes bisect(const SweepCase& c, const std::string& model,
                           const std::vector<SweepPoint>& grid, double tolerance, bool force) {
  SweepCriticalStokes found{c.name, model, nan, nan, 0, ""};
  // The bracket from the grid: the lowest rebound, and the highest agglomerate below it.
  for (const SweepPoint& p : grid) {
    if (p.case_name != c.name || p.model != model || !std::isfinite(p.stokes)) continue;
    if (p.outcome == CollisionOutcome::rebound && !(p.stokes >= found.upper))
      found.upper = p.stokes;
  }
  for (const SweepPoint& p : grid) {
    if (p.case_name != c.name || p.model != model || !std::isfinite(p.stokes)) continue;
    if (p.outcome == CollisionOutcome::agglomerate && !(p.stokes <= found.lower) &&
        !(p.stokes >= found.upper))
      found.lower = p.stokes;
  }
  if (!std::isfinite(found.upper)) {
    found.note = "no rebound on the grid: the critical St lies above it";
    return found;
  }
  if (!std::isfinite(found.lower)) {
    found.note = "no agglomerate below the lowest rebound: the critical St lies below the grid";
    return found;
  }
  while (found.upper / found.lower - 1.0 > tolerance) {
    const double mid = std::sqrt(found.lower * found.upper);
    // Close to the critical St the spheres part ever more slowly (e -> 0): a collision still
    // undecided at run.max_time runs again with 10 times as long, up to the key's 1000 s.
    SweepCase longer = c;
    SweepPoint p;
    for (double max_time = c.config.real("run.max_time");; max_time *= 10.0) {
      longer.config.apply_override(fmt::format("run.max_time={:.17g}", max_time));
      std::vector<SweepJob> jobs =
          sweep_jobs({longer}, {model}, {.speeds = {}, .stokes = {mid}}, force);
      p = run_sweep_job(jobs.at(0));
      ++found.collisions;
      if (p.outcome != CollisionOutcome::undecided || max_time * 10.0 > 1000.0) break;
    }
    if (p.outcome == CollisionOutcome::undecided) {
      found.note = fmt::format("St {:.6g} was undecided within run.max_time = 1000 s", mid);
      break;
    }
    (p.outcome == CollisionOutcome::rebound ? found.upper : found.lower) = mid;
  }
  return found;
}

}  // namespace

std::vector<SweepCriticalStokes> find_critical_stokes(const std::vector<SweepCase>& cases,
                                                      const std::vector<SweepPoint>& grid,
                                                      double tolerance, bool allow_unsafe_time_step,
                                                      unsigned threads) {
  std::vector<std::pair<const SweepCase*, std::string>> pairs;
  for (const SweepPoint& p : grid) {
    const auto c = std::find_if(cases.begin(), cases.end(),
                                [&](const SweepCase& k) { return k.name == p.case_name; });
    if (c == cases.end()) continue;
    if (std::none_of(pairs.begin(), pairs.end(),
                     [&](const auto& q) { return q.first == &*c && q.second == p.model; }))
      pairs.emplace_back(&*c, p.model);
  }
  std::vector<SweepCriticalStokes> found(pairs.size());
  parallel_for(pairs.size(), std::max(1U, threads), [&](std::size_t k) {
    found[k] = bisect(*pairs[k].first, pairs[k].second, grid, tolerance, allow_unsafe_time_step);
  });
  return found;
}

std::string critical_stokes_csv(const std::vector<SweepCriticalStokes>& found) {
  std::string out = "case,model,critical_stokes,lower_stokes,upper_stokes,collisions,note\n";
  for (const SweepCriticalStokes& c : found) {
    out += fmt::format("{},{},{:.9g},{:.9g},{:.9g},{},\"{}\"\n", c.case_name, c.model, c.critical(),
                       c.lower, c.upper, c.collisions, c.note);
  }
  return out;
}

}  // namespace pendular
