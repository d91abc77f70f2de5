#include "pendular/scenario/analysis.hpp"

#include <fmt/format.h>

#include "pendular/io/toml_reader.hpp"
#include "pendular/scenario/analysis_discharge.hpp"
#include "pendular/scenario/analysis_flux.hpp"
#include "pendular/scenario/analysis_kinds.hpp"
#include "pendular/scenario/analysis_profile.hpp"
#include "pendular/scenario/analysis_repose_angle.hpp"
#include "pendular/scenario/analysis_runout.hpp"
#include "pendular/scenario/analysis_wall_load.hpp"

namespace pendular {

namespace {

/// One entry per kind: its name and its reader. Each kind lives in its own analysis_KIND.cpp.
struct AnalysisKind {
  std::string_view name;
  std::shared_ptr<const ScenarioAnalysis> (*read)(TomlTableReader&, const ScenarioSpec&);
};

const std::vector<AnalysisKind>& registry() {
  static const std::vector<AnalysisKind> kinds{
      {"chain_outcome", &read_chain_outcome_analysis},
      {"restitution", &read_restitution_analysis},
      {"discharge", read_discharge},
      {"repose_angle", read_repose_angle},
      {"runout", read_runout},
      {"profile", read_profile},
      {"flux", read_flux},
      {"wall_load", read_wall_load},
  };
  return kinds;
}

}  // namespace

std::vector<std::string> analysis_kinds() {
  std::vector<std::string> names;
  for (const AnalysisKind& k : registry()) names.emplace_back(k.name);
  return names;
}

std::shared_ptr<const ScenarioAnalysis> read_analysis(TomlTableReader& r, const ScenarioSpec& s) {
  const std::string kind = r.text("kind", std::nullopt, analysis_kinds());
  for (const AnalysisKind& k : registry()) {
    if (k.name == kind) return k.read(r, s);
  }
  r.fail("kind", fmt::format("unknown analysis kind '{}'", kind));
}

}  // namespace pendular
