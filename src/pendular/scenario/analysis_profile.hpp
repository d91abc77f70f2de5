#pragma once
// [analysis] kind = "profile": averages over a box region, resolved in `bins` slabs along one
// coordinate axis (bins = 1: the region average). Per slab: the packing fraction (each sphere's
// exact volume inside the slab, over the slab's volume), the mass-weighted mean velocity, the
// mean coordination (solid contacts and bridges per particle) and the liquid content (film
// liquid over solid volume) of the particles whose centres are in it. Results: each
// quantity's mean over the region and the samples from average_from of the run on; the
// time-averaged profiles are plotted against the position.
#include <memory>

#include "pendular/core/vec3.hpp"
#include "pendular/scenario/analysis.hpp"

namespace pendular {

struct ProfileSettings {
  Vec3 lo;       ///< m, the region's corner
  Vec3 hi;       ///< m
  int axis = 2;  ///< 0, 1, 2: x, y, z
  int bins = 10;
  double average_from = 0.5;  ///< of the final time
};

class ProfileAnalysis final : public ScenarioAnalysis {
 public:
  explicit ProfileAnalysis(ProfileSettings s) : settings_(s) {}
  [[nodiscard]] std::string_view kind() const override { return "profile"; }
  [[nodiscard]] std::vector<std::string> columns() const override;
  [[nodiscard]] std::vector<double> sample(const FlowSimulation& sim) const override;
  [[nodiscard]] std::vector<AnalysisResult> results(const AnalysisTable& table,
                                                    const FlowSimulation& sim) const override;
  void plot(const AnalysisTable& table, const std::vector<AnalysisResult>& results,
            const std::filesystem::path& dir, const PlotOptions& options) const override;

 private:
  ProfileSettings settings_;
};

/// Reads the kind's keys: lo, hi (default: the domain), axis ("x", "y", "z"; default "z"),
/// bins, average_from.
std::shared_ptr<const ScenarioAnalysis> read_profile(TomlTableReader& r, const ScenarioSpec& s);

/// The volume of a sphere (centre c, radius r) between the planes u = a and u = b along one
/// axis (m^3), exactly: pi times the integral of r^2 - (u - c)^2 over the overlap.
double sphere_slab_volume(double c, double r, double a, double b) noexcept;

}  // namespace pendular
