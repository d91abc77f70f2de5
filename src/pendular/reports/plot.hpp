#pragma once
// The paper's figures through gnuplot: each plot writes a gnuplot script and the data it reads
// next to the PNG (so a user can tweak and re-run it: `cd DIR && gnuplot fig4.gp`), then runs
// gnuplot on it. The script picks the cairo PNG terminal where gnuplot has it and libgd's `png`
// otherwise, and writes an SVG as well. Images are written atomically (temporary name, renamed on
// success). The gnuplot plumbing they share with the other figures is plot_support.hpp.
#include <filesystem>
#include <string>
#include <vector>

#include "pendular/experiments/sweep_critical.hpp"
#include "pendular/io/plot_support.hpp"

namespace pendular {

/// The paper's Fig. 4 from a sweep.csv: restitution e (0 to 1) against St (log axis), one panel
/// per case, one line with points per model. Without Stokes numbers (a dry sweep) the x axis is
/// the impact speed (linear). Undecided runs are left out. Throws InputError for an unreadable
/// table and RuntimeFailure if gnuplot is missing or fails.
/// `critical`, where given (`sweep --critical`), draws each model's critical St as a dashed
/// vertical line in its colour.
PlotFiles plot_sweep(const std::filesystem::path& csv, const std::filesystem::path& png,
                     const std::filesystem::path& svg, const PlotOptions& options = {},
                     const std::vector<SweepCriticalStokes>& critical = {});

/// One trajectory CSV (`pendular collide --trajectory`) and its legend label; an empty label is
/// the file's model.name if it records one, else the file stem.
struct TrajectorySeries {
  std::filesystem::path csv;
  std::string label;
};

/// The paper's Fig. 3: displacement x - x(t = 0) of both spheres (mm) against the time since the
/// films touched (ms); sphere 1 solid, sphere 2 dashed, one colour per series.
/// `caption` names the case and its St in the title (empty: a generic title).
PlotFiles plot_trajectories(const std::vector<TrajectorySeries>& series,
                            const std::filesystem::path& png, const std::filesystem::path& svg,
                            const PlotOptions& options = {}, const std::string& caption = {});

}  // namespace pendular
