#pragma once
// The critical Stokes number of each case × model of a sweep (`sweep --critical`): the St
// below which the spheres agglomerate and above which they rebound, found by bisection in
// log St between the grid's highest agglomerating and lowest rebounding point, to a relative
// tolerance.
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "pendular/experiments/sweep.hpp"

namespace pendular {

struct SweepCriticalStokes {
  std::string case_name;
  std::string model;
  /// The last St found to agglomerate and the first found to rebound (the critical St lies
  /// between; NaN where the grid had no such point).
  double lower = 0.0;
  double upper = 0.0;
  std::size_t collisions = 0;  ///< run by the bisection, beyond the grid
  /// Why there is no bracket (the grid has no rebound, or no agglomerate below it), or why it
  /// is wider than the tolerance (an undecided collision); "" otherwise.
  std::string note;

  /// The geometric mean of the bracket; NaN without one.
  [[nodiscard]] double critical() const noexcept { return std::sqrt(lower * upper); }
};

/// For every case × model of `grid` (the sweep's points, wet ones with St), bisects
/// geometrically until upper / lower - 1 <= `tolerance`; the collisions run on `threads`
/// threads, one case × model per thread. An undecided collision ends that bisection (its note
/// says so). Throws InputError for a case without St (no viscosity).
std::vector<SweepCriticalStokes> find_critical_stokes(const std::vector<SweepCase>& cases,
                                                      const std::vector<SweepPoint>& grid,
                                                      double tolerance, bool allow_unsafe_time_step,
                                                      unsigned threads);

/// The table `critical.csv`: case,model,critical_stokes (the geometric mean of the bracket),
/// lower_stokes,upper_stokes,collisions,note.
std::string critical_stokes_csv(const std::vector<SweepCriticalStokes>& found);

}  // namespace pendular
