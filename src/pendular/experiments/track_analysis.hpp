#pragma once
// Measured collisions: the tracked positions of the two spheres of a Stokes' cradle over time
// (the per-frame export of a particle-tracking tool) turned into the quantities the paper reports
// — v1i, v1f, v2f, e and St, each with its standard error, and the outcome.
//
// The method (docs/workflow.md):
//  1. Orientation: positions are projected on the axis from sphere 1 toward sphere 2, so the
//     striker moves in +x whichever way the camera saw it.
//  2. The collision instant is where the relative acceleration peaks. At 5000 fps and 0.1 mm
//     noise a finite-difference acceleration is pure noise, so it is located as the knot of the
//     best continuous two-segment fit of the separation x2 - x1 (an acceleration concentrated at
//     one instant), which uses every frame. No significant knot (F test) is "no visible
//     collision".
//  3. Fit windows: everything before and after the knot, less a guard; each window is shortened
//     from the collision side while a quadratic term is significant for either sphere (the
//     spheres still interact: lubrication, a stretching bridge), so that the straight lines fit
//     free flight only. Windows may be given instead.
//  4. Velocities: least-squares lines (GSL) per sphere and window; their standard errors use the
//     noise pooled over all four windows' residuals.
//  5. e = (v2f - v1f)/(v1i - v2i) (= the paper's (v2f - v1f)/v1i when sphere 2 starts at rest),
//     with first-order error propagation; St = m_eff u0 /(6 pi mu r_eff^2) with u0 = v1i - v2i.
//     Outcome: rebound if v2f - v1f exceeds `significance` (2) standard errors, else agglomerate.
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pendular/experiments/collision.hpp"

namespace pendular {

/// Tracked positions of both spheres along the line of centres, in SI units.
struct Tracks {
  std::string source;             ///< the file, as messages name it
  std::vector<double> t;          ///< s, strictly increasing
  std::vector<double> x1;         ///< m, sphere 1 (the striker)
  std::vector<double> x2;         ///< m, sphere 2 (the target, initially at rest)
  std::vector<std::size_t> line;  ///< file line of each frame (for messages); may be empty
  std::string time_unit = "s";    ///< the unit the file used (for the report)
  std::string length_unit = "m";
  std::vector<std::string> comments;  ///< the file's comment lines
};

/// The fewest frames a record, and each fit window, may have.
inline constexpr std::size_t min_track_frames = 20;
inline constexpr std::size_t min_window_frames = 5;

/// What the Stokes number needs: the pair's effective mass and radius and the liquid viscosity.
struct PairProperties {
  double effective_mass = 0.0;    ///< kg
  double effective_radius = 0.0;  ///< m
  double viscosity = 0.0;         ///< Pa s
};

struct AnalysisOptions {
  /// Fit windows [begin, end] in the file's time axis (s); automatic when absent.
  std::optional<std::pair<double, double>> pre_window;
  std::optional<std::pair<double, double>> post_window;
  /// Collision instant (s, file time axis) instead of the detected one.
  std::optional<double> collision_time;
  /// Automatic windows leave out at least this long (s) on each side of the collision instant,
  /// and at least 2 frames: the films touch about 1 ms before the peak acceleration and separate
  /// about 1 ms after it in the paper's collisions (its Fig. 3), and there the deceleration is
  /// too small to see in one window's curvature yet large enough to bias v1i.
  double guard = 1.5e-3;
  /// Rebound if v2f - v1f > significance x its standard error.
  double significance = 2.0;
  /// A window's quadratic term counts as significant (the window is shortened) above this z.
  double curvature_z = 2.5;
  /// The two-segment fit must beat one straight line by this F statistic to count as a collision.
  double detection_f = 25.0;
  std::optional<PairProperties> pair;
};

/// A value and its standard error.
struct Estimate {
  double value = 0.0;
  double error = 0.0;
};

/// One straight-line fit of one sphere on one window.
struct LineFit {
  std::size_t first = 0;  ///< first frame
  std::size_t count = 0;  ///< frames
  double t_begin = 0.0;   ///< s
  double t_end = 0.0;     ///< s
  double slope = 0.0;     ///< m/s
  double slope_error = 0.0;
  double intercept = 0.0;    ///< m at t = 0 of the file's axis (projected, see `direction`)
  double curvature_z = 0.0;  ///< |quadratic term| / its standard error on the window
  [[nodiscard]] double at(double time) const noexcept { return intercept + slope * time; }
};

struct TrackAnalysis {
  std::string source;
  std::size_t frames = 0;
  double frame_interval = 0.0;  ///< s, median
  double direction = 1.0;       ///< +1 if sphere 2 lies at larger x than sphere 1, else -1
  double collision_time = 0.0;  ///< s, file time axis
  bool collision_given = false;
  double detection_f = 0.0;          ///< F statistic of the knot against one straight line
  double noise = 0.0;                ///< m, position noise from the pooled line residuals
  LineFit pre1, pre2, post1, post2;  ///< sphere 1/2 before/after; positions projected
  bool pre_window_given = false;
  bool post_window_given = false;
  Estimate v1_initial, v2_initial, v1_final, v2_final;  ///< m/s along the axis 1 -> 2
  Estimate approach_speed;                              ///< u0 = v1i - v2i
  Estimate separation_speed;                            ///< v2f - v1f
  Estimate restitution;                                 ///< (v2f - v1f) / u0
  std::optional<Estimate> stokes;
  CollisionOutcome outcome = CollisionOutcome::undecided;
  std::vector<std::string> warnings;
};

/// Analyses one record. Throws InputError naming the file for records that cannot give a
/// trustworthy e: too few frames, no visible collision, the collision too close to either end,
/// windows with too few frames or on the wrong side of the collision, sphere 1 not approaching,
/// the spheres still approaching each other after the collision.
TrackAnalysis analyze_tracks(const Tracks& tracks, const AnalysisOptions& options = {});

/// The linear regression behind the velocities (GSL's gsl_fit_linear): slope, intercept and the
/// slope's standard error for noise `sigma` (sigma <= 0: from the fit's own residuals).
LineFit fit_line(const std::vector<double>& t, const std::vector<double>& x, std::size_t first,
                 std::size_t count, double sigma = 0.0);

}  // namespace pendular
