#include "pendular/experiments/track_analysis.hpp"

#include <fmt/format.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_fit.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit.h>
#include <gsl/gsl_vector.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>

#include "pendular/core/constants.hpp"
#include "pendular/core/error.hpp"

namespace pendular {

namespace {

/// Positions cannot be known better than this (m): keeps the curvature test finite on
/// noise-free synthetic records.
constexpr double noise_floor = 1e-9;

void quiet_gsl() {
  static std::once_flag once;
  std::call_once(once, [] { gsl_set_error_handler_off(); });
}

[[noreturn]] void fail(const Tracks& tr, std::string_view what) {
  throw InputError(fmt::format("{}: error: {}", tr.source, what));
}

std::string ms(double seconds) {
  return fmt::format("{:.2f} ms", seconds * 1e3);
}

struct GslMatrix {
  explicit GslMatrix(std::size_t r, std::size_t c) : m(gsl_matrix_alloc(r, c)) {}
  ~GslMatrix() { gsl_matrix_free(m); }
  GslMatrix(const GslMatrix&) = delete;
  GslMatrix& operator=(const GslMatrix&) = delete;
  gsl_matrix* m;
};
struct GslVector {
  explicit GslVector(std::size_t n) : v(gsl_vector_alloc(n)) {}
  ~GslVector() { gsl_vector_free(v); }
  GslVector(const GslVector&) = delete;
  GslVector& operator=(const GslVector&) = delete;
  gsl_vector* v;
};

/// |quadratic coefficient| / its standard error for x(t) on [first, first + count).
double curvature_z(const std::vector<double>& t, const std::vector<double>& x, std::size_t first,
                   std::size_t count) {
  if (count < 5) return 0.0;
  const double t0 = 0.5 * (t[first] + t[first + count - 1]);
  const double half = std::max(0.5 * (t[first + count - 1] - t[first]), 1e-300);
  double x0 = 0.0;
  for (std::size_t k = 0; k < count; ++k) x0 += x[first + k];
  x0 /= static_cast<double>(count);
  GslMatrix design(count, 3);
  GslVector y(count);
  GslVector c(3);
  GslMatrix cov(3, 3);  // not used: its scale is recomputed below with the noise floor
  for (std::size_t k = 0; k < count; ++k) {
    const double tau = (t[first + k] - t0) / half;
    gsl_matrix_set(design.m, k, 0, 1.0);
    gsl_matrix_set(design.m, k, 1, tau);
    gsl_matrix_set(design.m, k, 2, tau * tau);
    gsl_vector_set(y.v, k, x[first + k] - x0);
  }
  const std::unique_ptr<gsl_multifit_linear_workspace, decltype(&gsl_multifit_linear_free)> work(
      gsl_multifit_linear_alloc(count, 3), &gsl_multifit_linear_free);
  double chisq = 0.0;
  if (gsl_multifit_linear(design.m, y.v, c.v, cov.m, &chisq, work.get()) != GSL_SUCCESS) return 0.0;
  // var(c2) = s^2 [(X'X)^-1]_22, and [(X'X)^-1]_22 = 1 / (the residual sum of squares of tau^2
  // regressed on 1 and tau); s^2 = chisq / (n - 3), kept above the noise floor.
  std::vector<double> tau(count);
  std::vector<double> tau2(count);
  for (std::size_t k = 0; k < count; ++k) {
    tau[k] = gsl_matrix_get(design.m, k, 1);
    tau2[k] = tau[k] * tau[k];
  }
  double a0 = 0.0;
  double a1 = 0.0;
  double c00 = 0.0;
  double c01 = 0.0;
  double c11 = 0.0;
  double rss = 0.0;
  gsl_fit_linear(tau.data(), 1, tau2.data(), 1, count, &a0, &a1, &c00, &c01, &c11, &rss);
  if (!(rss > 0.0)) return 0.0;
  const double s2 = std::max(chisq / static_cast<double>(count - 3), noise_floor * noise_floor);
  return std::abs(gsl_vector_get(c.v, 2)) / std::sqrt(s2 / rss);
}

/// Residual sum of squares of a straight line on a window.
double line_sse(const std::vector<double>& t, const std::vector<double>& x, const LineFit& f) {
  double sse = 0.0;
  for (std::size_t k = f.first; k < f.first + f.count; ++k) sse += std::pow(x[k] - f.at(t[k]), 2);
  return sse;
}

/// The standard error of a line's slope for position noise `sigma`: sigma / sqrt(Sxx).
double slope_error(const std::vector<double>& t, const LineFit& f, double sigma) {
  double mean = 0.0;
  for (std::size_t k = f.first; k < f.first + f.count; ++k) mean += t[k];
  mean /= static_cast<double>(f.count);
  double sxx = 0.0;
  for (std::size_t k = f.first; k < f.first + f.count; ++k) sxx += std::pow(t[k] - mean, 2);
  return sigma / std::sqrt(sxx);
}

/// The best continuous two-segment fit r = a + b t + c max(0, t - knot): its knot time, SSE and
/// the kink c, and the SSE of one straight line. Knots range over [t[lo], t[hi]].
struct KnotFit {
  double knot = 0.0;
  double sse = 0.0;
  double kink = 0.0;  ///< slope after minus slope before, in units of r per unit of t
  double line_sse = 0.0;
};

KnotFit fit_knot(const std::vector<double>& t, const std::vector<double>& r, std::size_t lo,
                 std::size_t hi) {
  const std::size_t n = t.size();
  const double t_mean = 0.5 * (t.front() + t.back());
  const double t_scale = std::max(t.back() - t.front(), 1e-300);
  double r_mean = 0.0;
  for (const double v : r) r_mean += v;
  r_mean /= static_cast<double>(n);
  double r_scale = 0.0;
  for (const double v : r) r_scale = std::max(r_scale, std::abs(v - r_mean));
  if (r_scale == 0.0) r_scale = 1.0;
  std::vector<double> tau(n);
  std::vector<double> y(n);
  for (std::size_t k = 0; k < n; ++k) {
    tau[k] = (t[k] - t_mean) / t_scale;
    y[k] = (r[k] - r_mean) / r_scale;
  }
  // Suffix sums over k >= j.
  std::vector<std::array<double, 5>> tail(n + 1, {0, 0, 0, 0, 0});  // m, S1, S2, s_y, s_ty
  for (std::size_t k = n; k-- > 0;) {
    tail[k] = tail[k + 1];
    tail[k][0] += 1.0;
    tail[k][1] += tau[k];
    tail[k][2] += tau[k] * tau[k];
    tail[k][3] += y[k];
    tail[k][4] += tau[k] * y[k];
  }
  const double s_n = tail[0][0];
  const double s_t = tail[0][1];
  const double s_tt = tail[0][2];
  const double s_y = tail[0][3];
  const double s_ty = tail[0][4];
  double s_yy = 0.0;
  for (const double v : y) s_yy += v * v;
  // One straight line.
  const double det2 = s_n * s_tt - s_t * s_t;
  const double b_line = (s_n * s_ty - s_t * s_y) / det2;
  const double a_line = (s_y - b_line * s_t) / s_n;
  const double sse_line = std::max(0.0, s_yy - a_line * s_y - b_line * s_ty);

  // SSE and kink for a knot at (scaled) time c with tail starting at frame j.
  const auto evaluate = [&](double c, std::size_t j, double* kink) {
    const auto& s = tail[j];
    const double sz = s[1] - s[0] * c;
    const double szz = s[2] - 2.0 * c * s[1] + s[0] * c * c;
    const double stz = s[2] - c * s[1];
    const double szy = s[4] - c * s[3];
    // Solve [[s_n, s_t, sz], [s_t, s_tt, stz], [sz, stz, szz]] beta = [s_y, s_ty, szy] (Cramer).
    const std::array<std::array<double, 3>, 3> a = {
        {{s_n, s_t, sz}, {s_t, s_tt, stz}, {sz, stz, szz}}};
    const std::array<double, 3> b = {s_y, s_ty, szy};
    const auto det3 = [](const std::array<std::array<double, 3>, 3>& m) {
      return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
             m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
             m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    };
    const double d = det3(a);
    if (!(std::abs(d) > 1e-300)) return std::numeric_limits<double>::infinity();
    std::array<double, 3> beta{};
    for (std::size_t col = 0; col < 3; ++col) {
      auto m = a;
      for (std::size_t row = 0; row < 3; ++row) m[row][col] = b[row];
      beta[col] = det3(m) / d;
    }
    if (kink != nullptr) *kink = beta[2];
    return std::max(0.0, s_yy - beta[0] * b[0] - beta[1] * b[1] - beta[2] * b[2]);
  };

  std::size_t best_j = lo;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t j = lo; j <= hi; ++j) {
    const double sse = evaluate(tau[j], j, nullptr);
    if (sse < best) {
      best = sse;
      best_j = j;
    }
  }
  // Refine between the neighbouring frames.
  double best_c = tau[best_j];
  const double c_lo = tau[best_j > lo ? best_j - 1 : best_j];
  const double c_hi = tau[best_j < hi ? best_j + 1 : best_j];
  constexpr int sub = 40;
  for (int i = 0; i <= sub; ++i) {
    const double c = c_lo + (c_hi - c_lo) * i / sub;
    const auto j =
        static_cast<std::size_t>(std::lower_bound(tau.begin(), tau.end(), c) - tau.begin());
    const double sse = evaluate(c, std::min(j, n - 1), nullptr);
    if (sse < best) {
      best = sse;
      best_c = c;
    }
  }
  KnotFit k;
  const auto j =
      static_cast<std::size_t>(std::lower_bound(tau.begin(), tau.end(), best_c) - tau.begin());
  double kink = 0.0;
  k.sse = evaluate(best_c, std::min(j, n - 1), &kink) * r_scale * r_scale;
  k.kink = kink * r_scale / t_scale;
  k.knot = t_mean + best_c * t_scale;
  k.line_sse = sse_line * r_scale * r_scale;
  return k;
}

/// Frames [first, first + count) with begin <= t <= end.
std::pair<std::size_t, std::size_t> frames_within(const std::vector<double>& t, double begin,
                                                  double end) {
  const auto a = std::lower_bound(t.begin(), t.end(), begin);
  const auto b = std::upper_bound(t.begin(), t.end(), end);
  const auto first = static_cast<std::size_t>(a - t.begin());
  return {first, b > a ? static_cast<std::size_t>(b - a) : 0};
}

Estimate difference(const Estimate& a, const Estimate& b) {
  return {a.value - b.value, std::hypot(a.error, b.error)};
}

}  // namespace

LineFit fit_line(const std::vector<double>& t, const std::vector<double>& x, std::size_t first,
                 std::size_t count, double sigma) {
  quiet_gsl();
  LineFit f;
  f.first = first;
  f.count = count;
  if (count < 2) return f;
  f.t_begin = t[first];
  f.t_end = t[first + count - 1];
  const double t0 = 0.5 * (f.t_begin + f.t_end);
  std::vector<double> tc(count);
  double sxx = 0.0;
  double tbar = 0.0;
  for (std::size_t k = 0; k < count; ++k) tbar += t[first + k] - t0;
  tbar /= static_cast<double>(count);
  for (std::size_t k = 0; k < count; ++k) {
    tc[k] = t[first + k] - t0;
    sxx += std::pow(tc[k] - tbar, 2);
  }
  double c0 = 0.0;
  double c1 = 0.0;
  double cov00 = 0.0;
  double cov01 = 0.0;
  double cov11 = 0.0;
  double sumsq = 0.0;
  gsl_fit_linear(tc.data(), 1, x.data() + first, 1, count, &c0, &c1, &cov00, &cov01, &cov11,
                 &sumsq);
  f.slope = c1;
  f.intercept = c0 - c1 * t0;
  f.slope_error = sigma > 0.0 ? sigma / std::sqrt(sxx) : std::sqrt(std::max(cov11, 0.0));
  f.curvature_z = curvature_z(t, x, first, count);
  return f;
}

TrackAnalysis analyze_tracks(const Tracks& tr, const AnalysisOptions& opt) {
  quiet_gsl();
  const std::size_t n = tr.t.size();
  if (tr.x1.size() != n || tr.x2.size() != n)
    throw std::logic_error("analyze_tracks: t, x1 and x2 differ in length");
  if (n < min_track_frames) {
    fail(tr, fmt::format("only {} frame{}; a record needs at least {} (free flight before and "
                         "after the collision)",
                         n, n == 1 ? "" : "s", min_track_frames));
  }
  for (std::size_t k = 1; k < n; ++k) {
    if (!(tr.t[k] > tr.t[k - 1])) {
      throw std::logic_error("analyze_tracks: time must increase (the reader checks it)");
    }
  }
  TrackAnalysis a;
  a.source = tr.source;
  a.frames = n;
  {
    std::vector<double> dt(n - 1);
    for (std::size_t k = 1; k < n; ++k) dt[k - 1] = tr.t[k] - tr.t[k - 1];
    std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
    a.frame_interval = dt[dt.size() / 2];
  }

  // 1. Orientation: sphere 2 ahead of sphere 1 along +axis.
  double d0 = 0.0;
  const std::size_t head = std::min<std::size_t>(n, 5);
  for (std::size_t k = 0; k < head; ++k) d0 += tr.x2[k] - tr.x1[k];
  if (d0 == 0.0) fail(tr, "the two tracks coincide at the start; are x1 and x2 the same column?");
  a.direction = d0 > 0.0 ? 1.0 : -1.0;
  std::vector<double> p1(n);
  std::vector<double> p2(n);
  std::vector<double> r(n);
  for (std::size_t k = 0; k < n; ++k) {
    p1[k] = a.direction * tr.x1[k];
    p2[k] = a.direction * tr.x2[k];
    r[k] = p2[k] - p1[k];
  }

  // 2. The collision: knot of the best two-segment fit of the separation.
  const std::size_t lo = min_window_frames;
  const std::size_t hi = n - 1 - min_window_frames;
  const KnotFit knot = fit_knot(tr.t, r, lo, hi);
  const double noise_var = knot.sse / static_cast<double>(n - 3);
  a.detection_f = noise_var > 0.0 ? (knot.line_sse - knot.sse) / noise_var
                                  : std::numeric_limits<double>::infinity();
  if (opt.collision_time) {
    a.collision_time = *opt.collision_time;
    a.collision_given = true;
    if (a.collision_time <= tr.t.front() || a.collision_time >= tr.t.back()) {
      fail(tr, fmt::format("the given collision time {} lies outside the record ({} to {})",
                           ms(a.collision_time), ms(tr.t.front()), ms(tr.t.back())));
    }
  } else {
    if (!(a.detection_f >= opt.detection_f) || !(knot.kink > 0.0)) {
      fail(tr,
           fmt::format(
               "no visible collision: the separation x2 - x1 follows one straight line "
               "within the noise (two segments improve the fit by F = {:.3g}, {} needed){}",
               a.detection_f, opt.detection_f,
               knot.kink > 0.0 ? "" : "; nor does the separation turn from closing to opening"));
    }
    a.collision_time = knot.knot;
    const auto at = static_cast<std::size_t>(std::lower_bound(tr.t.begin(), tr.t.end(), knot.knot) -
                                             tr.t.begin());
    if (at <= lo || at >= hi) {
      fail(tr, fmt::format("the collision at {} lies within {} frames of the {} of the record; "
                           "the fits need free flight on both sides",
                           ms(knot.knot), min_window_frames, at <= lo ? "start" : "end"));
    }
  }
  const auto c_index = static_cast<std::size_t>(
      std::lower_bound(tr.t.begin(), tr.t.end(), a.collision_time) - tr.t.begin());

  // 3. Windows.
  // Frames left out on each side of the knot: at least 2, and at least opt.guard.
  const std::size_t guard_pre = std::max<std::size_t>(
      2, static_cast<std::size_t>(
             std::lower_bound(tr.t.begin(), tr.t.end(), a.collision_time) -
             std::lower_bound(tr.t.begin(), tr.t.end(), a.collision_time - opt.guard)));
  const std::size_t guard_post = std::max<std::size_t>(
      2, static_cast<std::size_t>(
             std::upper_bound(tr.t.begin(), tr.t.end(), a.collision_time + opt.guard) -
             std::lower_bound(tr.t.begin(), tr.t.end(), a.collision_time)));
  std::size_t pre_first = 0;
  std::size_t pre_count = 0;
  std::size_t post_first = 0;
  std::size_t post_count = 0;
  const auto check_window = [&](std::string_view which, std::size_t count, double begin,
                                double end) {
    if (count < min_window_frames) {
      fail(tr, fmt::format("the {} window {} to {} holds {} frame{}; it needs at least {}", which,
                           ms(begin), ms(end), count, count == 1 ? "" : "s", min_window_frames));
    }
  };
  if (opt.pre_window) {
    const auto [b, e] = *opt.pre_window;
    std::tie(pre_first, pre_count) = frames_within(tr.t, b, e);
    check_window("pre-collision", pre_count, b, e);
    if (tr.t[pre_first + pre_count - 1] >= a.collision_time) {
      fail(tr, fmt::format("the pre-collision window {} to {} reaches past the collision at {}",
                           ms(b), ms(e), ms(a.collision_time)));
    }
  } else {
    pre_count = c_index > guard_pre ? c_index - guard_pre : 0;
    check_window("pre-collision", pre_count, tr.t.front(), tr.t[c_index]);
  }
  if (opt.post_window) {
    const auto [b, e] = *opt.post_window;
    std::tie(post_first, post_count) = frames_within(tr.t, b, e);
    check_window("post-collision", post_count, b, e);
    if (tr.t[post_first] <= a.collision_time) {
      fail(tr, fmt::format("the post-collision window {} to {} starts before the collision at {}",
                           ms(b), ms(e), ms(a.collision_time)));
    }
  } else {
    post_first = std::min(n, c_index + guard_post);
    post_count = n - post_first;
    check_window("post-collision", post_count, tr.t[std::min(c_index, n - 1)], tr.t.back());
  }
  a.pre_window_given = opt.pre_window.has_value();
  a.post_window_given = opt.post_window.has_value();

  // Shorten automatic windows from the collision side while either sphere curves, or its
  // velocity on the third of the window nearest the collision differs from that on the rest.
  const auto curved = [&](std::size_t first, std::size_t count, bool collision_at_end) {
    for (const std::vector<double>* p : {&p1, &p2}) {
      if (curvature_z(tr.t, *p, first, count) > opt.curvature_z) return true;
      if (count >= 3 * min_window_frames) {
        const std::size_t near = count / 3;
        const LineFit a_near =
            fit_line(tr.t, *p, collision_at_end ? first + count - near : first, near);
        const LineFit a_far =
            fit_line(tr.t, *p, collision_at_end ? first : first + near, count - near);
        const double z = std::abs(a_near.slope - a_far.slope) /
                         std::hypot(a_near.slope_error, a_far.slope_error);
        if (z > opt.curvature_z) return true;
      }
    }
    return false;
  };
  if (!opt.pre_window) {
    while (pre_count > min_window_frames && curved(pre_first, pre_count, true)) {
      pre_count -=
          std::min(pre_count - min_window_frames, std::max<std::size_t>(1, pre_count / 10));
    }
  }
  if (!opt.post_window) {
    while (post_count > min_window_frames && curved(post_first, post_count, false)) {
      const std::size_t cut =
          std::min(post_count - min_window_frames, std::max<std::size_t>(1, post_count / 10));
      post_first += cut;
      post_count -= cut;
    }
  }

  // 4. Lines, pooled noise, velocities.
  a.pre1 = fit_line(tr.t, p1, pre_first, pre_count);
  a.pre2 = fit_line(tr.t, p2, pre_first, pre_count);
  a.post1 = fit_line(tr.t, p1, post_first, post_count);
  a.post2 = fit_line(tr.t, p2, post_first, post_count);
  const double sse = line_sse(tr.t, p1, a.pre1) + line_sse(tr.t, p2, a.pre2) +
                     line_sse(tr.t, p1, a.post1) + line_sse(tr.t, p2, a.post2);
  const auto dof = static_cast<double>(2 * (pre_count - 2) + 2 * (post_count - 2));
  a.noise = std::max(std::sqrt(sse / dof), noise_floor);
  for (LineFit* f : {&a.pre1, &a.pre2, &a.post1, &a.post2})
    f->slope_error = slope_error(tr.t, *f, a.noise);
  a.v1_initial = {a.pre1.slope, a.pre1.slope_error};
  a.v2_initial = {a.pre2.slope, a.pre2.slope_error};
  a.v1_final = {a.post1.slope, a.post1.slope_error};
  a.v2_final = {a.post2.slope, a.post2.slope_error};
  a.approach_speed = difference(a.v1_initial, a.v2_initial);
  a.separation_speed = difference(a.v2_final, a.v1_final);

  if (!(a.approach_speed.value > 3.0 * a.approach_speed.error) || !(a.approach_speed.value > 0.0)) {
    fail(tr, fmt::format("sphere 1 does not approach sphere 2 before the collision: v1i - v2i = "
                         "{:.4g} +- {:.2g} m/s",
                         a.approach_speed.value, a.approach_speed.error));
  }
  // After a collision the spheres separate or move together; still approaching means the
  // detected instant or the windows are wrong (e.g. a collision too weak for the noise).
  if (a.separation_speed.value < -3.0 * a.separation_speed.error) {
    fail(tr, fmt::format(
                 "the spheres still approach each other after the collision found at {} (v2f - "
                 "v1f = {:.4g} +- {:.2g} m/s): the collision is too weak for the noise, or the "
                 "windows are wrong; give the instant (--collision-time) or the windows (--pre, "
                 "--post)",
                 ms(a.collision_time), a.separation_speed.value, a.separation_speed.error));
  }
  // 5. e, St, outcome.
  const double u0 = a.approach_speed.value;
  const double e = a.separation_speed.value / u0;
  a.restitution = {e, std::hypot(a.separation_speed.error / u0, e * a.approach_speed.error / u0)};
  if (opt.pair) {
    const PairProperties& p = *opt.pair;
    const double st = stokes_number(p.effective_mass, u0, p.viscosity, p.effective_radius);
    a.stokes = Estimate{st, st * a.approach_speed.error / u0};
  }
  a.outcome = a.separation_speed.value > opt.significance * a.separation_speed.error
                  ? CollisionOutcome::rebound
                  : CollisionOutcome::agglomerate;

  // Warnings: what the numbers alone would not tell.
  if (std::abs(a.v2_initial.value) > 3.0 * a.v2_initial.error &&
      std::abs(a.v2_initial.value) > 0.05 * u0) {
    a.warnings.push_back(fmt::format(
        "sphere 2 moves before the collision (v2i = {:.4g} +- {:.2g} m/s); e and St use the "
        "relative approach speed v1i - v2i (is sphere 1 the striker?)",
        a.v2_initial.value, a.v2_initial.error));
  }
  for (const auto& [name, f1, f2] : {std::tuple{"pre-collision", &a.pre1, &a.pre2},
                                     std::tuple{"post-collision", &a.post1, &a.post2}}) {
    const double z = std::max(f1->curvature_z, f2->curvature_z);
    if (z > opt.curvature_z) {
      a.warnings.push_back(fmt::format(
          "the {} window {} to {} is curved ({:.1f} standard errors): the spheres may not be in "
          "free flight there, and the velocities may be biased",
          name, ms(f1->t_begin), ms(f1->t_end), z));
    }
    if (f1->count < 10) {
      a.warnings.push_back(fmt::format("the {} window holds only {} frames", name, f1->count));
    }
  }
  return a;
}

}  // namespace pendular
