#pragma once
// The readers of the analysis kinds, one per analysis_KIND.cpp, for the registry in analysis.cpp.
#include <memory>

#include "pendular/scenario/analysis.hpp"

namespace pendular {

std::shared_ptr<const ScenarioAnalysis> read_chain_outcome_analysis(TomlTableReader& r,
                                                                    const ScenarioSpec& s);
std::shared_ptr<const ScenarioAnalysis> read_restitution_analysis(TomlTableReader& r,
                                                                  const ScenarioSpec& s);

}  // namespace pendular
