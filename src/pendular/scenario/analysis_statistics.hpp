#pragma once
// Statistics shared by the scenario analyses: an ordinary least-squares line, the mean and
// standard deviation of a sample, and a result looked up by name.
#include <cmath>
#include <cstddef>
#include <limits>
#include <string_view>
#include <vector>

#include "pendular/scenario/analysis.hpp"

namespace pendular::analysis_support {

struct Line {
  double intercept = std::numeric_limits<double>::quiet_NaN();
  double slope = std::numeric_limits<double>::quiet_NaN();
  std::size_t points = 0;
};

/// y = intercept + slope x by least squares; NaN with fewer than two distinct x.
inline Line fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  Line l;
  l.points = x.size();
  if (x.size() < 2) return l;
  double mx = 0.0;
  double my = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    mx += x[k];
    my += y[k];
  }
  mx /= static_cast<double>(x.size());
  my /= static_cast<double>(x.size());
  double sxx = 0.0;
  double sxy = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sxx += (x[k] - mx) * (x[k] - mx);
    sxy += (x[k] - mx) * (y[k] - my);
  }
  if (sxx == 0.0) return l;
  l.slope = sxy / sxx;
  l.intercept = my - l.slope * mx;
  return l;
}

struct MeanStd {
  double mean = std::numeric_limits<double>::quiet_NaN();
  double std = std::numeric_limits<double>::quiet_NaN();  ///< sample standard deviation
  std::size_t count = 0;
};

/// Mean and sample standard deviation of the finite values.
inline MeanStd mean_std(const std::vector<double>& v) {
  MeanStd m;
  double sum = 0.0;
  for (const double x : v) {
    if (!std::isfinite(x)) continue;
    sum += x;
    ++m.count;
  }
  if (m.count == 0) return m;
  m.mean = sum / static_cast<double>(m.count);
  double sq = 0.0;
  for (const double x : v)
    if (std::isfinite(x)) sq += (x - m.mean) * (x - m.mean);
  m.std = m.count > 1 ? std::sqrt(sq / static_cast<double>(m.count - 1)) : 0.0;
  return m;
}

/// The value of the result named `name`; NaN if there is none.
inline double result_value(const std::vector<AnalysisResult>& results, std::string_view name) {
  for (const AnalysisResult& r : results)
    if (r.name == name) return r.value;
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace pendular::analysis_support
