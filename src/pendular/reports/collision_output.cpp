#include "pendular/reports/collision_output.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "pendular/io/config.hpp"
#include "pendular/version.hpp"

namespace pendular {

nlohmann::json collision_json(const CollisionResult& r, const Config& config) {
  nlohmann::json j;
  j["pendular_version"] = std::string{version};
  j["case"] = config.case_name();
  j["model"] = r.model;
  j["stokes"] = r.stokes ? nlohmann::json(*r.stokes) : nlohmann::json(nullptr);
  const auto optional = [](const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  };
  j["capillary_number"] = optional(r.capillary_number);
  j["rebound_time"] = optional(r.rebound_time);
  j["restitution"] = r.restitution;
  j["outcome"] = std::string{to_string(r.outcome)};
  j["v1_initial"] = r.v1_initial;
  j["v1_final"] = r.v1_final;
  j["v2_final"] = r.v2_final;
  j["min_gap"] = r.min_gap;
  j["contact_time"] = r.contact_time;
  j["steps"] = r.steps;
  j["simulated_time"] = r.simulated_time;
  j["initial_gap"] = r.initial_gap;
  j["effective_mass"] = r.effective_mass;
  j["effective_radius"] = r.effective_radius;
  j["config"] = config.to_json();
  return j;
}

std::string collision_summary(const CollisionResult& r, const Config& config) {
  std::string s;
  s += fmt::format("pendular collide — case '{}' ({})\n", config.case_name(), config.source_name());
  s += fmt::format("  model           {}\n", r.model);
  s += fmt::format("  outcome         {}\n", to_string(r.outcome));
  s += fmt::format("  restitution e   {:.6f}   (v2f - v1f)/v1i\n", r.restitution);
  if (r.stokes) s += fmt::format("  Stokes number   {:.4g}\n", *r.stokes);
  if (r.capillary_number) s += fmt::format("  capillary no.   {:.4g}\n", *r.capillary_number);
  if (r.rebound_time) {
    s += fmt::format("  rebound time    {:.6g} s after the films touched\n", *r.rebound_time);
  }
  s += fmt::format("  v1 initial      {:.6g} m/s\n", r.v1_initial);
  s += fmt::format("  v1, v2 final    {:.6g}, {:.6g} m/s\n", r.v1_final, r.v2_final);
  s += fmt::format("  min gap         {:.4g} m   (negative: largest overlap)\n", r.min_gap);
  s += fmt::format("  contact time    {:.6g} s\n", r.contact_time);
  s += fmt::format("  simulated       {:.6g} s in {} steps\n", r.simulated_time, r.steps);
  return s;
}

std::string trajectory_csv(const std::vector<TrajectorySample>& rows, const Config& config) {
  std::string out =
      fmt::format("# pendular {} trajectory; t = 0 when the films first touch\n", version);
  std::istringstream cfg(config.to_toml());
  for (std::string line; std::getline(cfg, line);) out += "# " + line + "\n";
  out += "t,x1,x2,v1,v2,gap,viscous,capillary,contact\n";
  for (const TrajectorySample& r : rows) {
    out += fmt::format("{:.9e},{:.12e},{:.12e},{:.12e},{:.12e},{:.12e},{:.9e},{:.9e},{:.9e}\n",
                       r.time, r.x1, r.x2, r.v1, r.v2, r.gap, r.viscous, r.capillary, r.contact);
  }
  return out;
}

}  // namespace pendular
