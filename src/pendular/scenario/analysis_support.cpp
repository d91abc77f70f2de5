#include "pendular/scenario/analysis_support.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace pendular {

std::vector<std::size_t> slots_by_id(const ParticleStore& p, std::size_t count) {
  std::vector<std::size_t> slot(count, p.size());
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (p.id[k] < count) slot[p.id[k]] = k;
  }
  return slot;
}

bool pair_holds_history(const FlowSimulation& sim, std::size_t a, std::size_t b) {
  const VerletList& list = sim.neighbors();
  for (std::size_t k = 0; k < list.pair_count(); ++k) {
    const std::size_t i = list.first(k);
    const std::size_t j = list.second(k);
    if ((i == a && j == b) || (i == b && j == a)) return list.holds_history(k);
  }
  return false;
}

const InsertionGroup& only_group(TomlTableReader& r, const ScenarioSpec& s,
                                 InsertionGroup::Method method, std::string_view method_name) {
  if (s.groups.size() != 1 || s.groups.front().method != method) {
    r.fail("kind", fmt::format("this analysis needs exactly one [[insert]] group, with method = "
                               "\"{}\"",
                               method_name));
  }
  return s.groups.front();
}

}  // namespace pendular
