// What the explorer's worker calls (web/page/worker.js): the CLI's sweep and collide paths on a
// case given as TOML text, with requests and results as JSON text. Every collision is prepared by
// sweep_jobs, as `pendular sweep CASE.toml --models ... --stokes ...` prepares it, so that the
// page and the program compute the same numbers from the same file.
#include <emscripten/bind.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <exception>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pendular/core/error.hpp"
#include "pendular/experiments/collision.hpp"
#include "pendular/experiments/sweep.hpp"
#include "pendular/io/config.hpp"
#include "pendular/io/options.hpp"
#include "pendular/version.hpp"

namespace pendular::web {

namespace {

using nlohmann::json;

/// A JSON number, or null where the value is not finite (JSON has no NaN).
json number(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

json error_reply(const std::exception& e) {
  return json{{"error", e.what()}};
}

/// The request's case: its TOML text under the name the CLI would give the file.
SweepCase case_of(const json& request) {
  const std::string name = request.value("name", std::string{"case"});
  return {name, Config::parse(request.at("toml").get<std::string>(), name + ".toml")};
}

/// The jobs of one case at the request's Stokes numbers: an explicit list ("stokes_values") or
/// the CLI's MIN:MAX:N range ("stokes": {"min", "max", "count"}).
std::vector<SweepJob> jobs_of(const json& request, const std::vector<std::string>& models) {
  SweepPoints points;
  if (request.contains("stokes_values")) {
    points.stokes = request.at("stokes_values").get<std::vector<double>>();
  } else {
    const json& r = request.at("stokes");
    // Through the CLI's own parser, as `--stokes MIN:MAX:N` (shortest round-trip numbers).
    points.stokes = stokes_values(parse_stokes_range(
        fmt::format("{}:{}:{}", r.at("min").get<double>(), r.at("max").get<double>(),
                    r.at("count").get<std::size_t>())));
  }
  std::vector<SweepJob> jobs = sweep_jobs({case_of(request)}, models, points);
  // One worker's share ("part" of "parts"): every parts-th job, so that each share holds slow
  // and fast models alike. The page puts the shares back in job order.
  const std::size_t parts = request.value("parts", std::size_t{1});
  const std::size_t part = request.value("part", std::size_t{0});
  if (parts > 1) {
    std::vector<SweepJob> share;
    for (std::size_t k = part; k < jobs.size(); k += parts) share.push_back(std::move(jobs[k]));
    jobs = std::move(share);
  }
  return jobs;
}

/// A point as sweep.csv tabulates it, with the St it was asked for (the grid's value, which the
/// run's own `stokes` equals to round-off).
json point_json(const SweepPoint& p, const SweepJob& job) {
  return json{{"model", p.model},
              {"target_stokes", job.target_stokes ? json(*job.target_stokes) : json(nullptr)},
              {"speed", number(p.speed)},
              {"stokes", number(p.stokes)},
              {"restitution", number(p.restitution)},
              {"outcome", std::string{to_string(p.outcome)}},
              {"rebound_time", number(p.rebound_time)},
              {"steps", p.steps}};
}

/// At most `limit` samples of the trajectory, evenly spread over its rows (first and last kept):
/// a collision takes 10^4–10^6 steps, a figure needs a thousand.
json trajectory_json(const std::vector<TrajectorySample>& s, std::size_t limit) {
  json t = json::object();
  for (const char* k : {"t", "x1", "x2", "v1", "v2", "gap", "viscous", "capillary", "contact"})
    t[k] = json::array();
  if (s.empty()) return t;
  const std::size_t n = std::min(limit, s.size());
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = n == 1 ? 0 : k * (s.size() - 1) / (n - 1);
    const TrajectorySample& r = s[i];
    t["t"].push_back(r.time);
    t["x1"].push_back(r.x1);
    t["x2"].push_back(r.x2);
    t["v1"].push_back(r.v1);
    t["v2"].push_back(r.v2);
    t["gap"].push_back(r.gap);
    t["viscous"].push_back(r.viscous);
    t["capillary"].push_back(r.capillary);
    t["contact"].push_back(r.contact);
  }
  return t;
}

}  // namespace

/// {"toml", "name", "models": [...], "stokes": {...} | "stokes_values": [...], "part", "parts"} →
/// {"points": [...]} in the CLI's order (models, then points), or {"error": message}.
std::string sweep(const std::string& request_text) {
  try {
    const json request = json::parse(request_text);
    const std::vector<SweepJob> jobs =
        jobs_of(request, request.at("models").get<std::vector<std::string>>());
    json points = json::array();
    for (const SweepJob& job : jobs) points.push_back(point_json(run_sweep_job(job), job));
    return json{{"points", points}}.dump();
  } catch (const std::exception& e) {
    return error_reply(e).dump();
  }
}

/// {"toml", "name", "model", "stokes": St, "samples": N} → one collision of the sweep with its
/// trajectory: {"point": {...}, "min_gap", "contact_time", "trajectory": {...}}.
std::string collide(const std::string& request_text) {
  try {
    json request = json::parse(request_text);
    request["stokes_values"] = json::array({request.at("stokes").get<double>()});
    const std::vector<SweepJob> jobs = jobs_of(request, {request.at("model").get<std::string>()});
    std::vector<TrajectorySample> samples;
    const CollisionResult r = run_collision(jobs.front().spec, &samples);
    return json{{"point", point_json(sweep_point(jobs.front(), r), jobs.front())},
                {"min_gap", r.min_gap},
                {"contact_time", r.contact_time},
                {"effective_mass", r.effective_mass},
                {"effective_radius", r.effective_radius},
                {"trajectory", trajectory_json(samples, request.value("samples", 1500U))}}
        .dump();
  } catch (const std::exception& e) {
    return error_reply(e).dump();
  }
}

/// The case's every key with its effective value (Config::to_json), or {"error": message}: how
/// the page reads the shipped cases and checks what the user typed.
std::string describe_case(const std::string& toml, const std::string& name) {
  try {
    return json{{"config", Config::parse(toml, name + ".toml").to_json()}}.dump();
  } catch (const std::exception& e) {
    return error_reply(e).dump();
  }
}

/// The option table: key, unit, valid range, choices and help of every key, for the page's
/// labels and limits.
std::string options() {
  json rows = json::array();
  for (const OptionSpec& o : option_table()) {
    rows.push_back(json{{"key", o.key},
                        {"type", std::string{type_name(o.type)}},
                        {"unit", o.unit},
                        {"valid", describe_valid(o)},
                        {"choices", o.choices},
                        {"default", format_value(o.default_value)},
                        {"help", o.help}});
  }
  return rows.dump();
}

std::string version() {
  return std::string{pendular::version};
}

}  // namespace pendular::web

EMSCRIPTEN_BINDINGS(pendular_engine) {
  emscripten::function("sweep", &pendular::web::sweep);
  emscripten::function("collide", &pendular::web::collide);
  emscripten::function("describeCase", &pendular::web::describe_case);
  emscripten::function("options", &pendular::web::options);
  emscripten::function("version", &pendular::web::version);
}
