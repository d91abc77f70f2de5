#pragma once
// The gnuplot building blocks of every figure (the paper's in reports/plot.hpp, the track
// analysis and fit figures, the scenario analyses'), so that they look the same: whether gnuplot
// is there, the palette and line styles, the script's opening and closing (PNG then SVG, cairo
// where available), grid style, log-axis tics, and rendering (script and data written beside the
// image, images renamed into place on success).
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace pendular {

struct PlotOptions {
  std::string gnuplot = "gnuplot";  ///< program to run: a name looked up on PATH, or a path
  int width = 0;                    ///< px, with `height`; 0: the figure's own size
  int height = 0;                   ///< px
  double scale = 1.0;  ///< size, fonts and lines together (2: a figure for print, as 2x DPI)
};

/// What a plot wrote.
struct PlotFiles {
  std::filesystem::path script;  ///< DIR/STEM.gp
  std::filesystem::path data;    ///< DIR/STEM.dat
  std::filesystem::path png;
  std::filesystem::path svg;
};

/// True if `program` is an executable on PATH (or, containing a '/', an executable path).
bool gnuplot_available(const std::string& program = "gnuplot");

}  // namespace pendular

namespace pendular::plot_support {

/// The i-th colour of the (colour-blind safe) palette, "#RRGGBB", cycling.
std::string_view palette_colour(std::size_t i);

/// A gnuplot single-quoted string literal (file names; text is gp_text's).
std::string gp_quote(std::string_view s);
/// Text for a title, label, legend entry or tic as it reads: the terminals use enhanced text
/// (subscripts, Greek letters in the figures' own labels), so its control characters
/// (_ ^ { } @ & ~ and the backslash) are escaped.
std::string gp_text(std::string_view s);

/// `set style line 1..n` in the palette's colours and point types.
std::string line_styles(std::size_t n);

/// The script's opening: provenance, output names and the PNG/SVG loop; close it with
/// close_outputs().
std::string open_outputs(std::string_view what, const std::filesystem::path& script,
                         const std::filesystem::path& png, const std::filesystem::path& svg,
                         int width, int height);
std::string close_outputs();

/// Solid light-grey grid lines on the given tics ("xtics ytics mxtics").
std::string grid_style(std::string_view tics);

/// The 1-2-5 values within [lo, hi], for labelled tics on a log axis.
std::vector<std::string> log_tics(double lo, double hi);

/// Keeps at most `limit` of the indices [begin, end), evenly strided, always the last.
void decimate(std::vector<std::size_t>& keep, std::size_t begin, std::size_t end,
              std::size_t limit);

/// PNG.gp and PNG.dat beside the PNG.
PlotFiles files_for(const std::filesystem::path& png, const std::filesystem::path& svg);

/// Writes script and data, runs gnuplot on the script (images under temporary names), renames the
/// images into place. Throws RuntimeFailure if gnuplot is missing or fails.
void render(const PlotOptions& options, const PlotFiles& files, const std::string& script_text,
            const std::string& data_text);

}  // namespace pendular::plot_support
