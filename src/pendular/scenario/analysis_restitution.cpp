// kind = "restitution": the normal and tangential restitution of an oblique collision of two
// spheres (method = "pair"). The collision normal n is the line of centres at the closest
// approach (the sampled row of smallest gap); with the relative velocity v = v_1 - v_2 and the
// relative velocity of the contact points v_c = v - (v.n)n + (r_1 w_1 + r_2 w_2) x n,
//   e_n = -(v_after . n)/(v_before . n),   e_t = (v_c,after . t)/|v_c,before|,  t = v_c,before/|..|
// (Foerster et al. 1994, as used for wet oblique impacts by Kantak & Davis 2006). e_t < 0 means
// the contact points slide backwards after the impact; e_t is undefined head-on (no tangential
// motion) and reported as NaN there. Spheres that never interact (a grazing angle) give the
// outcome "missed" and no restitution.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "pendular/core/constants.hpp"
#include "pendular/scenario/analysis_kinds.hpp"
#include "pendular/scenario/analysis_plot.hpp"
#include "pendular/scenario/analysis_support.hpp"

namespace pendular {

namespace {

// Row layout.
enum Column : std::size_t {
  gap = 0,
  normal_speed,      ///< approach speed along the current line of centres, m/s
  tangential_speed,  ///< |contact point relative velocity in the tangent plane|, m/s
  dx,
  dy,
  dz,  ///< x_2 - x_1
  vx,
  vy,
  vz,  ///< v_1 - v_2
  w1x,
  w1y,
  w1z,
  w2x,
  w2y,
  w2z,
  interacting,  ///< 1 where the pair holds a history (contact, bridge or lubrication), else 0
  column_count
};

Vec3 vec_at(const std::vector<double>& row, std::size_t first) {
  return {row[first], row[first + 1], row[first + 2]};
}

class RestitutionAnalysis final : public ScenarioAnalysis {
 public:
  RestitutionAnalysis(const PairLayout& pair, double rest_fraction)
      : pair_(pair), rest_fraction_(rest_fraction) {}

  [[nodiscard]] std::string_view kind() const override { return "restitution"; }

  [[nodiscard]] std::vector<std::string> columns() const override {
    return {"gap_m",
            "normal_speed_m_per_s",
            "tangential_speed_m_per_s",
            "dx_m",
            "dy_m",
            "dz_m",
            "vx_m_per_s",
            "vy_m_per_s",
            "vz_m_per_s",
            "w1x_rad_per_s",
            "w1y_rad_per_s",
            "w1z_rad_per_s",
            "w2x_rad_per_s",
            "w2y_rad_per_s",
            "w2z_rad_per_s",
            "interacting"};
  }

  [[nodiscard]] std::vector<double> sample(const FlowSimulation& sim) const override {
    const ParticleStore& p = sim.particles();
    const std::vector<std::size_t> slot = slots_by_id(p, 2);
    const std::size_t a = slot[0];
    const std::size_t b = slot[1];
    const Vec3 d = p.position[b] - p.position[a];
    const Vec3 v = p.velocity[a] - p.velocity[b];
    const Vec3 n = d * (1.0 / norm(d));
    const Vec3 contact = contact_velocity(v, n, p.angular_velocity[a], p.angular_velocity[b]);
    std::vector<double> row(column_count);
    row[gap] = norm(d) - p.radius[a] - p.radius[b];
    row[normal_speed] = dot(v, n);
    row[tangential_speed] = norm(contact);
    for (std::size_t k = 0; k < 3; ++k) {
      row[dx + k] = component(d, static_cast<int>(k));
      row[vx + k] = component(v, static_cast<int>(k));
      row[w1x + k] = component(p.angular_velocity[a], static_cast<int>(k));
      row[w2x + k] = component(p.angular_velocity[b], static_cast<int>(k));
    }
    row[interacting] = pair_holds_history(sim, a, b) ? 1.0 : 0.0;
    return row;
  }

  [[nodiscard]] std::vector<AnalysisResult> results(const AnalysisTable& table,
                                                    const FlowSimulation& sim) const override {
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    std::vector<AnalysisResult> out{{"normal_restitution", nan, "-", ""},
                                    {"tangential_restitution", nan, "-", ""},
                                    {"outcome", 0.0, "", "undecided"},
                                    {"impact_angle", pair_.impact_angle * 180.0 / pi, "deg", ""}};
    if (table.rows.size() < 2) return out;
    std::size_t closest = 0;
    for (std::size_t k = 1; k < table.rows.size(); ++k)
      if (table.rows[k][gap] < table.rows[closest][gap]) closest = k;
    // Spheres that passed each other (a grazing angle) without a contact, a bridge or a film's
    // resistance have no restitution.
    const bool met =
        table.rows[closest][gap] < 0.0 ||
        std::any_of(table.rows.begin(), table.rows.end(),
                    [](const std::vector<double>& row) { return row[interacting] > 0.0; });
    if (!met) {  // still approaching at the end: undecided; moving apart: they missed
      if (table.rows.back()[normal_speed] <= 0.0) out[2].text = "missed";
      return out;
    }
    const Vec3 d = vec_at(table.rows[closest], dx);
    const Vec3 n = d * (1.0 / norm(d));
    const std::vector<double>& before = table.rows.front();
    const std::vector<double>& after = table.rows.back();
    const Vec3 v0 = vec_at(before, vx);
    const Vec3 v1 = vec_at(after, vx);
    out[0].value = -dot(v1, n) / dot(v0, n);
    const Vec3 c0 = contact_velocity(v0, n, vec_at(before, w1x), vec_at(before, w2x));
    const Vec3 c1 = contact_velocity(v1, n, vec_at(after, w1x), vec_at(after, w2x));
    if (norm(c0) > 1e-9 * norm(v0)) out[1].value = dot(c1, c0) / dot(c0, c0);
    const std::vector<std::size_t> slot = slots_by_id(sim.particles(), 2);
    const bool interacting = pair_holds_history(sim, slot[0], slot[1]);
    const double closing = after[normal_speed];
    if (interacting) {
      if (std::abs(closing) < rest_fraction_ * pair_.impact_speed) {
        out[2].text = "agglomerated";
        out[0].value = 0.0;
      }
    } else if (closing <= 0.0) {
      out[2].text = "rebound";
    }
    return out;
  }

  void plot(const AnalysisTable& table, const std::vector<AnalysisResult>& results,
            const std::filesystem::path& dir, const PlotOptions& options) const override {
    plot_time_series(
        table,
        {{normal_speed, "approach speed along the line of centres", 1.0},
         {tangential_speed, "tangential speed of the contact points", 1.0}},
        "relative speed (m/s)",
        fmt::format("oblique impact at {:.1f} deg, {:.3g} m/s: e_n = {:.3f}, e_t = {:.3f} ({})",
                    pair_.impact_angle * 180.0 / pi, pair_.impact_speed, results.at(0).value,
                    results.at(1).value, results.at(2).text),
        dir, std::string{kind()}, options);
  }

 private:
  /// Relative velocity of the contact points in the tangent plane (n from 1 to 2).
  [[nodiscard]] Vec3 contact_velocity(const Vec3& v, const Vec3& n, const Vec3& w1,
                                      const Vec3& w2) const {
    return v - n * dot(v, n) + cross(w1 * pair_.radius + w2 * pair_.radius, n);
  }

  PairLayout pair_;
  double rest_fraction_;
};

}  // namespace

std::shared_ptr<const ScenarioAnalysis> read_restitution_analysis(TomlTableReader& r,
                                                                  const ScenarioSpec& s) {
  const InsertionGroup& g = only_group(r, s, InsertionGroup::Method::pair, "pair");
  const double rest = r.real("rest_fraction", 0.02, {0.0, 1.0, false, true},
                             "- (relative normal speed / impact speed below which a pair that "
                             "still interacts counts as agglomerated)");
  return std::make_shared<RestitutionAnalysis>(g.pair, rest);
}

}  // namespace pendular
