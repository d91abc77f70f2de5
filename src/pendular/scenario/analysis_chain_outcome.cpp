// kind = "chain_outcome": the multi-body Stokes' cradle (Donahue et al., Phys. Rev. Lett. 105,
// 034501, 2010). Samples each sphere's position and velocity along the chain; at the end it
// groups the spheres into clusters of neighbours that still interact (a bridge, a film overlap
// or a contact) and at rest relative to each other, and names the outcome as Donahue et al.
// do: agglomerated, newtons_cradle (striker and the first target stay together, the last leaves),
// reverse_newtons_cradle (the targets stay together, the striker leaves) or separated; any other
// pattern of a longer chain is "partial". Neighbours still interacting but moving apart, or
// apart but approaching, are "undecided": the run was too short.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "pendular/scenario/analysis_kinds.hpp"
#include "pendular/scenario/analysis_plot.hpp"
#include "pendular/scenario/analysis_support.hpp"

namespace pendular {

namespace {

class ChainOutcomeAnalysis final : public ScenarioAnalysis {
 public:
  ChainOutcomeAnalysis(const ChainLayout& chain, double rest_fraction)
      : chain_(chain), rest_fraction_(rest_fraction) {}

  [[nodiscard]] std::string_view kind() const override { return "chain_outcome"; }

  [[nodiscard]] std::vector<std::string> columns() const override {
    std::vector<std::string> c;
    for (std::size_t k = 1; k <= chain_.count; ++k) c.push_back(fmt::format("x{}_m", k));
    for (std::size_t k = 1; k <= chain_.count; ++k) c.push_back(fmt::format("v{}_m_per_s", k));
    return c;
  }

  [[nodiscard]] std::vector<double> sample(const FlowSimulation& sim) const override {
    const ParticleStore& p = sim.particles();
    const std::vector<std::size_t> slot = slots_by_id(p, chain_.count);
    std::vector<double> row(2 * chain_.count);
    for (std::size_t k = 0; k < chain_.count; ++k) {
      row[k] = dot(p.position[slot[k]] - chain_.origin, chain_.axis);
      row[chain_.count + k] = dot(p.velocity[slot[k]], chain_.axis);
    }
    return row;
  }

  [[nodiscard]] std::vector<AnalysisResult> results(const AnalysisTable& /*table*/,
                                                    const FlowSimulation& sim) const override {
    const ParticleStore& p = sim.particles();
    const std::vector<std::size_t> slot = slots_by_id(p, chain_.count);
    const double v0 = chain_.striker_speed;
    // together[k]: spheres k and k+1 (chain order) end as one cluster.
    std::vector<bool> together(chain_.count - 1);
    bool decided = true;
    for (std::size_t k = 0; k + 1 < chain_.count; ++k) {
      const double closing = dot(p.velocity[slot[k]] - p.velocity[slot[k + 1]], chain_.axis);
      const bool interacting = pair_holds_history(sim, slot[k], slot[k + 1]);
      together[k] = interacting;
      if (interacting ? std::abs(closing) > rest_fraction_ * v0 : closing > 0.0) decided = false;
    }
    std::string pattern = "1";
    for (std::size_t k = 1; k < chain_.count; ++k)
      pattern += fmt::format("{}{}", together[k - 1] ? "-" : " | ", k + 1);
    std::string outcome;
    const auto all = [&](bool value, std::size_t from, std::size_t to) {
      return std::all_of(together.begin() + static_cast<std::ptrdiff_t>(from),
                         together.begin() + static_cast<std::ptrdiff_t>(to),
                         [value](bool t) { return t == value; });
    };
    const std::size_t links = together.size();
    if (!decided) {
      outcome = "undecided";
    } else if (all(true, 0, links)) {
      outcome = "agglomerated";
    } else if (all(false, 0, links)) {
      outcome = "separated";
    } else if (!together.front() && all(true, 1, links)) {
      outcome = "reverse_newtons_cradle";
    } else if (!together.back() && all(true, 0, links - 1)) {
      outcome = "newtons_cradle";
    } else {
      outcome = "partial";
    }
    std::vector<AnalysisResult> out;
    out.push_back({"outcome", 0.0, "", outcome});
    out.push_back({"pattern", 0.0, "", pattern});
    for (std::size_t k = 0; k < chain_.count; ++k) {
      out.push_back(
          {fmt::format("v{}_over_v0", k + 1), dot(p.velocity[slot[k]], chain_.axis) / v0, "-", ""});
    }
    return out;
  }

  void plot(const AnalysisTable& table, const std::vector<AnalysisResult>& results,
            const std::filesystem::path& dir, const PlotOptions& options) const override {
    std::vector<SeriesCurve> curves;
    for (std::size_t k = 0; k < chain_.count; ++k) {
      curves.push_back(
          {chain_.count + k,
           k == 0 ? std::string{"sphere 1 (striker)"} : fmt::format("sphere {}", k + 1), 1.0});
    }
    plot_time_series(table, curves, "velocity along the chain (m/s)",
                     fmt::format("Stokes' cradle, striker at {:.3g} m/s: {} ({})",
                                 chain_.striker_speed, results.at(0).text, results.at(1).text),
                     dir, std::string{kind()}, options);
  }

 private:
  ChainLayout chain_;
  double rest_fraction_;
};

}  // namespace

std::shared_ptr<const ScenarioAnalysis> read_chain_outcome_analysis(TomlTableReader& r,
                                                                    const ScenarioSpec& s) {
  const InsertionGroup& g = only_group(r, s, InsertionGroup::Method::chain, "chain");
  const double rest = r.real("rest_fraction", 0.02, {0.0, 1.0, false, true},
                             "- (relative speed / striker speed below which neighbours that "
                             "still interact count as at rest)");
  if (g.chain.striker_speed <= 0.0)
    r.fail("kind", "the chain's striker_speed must be positive for this analysis");
  return std::make_shared<ChainOutcomeAnalysis>(g.chain, rest);
}

}  // namespace pendular
