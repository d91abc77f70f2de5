#pragma once
// Figures of the measurement workflow, drawn like plot.hpp's (gnuplot script and data beside the
// PNG and SVG):
//  - one analysed record in the style of the paper's Fig. 3: measured displacements of both
//    spheres against the time from the collision, with the fitted lines and windows;
//  - the measured e against St of a batch, with error bars (rebound filled, agglomerate open);
//  - a fit: the measured points and each fitted model's e(St) curve.
#include <filesystem>
#include <vector>

#include "pendular/experiments/model_fit.hpp"
#include "pendular/experiments/track_analysis.hpp"
#include "pendular/io/plot_support.hpp"

namespace pendular {

PlotFiles plot_track_analysis(const Tracks& tracks, const TrackAnalysis& analysis,
                              const std::filesystem::path& png, const std::filesystem::path& svg,
                              const PlotOptions& options = {});

/// e against St (log axis); against the approach speed if some record has no St.
PlotFiles plot_measurements(const std::vector<TrackAnalysis>& analyses,
                            const std::filesystem::path& png, const std::filesystem::path& svg,
                            const PlotOptions& options = {});

/// The measured points with error bars and the fitted curves, best model first.
PlotFiles plot_fit(const std::vector<Measurement>& data, const std::vector<ModelFit>& fits,
                   const std::filesystem::path& png, const std::filesystem::path& svg,
                   const PlotOptions& options = {});

/// "P_GT = 7.82e+06 Pa" style label of a fitted parameter.
std::string parameter_label(const ParameterFit& p);

}  // namespace pendular
