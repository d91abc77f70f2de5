#pragma once
// The figure size options that every command drawing a figure shares: --plot-size WxH (px) and
// --plot-scale S (size, fonts and lines together, as a higher DPI would).
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <string>

#include "pendular/core/error.hpp"
#include "pendular/io/plot_support.hpp"

namespace pendular::cli {

struct PlotSizeArgs {
  std::string size;  ///< "WxH", empty: the figure's own
  double scale = 1.0;

  void add_to(CLI::App& app) {
    app.add_option("--plot-size", size, "figure size WxH in px (default: the figure's own)")
        ->check([](const std::string& text) -> std::string {
          int w = 0;
          int h = 0;
          char x = 0;
          char rest = 0;
          const int n = std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &rest);
          if (n != 3 || (x != 'x' && x != 'X') || w < 100 || h < 100 || w > 20000 || h > 20000)
            return "expected WxH in px, each 100 to 20000, e.g. 1600x900";
          return "";
        });
    app.add_option("--plot-scale", scale,
                   "scale the figure's size, fonts and lines together (2: for print)")
        ->check(CLI::Range(0.25, 8.0))
        ->capture_default_str();
  }

  [[nodiscard]] PlotOptions options() const {
    PlotOptions o;
    if (!size.empty()) {
      char x = 0;
      std::sscanf(size.c_str(), "%d%c%d", &o.width, &x, &o.height);
    }
    o.scale = scale;
    return o;
  }
};

}  // namespace pendular::cli
