#include "pendular/setup/fitted_defaults.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string_view>

#include "pendular/liquid/pair_model.hpp"
#include "pendular/liquid/parts/lubrication_nase.hpp"
#include "pendular/liquid/parts/rebound_fixed_gap.hpp"
#include "pendular/liquid/parts/rebound_glass_transition.hpp"

namespace pendular {

namespace {

struct PaperSolid {
  std::string_view name;
  double density;         // kg/m^3
  double youngs_modulus;  // Pa
  double poisson_ratio;
};
constexpr std::array paper_solids{PaperSolid{"SS 316", 7960.0, 2e11, 0.35},
                                  PaperSolid{"chrome steel", 7794.0, 2e11, 0.28}};
constexpr std::array paper_viscosities{3.0, 10.0};  // Pa s, the two silicone oils

bool near(double a, double b) {
  return std::abs(a - b) <= 1e-9 * std::abs(b);
}

/// What in the case is not the paper's ("" where everything is).
std::string unlike_the_paper(const Config& c) {
  for (const char* sphere : {"sphere1", "sphere2"}) {
    const std::string s{sphere};
    const bool paper = std::any_of(paper_solids.begin(), paper_solids.end(), [&](const auto& p) {
      return near(c.real(s + ".density"), p.density) &&
             near(c.real(s + ".youngs_modulus"), p.youngs_modulus) &&
             near(c.real(s + ".poisson_ratio"), p.poisson_ratio);
    });
    if (!paper) {
      return fmt::format(
          "{} (density {:g} kg/m^3, E {:g} Pa, nu {:g}) is neither SS 316 nor chrome "
          "steel",
          s, c.real(s + ".density"), c.real(s + ".youngs_modulus"), c.real(s + ".poisson_ratio"));
    }
  }
  const double mu = c.real("liquid.viscosity");
  if (std::none_of(paper_viscosities.begin(), paper_viscosities.end(),
                   [&](double v) { return near(mu, v); })) {
    return fmt::format(
        "the liquid ({:g} Pa s) is neither of the paper's silicone oils (3 and 10 "
        "Pa s)",
        mu);
  }
  return {};
}

}  // namespace

std::vector<std::string> fitted_default_warnings(const Config& config, const CollisionSpec& spec) {
  const PartNames parts = spec.models().parts();
  std::vector<std::pair<std::string, std::string>> used;  // key, value as printed
  if (parts.lubrication == NaseLubrication::name &&
      !config.is_explicit("model.min_separation_ratio"))
    used.emplace_back("model.min_separation_ratio",
                      fmt::format("S_min = {:g}", config.real("model.min_separation_ratio")));
  if (parts.rebound == FixedGapRebound::name && !config.is_explicit("model.min_gap_ratio") &&
      !config.has_value("model.min_gap"))
    used.emplace_back("model.min_gap_ratio",
                      fmt::format("h_min/H = {:g}", config.real("model.min_gap_ratio")));
  if (parts.rebound == GlassTransitionRebound::name &&
      !config.is_explicit("model.glass_transition_pressure"))
    used.emplace_back(
        "model.glass_transition_pressure",
        fmt::format("P_GT = {:g} Pa", config.real("model.glass_transition_pressure")));
  std::vector<std::string> warnings;
  if (used.empty()) return warnings;
  const std::string unlike = unlike_the_paper(config);
  if (unlike.empty()) return warnings;
  for (const auto& [key, value] : used) {
    warnings.push_back(fmt::format(
        "{}: {} (the default) is the paper's fit to steel spheres in silicone oil (Danczyk, "
        "Fullard & Holland), but {}: fit it to measurements of these spheres (pendular fit) or "
        "set {}",
        key, value, unlike, key));
  }
  return warnings;
}

}  // namespace pendular
