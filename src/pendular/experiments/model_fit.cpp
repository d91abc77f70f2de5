#include "pendular/experiments/model_fit.hpp"

#include <fmt/format.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>
#include <gsl/gsl_multimin.h>
#include <gsl/gsl_vector.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <exception>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "pendular/core/error.hpp"
#include "pendular/core/process_group.hpp"
#include "pendular/core/real_from_chars.hpp"
#include "pendular/experiments/collision_packing.hpp"
#include "pendular/experiments/parallel_for.hpp"
#include "pendular/experiments/sweep.hpp"
#include "pendular/io/options.hpp"
#include "pendular/liquid/pair_model.hpp"
#include "pendular/setup/time_step_safety.hpp"

namespace pendular {

namespace {

using Clock = std::chrono::steady_clock;

struct KeyInfo {
  std::string_view key;
  double lower;
  double upper;
  bool log_scale;
  std::string_view unit;
  std::string_view symbol;
  std::vector<std::string_view> models;  ///< empty: every model
};

/// The parameter a model's parts declare for fitting: the rebound part's where it has one (the
/// rebound gap sets e in the Davis models), else the lubrication part's.
std::optional<PartFitParameter> declared_fit(const AnyPairModel& model) {
  const auto fit_of = [](const auto& part) -> std::optional<PartFitParameter> {
    if constexpr (requires { std::decay_t<decltype(part)>::fit; }) {
      return std::decay_t<decltype(part)>::fit;
    } else {
      return std::nullopt;
    }
  };
  return std::visit(
      [&](const auto& m) {
        if (auto f = with_part(m.rebound, fit_of)) return f;
        return with_part(m.lubrication, fit_of);
      },
      model);
}

/// The fit parameters of the presets, from their parts' declarations, and the dry restitution.
const std::vector<KeyInfo>& key_table() {
  static const std::vector<KeyInfo> table = [] {
    std::vector<KeyInfo> t;
    for (std::string_view name : pair_model_names()) {
      AnyPairModel model;
      (void)make_pair_model(name, model);
      const std::optional<PartFitParameter> f = declared_fit(model);
      if (!f) continue;
      const auto known =
          std::find_if(t.begin(), t.end(), [&](const KeyInfo& k) { return k.key == f->key; });
      if (known != t.end()) {
        known->models.push_back(name);
      } else {
        t.push_back({f->key, f->lower, f->upper, f->logarithmic, f->unit, f->symbol, {name}});
      }
    }
    t.push_back({"contact.restitution", 0.3, 1.0, false, "-", "e_d", {}});
    return t;
  }();
  return table;
}

const KeyInfo* find_key(std::string_view name) {
  for (const KeyInfo& k : key_table()) {
    const auto dot = k.key.find('.');
    if (name == k.key || name == k.key.substr(dot + 1)) return &k;
  }
  return nullptr;
}

std::string known_keys() {
  std::vector<std::string> names;
  for (const KeyInfo& k : key_table()) names.emplace_back(k.key.substr(k.key.find('.') + 1));
  return fmt::format("{}", fmt::join(names, ", "));
}

void quiet_gsl() {
  static std::once_flag once;
  std::call_once(once, [] { gsl_set_error_handler_off(); });
}

/// The forward model: the case's collisions with a model and parameter values.
class ForwardModel {
 public:
  ForwardModel(const Config& config, std::string_view model, std::vector<std::string> keys,
               unsigned threads, const ProcessGroup* group = nullptr)
      : base_(config),
        model_(model),
        keys_(std::move(keys)),
        threads_(threads),
        group_(ProcessGroup::or_alone(group)) {
    try {
      base_.apply_override(fmt::format("model.name={}", model_));
      base_.validate();
      (void)collision_spec_from(base_);  // the case must be runnable with this model
    } catch (const InputError& e) {
      throw InputError(fmt::format("model {} with case '{}' ({}): {}", model_, config.case_name(),
                                   config.source_name(), e.what()));
    }
    if (base_.has_value("model.min_gap") &&
        std::find(keys_.begin(), keys_.end(), "model.min_gap_ratio") != keys_.end()) {
      base_.fail("model.min_gap",
                 "it overrides model.min_gap_ratio, the parameter being fitted; remove it");
    }
  }

  [[nodiscard]] const Config& config() const noexcept { return base_; }
  [[nodiscard]] std::size_t collisions() const noexcept { return collisions_.load(); }
  [[nodiscard]] std::size_t reduced_step() const noexcept { return reduced_step_.load(); }

  /// The speed for St, checked against the range of sphere1.speed.
  [[nodiscard]] double speed(double stokes) const {
    const double u = speed_for_stokes(base_, stokes);
    if (const OptionSpec* spec = find_option("sphere1.speed");
        spec != nullptr && !spec->range.contains(u)) {
      throw InputError(
          fmt::format("error: St {:.6g} needs an impact speed of {:.6g} m/s, outside "
                      "the valid speeds {}",
                      stokes, u, describe_valid(*spec)));
    }
    return u;
  }

  std::vector<CollisionResult> run(const std::vector<double>& values,
                                   const std::vector<double>& stokes) const {
    Config c = base_;
    for (std::size_t k = 0; k < keys_.size(); ++k)
      c.apply_override(fmt::format("{}={:.17g}", keys_[k], values[k]));
    c.validate();
    const CollisionSpec spec = collision_spec_from(c);
    std::vector<CollisionResult> out(stokes.size());
    // Several processes: each runs its share of the points on its threads, and every process
    // gets every result (each runs the same optimiser on them).
    std::vector<std::size_t> mine = group_.share_of(stokes.size());
    std::exception_ptr error;
    std::atomic<std::size_t> reduced{0};
    try {
      parallel_for(mine.size(), threads_, [&](std::size_t k) {
        const std::size_t i = mine[k];
        CollisionSpec s = spec;
        s.impact_speed = speed(stokes[i]);
        // Parameter values far from the configured ones may need a finer step (a small rebound
        // gap or viscous floor): use the stable step there rather than refuse the point.
        if (const double stable = time_step_report(s).stable_step(); s.time_step > stable) {
          s.time_step = 0.999 * stable;
          s.max_time_step = std::max(s.max_time_step, s.time_step);
          ++reduced;
        }
        out[i] = run_collision(s);
      });
    } catch (...) {
      if (!group_.distributed()) throw;
      error = std::current_exception();
    }
    collisions_ += stokes.size();
    if (!group_.distributed()) {
      reduced_step_ += reduced.load();
      return out;
    }
    // The root collects the shares (a failure ends every process with it) and sends them on.
    std::string bytes;
    pack_value(bytes, static_cast<std::uint64_t>(reduced.load()));
    for (const std::size_t i : mine) pack_collision_result(bytes, out[i]);
    std::string all;
    const std::vector<std::string> shares = group_.gather_results(bytes, error, 0);
    for (const std::string& share : shares) all += share;  // by rank
    all = group_.broadcast(std::move(all));
    ByteReader in(all);
    const auto processes = static_cast<std::size_t>(group_.size());
    for (std::size_t rank = 0; rank < processes; ++rank) {
      reduced_step_ += in.value<std::uint64_t>();
      for (std::size_t i = rank; i < stokes.size(); i += processes)
        out[i] = unpack_collision_result(in);
    }
    return out;
  }

 private:
  Config base_;
  std::string model_;
  std::vector<std::string> keys_;
  unsigned threads_;
  const ProcessGroup& group_;
  mutable std::atomic<std::size_t> collisions_{0};
  mutable std::atomic<std::size_t> reduced_step_{0};
};

/// chi^2 in transformed coordinates (log10 for log-scale parameters), cached, remembering the
/// best point seen.
class Objective {
 public:
  Objective(const ForwardModel& model, const std::vector<Measurement>& data,
            const std::vector<FitParameter>& params, bool use_stokes_errors)
      : model_(model), data_(data), params_(params) {
    for (const Measurement& m : data) stokes_.push_back(m.stokes);
    // The points with a St error get two more runs, at St (1 -+ d), for the model's slope.
    for (std::size_t i = 0; i < data.size(); ++i) {
      const Measurement& m = data[i];
      if (!use_stokes_errors || !(m.stokes_error > 0.0) || !std::isfinite(m.stokes_error)) continue;
      const double d = std::min(m.stokes_error / m.stokes, 0.5);
      sloped_.push_back(i);
      stokes_.push_back(m.stokes * (1.0 - d));
      stokes_.push_back(m.stokes * (1.0 + d));
    }
  }

  [[nodiscard]] bool uses_stokes_errors() const noexcept { return !sloped_.empty(); }

  [[nodiscard]] std::vector<double> natural(const std::vector<double>& u) const {
    std::vector<double> v(u.size());
    for (std::size_t k = 0; k < u.size(); ++k)
      v[k] = params_[k].log_scale ? std::pow(10.0, u[k]) : u[k];
    return v;
  }
  [[nodiscard]] double lower(std::size_t k) const {
    return params_[k].log_scale ? std::log10(params_[k].lower) : params_[k].lower;
  }
  [[nodiscard]] double upper(std::size_t k) const {
    return params_[k].log_scale ? std::log10(params_[k].upper) : params_[k].upper;
  }
  [[nodiscard]] std::vector<double> clamp(std::vector<double> u) const {
    for (std::size_t k = 0; k < u.size(); ++k) u[k] = std::clamp(u[k], lower(k), upper(k));
    return u;
  }

  double operator()(const std::vector<double>& u) {
    const auto it = cache_.find(u);
    if (it != cache_.end()) return it->second.chi2;
    Eval e;
    e.results = model_.run(natural(u), stokes_);
    const std::size_t n = data_.size();
    e.sigma.resize(n);
    for (std::size_t i = 0; i < n; ++i) e.sigma[i] = data_[i].restitution_error;
    for (std::size_t k = 0; k < sloped_.size(); ++k) {
      const std::size_t i = sloped_[k];
      const Measurement& m = data_[i];
      const double lo = stokes_[n + 2 * k];
      const double hi = stokes_[n + 2 * k + 1];
      const double slope =
          (e.results[n + 2 * k + 1].restitution - e.results[n + 2 * k].restitution) / (hi - lo);
      const double d = m.stokes_error / m.stokes;
      const double own = std::max(
          0.0, m.restitution_error * m.restitution_error - m.restitution * m.restitution * d * d);
      const double carried = d * (e.results[i].restitution + slope * m.stokes);
      e.sigma[i] = std::sqrt(own + carried * carried);
      if (!(e.sigma[i] > 0.0)) e.sigma[i] = m.restitution_error;
    }
    e.results.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double r = (e.results[i].restitution - data_[i].restitution) / e.sigma[i];
      e.chi2 += r * r;
    }
    if (e.chi2 < best_chi2_) {
      best_chi2_ = e.chi2;
      best_u_ = u;
    }
    return cache_.emplace(u, std::move(e)).first->second.chi2;
  }

  [[nodiscard]] const std::vector<CollisionResult>& results(const std::vector<double>& u) {
    (void)(*this)(u);
    return cache_.at(u).results;
  }
  [[nodiscard]] const std::vector<double>& sigma(const std::vector<double>& u) {
    (void)(*this)(u);
    return cache_.at(u).sigma;
  }
  [[nodiscard]] double best_chi2() const noexcept { return best_chi2_; }
  [[nodiscard]] const std::vector<double>& best_u() const noexcept { return best_u_; }

 private:
  struct Eval {
    double chi2 = 0.0;
    std::vector<CollisionResult> results;  ///< at the measured St
    std::vector<double> sigma;             ///< the error each residual is weighed with
  };
  const ForwardModel& model_;
  const std::vector<Measurement>& data_;
  const std::vector<FitParameter>& params_;
  std::vector<double> stokes_;       ///< the measured St, then St (1 -+ d) of each sloped point
  std::vector<std::size_t> sloped_;  ///< points with a St error
  std::map<std::vector<double>, Eval> cache_;
  double best_chi2_ = std::numeric_limits<double>::infinity();
  std::vector<double> best_u_;
};

/// A C callback for GSL that never lets an exception cross the C frames: the first exception is
/// kept and rethrown by `rethrow()` after the minimiser returns.
class GuardedFunction {
 public:
  explicit GuardedFunction(std::function<double(const std::vector<double>&)> function)
      : f(std::move(function)) {}
  std::function<double(const std::vector<double>&)> f;
  std::exception_ptr error;
  double call(const std::vector<double>& u) {
    if (error) return 1e300;
    try {
      return f(u);
    } catch (...) {
      error = std::current_exception();
      return 1e300;
    }
  }
  void rethrow() const {
    if (error) std::rethrow_exception(error);
  }
};

double gsl_scalar(double x, void* p) {
  return static_cast<GuardedFunction*>(p)->call({x});
}

double gsl_vector_function(const gsl_vector* x, void* p) {
  std::vector<double> u(x->size);
  for (std::size_t k = 0; k < x->size; ++k) u[k] = gsl_vector_get(x, k);
  return static_cast<GuardedFunction*>(p)->call(u);
}

/// Brent's method on [a, b] from `guess`; returns the minimum found (x, f), or nothing if
/// f(guess) does not lie below f(a) and f(b) (no bracket).
std::optional<std::pair<double, double>> brent(GuardedFunction& fn, double a, double b,
                                               double guess, double f_guess, double tolerance) {
  quiet_gsl();
  const std::unique_ptr<gsl_min_fminimizer, decltype(&gsl_min_fminimizer_free)> s(
      gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent), &gsl_min_fminimizer_free);
  gsl_function callback;
  callback.function = &gsl_scalar;
  callback.params = &fn;
  const double fa = fn.call({a});
  const double fb = fn.call({b});
  fn.rethrow();
  if (!(f_guess < fa && f_guess < fb)) return std::nullopt;
  if (gsl_min_fminimizer_set_with_values(s.get(), &callback, guess, f_guess, a, fa, b, fb) !=
      GSL_SUCCESS)
    return std::pair{guess, f_guess};
  for (int iter = 0; iter < 60; ++iter) {
    if (gsl_min_fminimizer_iterate(s.get()) != GSL_SUCCESS) break;
    fn.rethrow();
    const double lo = gsl_min_fminimizer_x_lower(s.get());
    const double hi = gsl_min_fminimizer_x_upper(s.get());
    if (gsl_min_test_interval(lo, hi, tolerance, 0.0) == GSL_SUCCESS) break;
  }
  fn.rethrow();
  return std::pair{gsl_min_fminimizer_x_minimum(s.get()), gsl_min_fminimizer_f_minimum(s.get())};
}

std::vector<double> grid(double lo, double hi, std::size_t n) {
  std::vector<double> g(n);
  for (std::size_t i = 0; i < n; ++i)
    g[i] = n == 1 ? lo : lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(n - 1);
  return g;
}

/// Minimum over a grid, then Brent around the best grid point; returns (x, f).
std::pair<double, double> minimise_1d(GuardedFunction& fn, const std::vector<double>& g,
                                      double tolerance) {
  std::vector<double> f(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) f[i] = fn.call({g[i]});
  fn.rethrow();
  const auto b = static_cast<std::size_t>(std::min_element(f.begin(), f.end()) - f.begin());
  if (b == 0 || b + 1 == g.size()) return {g[b], f[b]};
  return brent(fn, g[b - 1], g[b + 1], g[b], f[b], tolerance).value_or(std::pair{g[b], f[b]});
}

struct Fitter {
  Objective& objective;
  std::size_t dims;
  std::vector<std::vector<double>> grids;  ///< per parameter, transformed
  std::vector<double> tolerance;           ///< per parameter, transformed

  /// Where the other parameter's profile minimum lay last, per parameter j (a warm start: the
  /// interval walk moves the profile's minimum little from one point to the next).
  std::vector<std::optional<double>> warm = {std::nullopt, std::nullopt};

  /// chi^2 minimised over every parameter but j, with parameter j at u_j.
  double profile(std::size_t j, double uj) {
    if (dims == 1) return objective({uj});
    const std::size_t k = 1 - j;
    GuardedFunction fn{[&](const std::vector<double>& x) {
      std::vector<double> u(2);
      u[j] = uj;
      u[k] = std::clamp(x[0], objective.lower(k), objective.upper(k));
      return objective(u);
    }};
    if (warm[j]) {
      // Brent on one grid step either side of the last minimum, if that brackets it.
      const double x = *warm[j];
      const double step = grids[k][1] - grids[k][0];
      const double a = std::max(objective.lower(k), x - step);
      const double b = std::min(objective.upper(k), x + step);
      if (a < x && x < b) {
        const double fx = fn.call({x});
        if (const auto m = brent(fn, a, b, x, fx, tolerance[k])) {
          warm[j] = m->first;
          return m->second;
        }
      }
    }
    const auto [xk, f] = minimise_1d(fn, grids[k], tolerance[k]);
    warm[j] = xk;
    return f;
  }

  /// The global minimum: grid scan, then Brent (1-D) or Nelder-Mead (2-D).
  std::vector<double> minimise() {
    if (dims == 1) {
      GuardedFunction fn{[&](const std::vector<double>& x) { return objective(x); }};
      return {minimise_1d(fn, grids[0], tolerance[0]).first};
    }
    std::vector<double> best;
    double best_f = std::numeric_limits<double>::infinity();
    for (const double a : grids[0]) {
      for (const double b : grids[1]) {
        const double f = objective({a, b});
        if (f < best_f) {
          best_f = f;
          best = {a, b};
        }
      }
    }
    GuardedFunction fn{[&](const std::vector<double>& x) {
      // Outside the box: the value at the nearest point of the box, plus a penalty.
      const std::vector<double> c = objective.clamp(x);
      double penalty = 0.0;
      for (std::size_t k = 0; k < 2; ++k) {
        const double span = objective.upper(k) - objective.lower(k);
        penalty += std::pow((x[k] - c[k]) / span, 2);
      }
      return objective(c) + 1e6 * penalty;
    }};
    quiet_gsl();
    const std::unique_ptr<gsl_multimin_fminimizer, decltype(&gsl_multimin_fminimizer_free)> s(
        gsl_multimin_fminimizer_alloc(gsl_multimin_fminimizer_nmsimplex2, 2),
        &gsl_multimin_fminimizer_free);
    const std::unique_ptr<gsl_vector, decltype(&gsl_vector_free)> x(gsl_vector_alloc(2),
                                                                    &gsl_vector_free);
    const std::unique_ptr<gsl_vector, decltype(&gsl_vector_free)> step(gsl_vector_alloc(2),
                                                                       &gsl_vector_free);
    for (std::size_t k = 0; k < 2; ++k) {
      gsl_vector_set(x.get(), k, best[k]);
      gsl_vector_set(step.get(), k, 0.5 * (grids[k][1] - grids[k][0]));
    }
    gsl_multimin_function callback;
    callback.n = 2;
    callback.f = &gsl_vector_function;
    callback.params = &fn;
    if (gsl_multimin_fminimizer_set(s.get(), &callback, x.get(), step.get()) == GSL_SUCCESS) {
      const double size_tolerance = std::min(tolerance[0], tolerance[1]);
      for (int iter = 0; iter < 200; ++iter) {
        if (gsl_multimin_fminimizer_iterate(s.get()) != GSL_SUCCESS) break;
        fn.rethrow();
        if (gsl_multimin_test_size(gsl_multimin_fminimizer_size(s.get()), size_tolerance) ==
            GSL_SUCCESS)
          break;
      }
    }
    fn.rethrow();
    const gsl_vector* at = gsl_multimin_fminimizer_x(s.get());
    std::vector<double> u = {gsl_vector_get(at, 0), gsl_vector_get(at, 1)};
    u = objective.clamp(u);
    return objective(u) <= best_f ? u : best;
  }

  /// One end of the profile-likelihood interval of parameter j: walks the grid outward from the
  /// best value until chi^2 rises by more than delta, then bisects. Returns (end, open).
  std::pair<double, bool> interval_end(std::size_t j, const std::vector<double>& best,
                                       double chi2_min, double delta, int side) {
    const double uj = best[j];
    if (dims == 2) warm[j] = best[1 - j];
    std::vector<double> outward;
    for (const double g : grids[j])
      if ((side < 0 && g < uj - 1e-12) || (side > 0 && g > uj + 1e-12)) outward.push_back(g);
    if (side < 0) std::reverse(outward.begin(), outward.end());
    double inside = uj;
    for (const double g : outward) {
      if (profile(j, g) - chi2_min > delta) {
        double outside = g;
        for (int i = 0; i < 8; ++i) {  // 1/256 of a grid step
          const double mid = 0.5 * (inside + outside);
          (profile(j, mid) - chi2_min > delta ? outside : inside) = mid;
        }
        return {0.5 * (inside + outside), false};
      }
      inside = g;
    }
    return {side < 0 ? objective.lower(j) : objective.upper(j), true};
  }
};

CriticalStokes critical_stokes(const ForwardModel& model, const std::vector<double>& values,
                               double scan_min, double scan_max) {
  CriticalStokes c;
  c.scan_min = scan_min;
  c.scan_max = scan_max;
  constexpr std::size_t n = 25;
  std::vector<double> st(n);
  for (std::size_t i = 0; i < n; ++i) {
    st[i] = scan_min * std::pow(scan_max / scan_min, static_cast<double>(i) / (n - 1));
  }
  const std::vector<CollisionResult> r = model.run(values, st);
  std::size_t first = n;
  for (std::size_t i = 0; i < n; ++i) {
    if (r[i].outcome == CollisionOutcome::rebound) {
      first = i;
      break;
    }
  }
  if (first == n) {
    c.above_scan = true;
    return c;
  }
  if (first == 0) {
    c.below_scan = true;
    return c;
  }
  double lo = st[first - 1];
  double hi = st[first];
  for (int i = 0; i < 14; ++i) {
    const double mid = std::sqrt(lo * hi);
    const bool rebound = model.run(values, {mid})[0].outcome == CollisionOutcome::rebound;
    (rebound ? hi : lo) = mid;
  }
  c.value = std::sqrt(lo * hi);
  return c;
}

}  // namespace

std::vector<std::string> fittable_models() {
  std::vector<std::string> names;
  for (const KeyInfo& k : key_table()) names.insert(names.end(), k.models.begin(), k.models.end());
  return names;
}

std::string primary_parameter(std::string_view model) {
  for (const KeyInfo& k : key_table()) {
    if (std::find(k.models.begin(), k.models.end(), model) != k.models.end())
      return std::string{k.key};
  }
  throw InputError(fmt::format("--model {}: error: no parameter to fit; valid models: {}", model,
                               fmt::join(fittable_models(), ", ")));
}

FitParameter default_fit_parameter(std::string_view key) {
  const KeyInfo* k = find_key(key);
  if (k == nullptr) throw std::logic_error(fmt::format("no fit parameter '{}'", key));
  return {std::string{k->key},   k->lower, k->upper, k->log_scale, std::string{k->unit},
          std::string{k->symbol}};
}

FitParameter parse_fit_parameter(std::string_view text, std::string_view model) {
  const auto eq = text.find('=');
  const std::string_view name = text.substr(0, eq);
  const KeyInfo* k = find_key(name);
  if (k == nullptr) {
    throw InputError(fmt::format("--param {}: error: unknown parameter '{}'; valid: {}", text, name,
                                 known_keys()));
  }
  if (!model.empty() && !k->models.empty() &&
      std::find(k->models.begin(), k->models.end(), model) == k->models.end()) {
    throw InputError(fmt::format("--param {}: error: model {} does not use {}; its parameter is {}",
                                 text, model, k->key, primary_parameter(model)));
  }
  FitParameter p = default_fit_parameter(k->key);
  if (eq != std::string_view::npos) {
    const std::string range{text.substr(eq + 1)};
    const auto colon = range.find(':');
    const auto number = [&](const std::string& s) {
      double v = 0.0;
      const auto [ptr, ec] = real_from_chars(s.data(), s.data() + s.size(), v);
      if (s.empty() || ec != std::errc{} || ptr != s.data() + s.size() || !std::isfinite(v)) {
        throw InputError(fmt::format(
            "--param {}: error: '{}' is not a number; expected KEY=LO:HI, e.g. {}=1e6:1e8", text, s,
            name));
      }
      return v;
    };
    if (colon == std::string::npos) {
      throw InputError(fmt::format(
          "--param {}: error: expected KEY=LO:HI (a search range), e.g. {}=1e6:1e8", text, name));
    }
    p.lower = number(range.substr(0, colon));
    p.upper = number(range.substr(colon + 1));
    if (!(p.lower < p.upper))
      throw InputError(fmt::format("--param {}: error: LO must be below HI", text));
    const OptionSpec* spec = find_option(p.key);
    if (spec != nullptr && (!spec->range.contains(p.lower) || !spec->range.contains(p.upper))) {
      throw InputError(
          fmt::format("--param {}: error: the range must lie within {}'s valid "
                      "values {}",
                      text, p.key, describe_valid(*spec)));
    }
    if (p.log_scale && !(p.lower > 0.0))
      throw InputError(fmt::format("--param {}: error: LO must be > 0 (log scale)", text));
  }
  return p;
}

std::vector<CollisionResult> predict_restitution(const Config& config, std::string_view model,
                                                 const std::vector<std::string>& keys,
                                                 const std::vector<double>& values,
                                                 const std::vector<double>& stokes,
                                                 unsigned threads) {
  const ForwardModel forward(config, model, keys, threads);
  return forward.run(values, stokes);
}

ModelFit fit_model(const Config& config, std::string_view model,
                   const std::vector<Measurement>& data, const FitOptions& options) {
  const auto start = Clock::now();
  std::vector<FitParameter> params = options.parameters;
  if (params.empty()) params.push_back(default_fit_parameter(primary_parameter(model)));
  if (params.size() > 2)
    throw InputError("--param: error: at most two free parameters can be fitted");
  if (params.size() == 2 && params[0].key == params[1].key)
    throw InputError(fmt::format("--param: error: {} is given twice", params[0].key));
  if (data.empty()) throw InputError("error: no measured points to fit");
  if (data.size() <= params.size()) {
    throw InputError(fmt::format(
        "error: {} measured point{} cannot determine {} parameter{}; "
        "give more points",
        data.size(), data.size() == 1 ? "" : "s", params.size(), params.size() == 1 ? "" : "s"));
  }
  std::vector<std::string> keys;
  keys.reserve(params.size());
  for (const FitParameter& p : params) keys.push_back(p.key);
  const ForwardModel forward(config, model, keys, options.threads, options.group);
  for (const Measurement& m : data) {
    try {
      (void)forward.speed(m.stokes);
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}: {}", m.label, e.what()));
    }
  }
  Objective objective(forward, data, params, options.use_stokes_errors);

  Fitter fitter{objective, params.size(), {}, {}};
  const std::size_t n_grid =
      options.grid_points != 0 ? options.grid_points : (params.size() == 1 ? 25 : 13);
  // The scan runs every data point's collision at every grid node: bounded before it starts.
  constexpr double max_scan_collisions = 1e6;
  const double scan = std::pow(static_cast<double>(n_grid), static_cast<double>(params.size())) *
                      static_cast<double>(data.size());
  if (scan > max_scan_collisions) {
    throw InputError(fmt::format(
        "--grid {}: error: a scan of {} parameter(s) over {} points would run {:.3g} collisions "
        "for the {} data points; at most {:g}: give a smaller --grid (the refinement after the "
        "scan finds the minimum to 1e-4 of the range)",
        n_grid, params.size(), n_grid, scan, data.size(), max_scan_collisions));
  }
  for (std::size_t k = 0; k < params.size(); ++k) {
    fitter.grids.push_back(
        grid(objective.lower(k), objective.upper(k), std::max<std::size_t>(n_grid, 3)));
    fitter.tolerance.push_back(1e-4 * (objective.upper(k) - objective.lower(k)));
  }

  std::vector<double> best = fitter.minimise();
  double chi2_min = objective(best);
  ModelFit fit;
  fit.model = std::string{model};
  // The interval scans may find a lower chi^2 than the minimiser did (a jump it stepped over):
  // then start again from there.
  for (int attempt = 0; attempt < 3; ++attempt) {
    fit.parameters.clear();
    for (std::size_t j = 0; j < params.size(); ++j) {
      ParameterFit pf;
      pf.parameter = params[j];
      const auto [lo, lo_open] = fitter.interval_end(j, best, chi2_min, options.delta_chi2, -1);
      const auto [hi, hi_open] = fitter.interval_end(j, best, chi2_min, options.delta_chi2, +1);
      const auto to_natural = [&](double u) { return params[j].log_scale ? std::pow(10.0, u) : u; };
      pf.value = to_natural(best[j]);
      pf.ci_lower = to_natural(lo);
      pf.ci_upper = to_natural(hi);
      pf.lower_open = lo_open;
      pf.upper_open = hi_open;
      const double span = objective.upper(j) - objective.lower(j);
      pf.at_bound =
          best[j] - objective.lower(j) < 1e-3 * span || objective.upper(j) - best[j] < 1e-3 * span;
      fit.parameters.push_back(pf);
    }
    if (!(objective.best_chi2() < chi2_min - 1e-6 * std::max(1.0, chi2_min))) break;
    best = objective.best_u();
    chi2_min = objective.best_chi2();
  }

  fit.chi2 = chi2_min;
  fit.points = data.size();
  fit.dof = data.size() - params.size();
  fit.aic = chi2_min + 2.0 * static_cast<double>(params.size());
  for (const CollisionResult& r : objective.results(best)) {
    fit.predicted.push_back(r.restitution);
    fit.predicted_outcome.push_back(r.outcome);
    if (r.outcome == CollisionOutcome::undecided) ++fit.undecided;
  }
  fit.weight_error = objective.sigma(best);
  fit.stokes_errors_used = objective.uses_stokes_errors();

  // Critical St, and its range over the interval (one parameter).
  double st_min = std::numeric_limits<double>::infinity();
  double st_max = 0.0;
  for (const Measurement& m : data) {
    st_min = std::min(st_min, m.stokes);
    st_max = std::max(st_max, m.stokes);
  }
  double scan_min = std::min(0.1, st_min / 3.0);
  double scan_max = std::max(50.0, 3.0 * st_max);
  if (const OptionSpec* speed = find_option("sphere1.speed"); speed != nullptr) {
    const double u_max = speed_for_stokes(forward.config(), scan_max);
    if (u_max > 0.99 * speed->range.max) scan_max *= 0.99 * speed->range.max / u_max;
  }
  const std::vector<double> best_values = objective.natural(best);
  fit.critical = critical_stokes(forward, best_values, scan_min, scan_max);
  if (params.size() == 1 && fit.critical.value && !fit.parameters[0].lower_open &&
      !fit.parameters[0].upper_open) {
    const CriticalStokes a =
        critical_stokes(forward, {fit.parameters[0].ci_lower}, scan_min, scan_max);
    const CriticalStokes b =
        critical_stokes(forward, {fit.parameters[0].ci_upper}, scan_min, scan_max);
    if (a.value && b.value)
      fit.critical.range = std::pair{std::min(*a.value, *b.value), std::max(*a.value, *b.value)};
  }

  if (options.curve) {
    const double lo = st_min / 1.6;
    const double hi = st_max * 1.6;
    std::vector<double> st;
    const std::size_t n = std::max<std::size_t>(options.curve_points, 2);
    for (std::size_t i = 0; i < n; ++i)
      st.push_back(lo * std::pow(hi / lo, static_cast<double>(i) / static_cast<double>(n - 1)));
    if (fit.critical.value && *fit.critical.value > lo && *fit.critical.value < hi) {
      st.push_back(*fit.critical.value * (1.0 - 1e-4));
      st.push_back(*fit.critical.value * (1.0 + 1e-4));
    }
    std::sort(st.begin(), st.end());
    const std::vector<CollisionResult> r = forward.run(best_values, st);
    for (std::size_t i = 0; i < st.size(); ++i) fit.curve.emplace_back(st[i], r[i].restitution);
  }
  fit.collisions = forward.collisions();
  fit.reduced_step = forward.reduced_step();
  fit.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return fit;
}

std::vector<ModelFit> fit_models(const Config& config, const std::vector<std::string>& models,
                                 const std::vector<Measurement>& data,
                                 const std::vector<FitParameter>& extra,
                                 const FitOptions& options) {
  std::vector<ModelFit> fits;
  for (const std::string& m : models) {
    FitOptions o = options;
    o.parameters = {default_fit_parameter(primary_parameter(m))};
    for (const FitParameter& p : extra) o.parameters.push_back(p);
    fits.push_back(fit_model(config, m, data, o));
  }
  std::stable_sort(fits.begin(), fits.end(), [](const ModelFit& a, const ModelFit& b) {
    return a.aic != b.aic ? a.aic < b.aic : a.chi2 < b.chi2;
  });
  return fits;
}

std::vector<double> akaike_weights(const std::vector<ModelFit>& fits) {
  std::vector<double> w;
  if (fits.empty()) return w;
  double best = std::numeric_limits<double>::infinity();
  for (const ModelFit& f : fits) best = std::min(best, f.aic);
  double sum = 0.0;
  for (const ModelFit& f : fits) {
    w.push_back(std::exp(-0.5 * (f.aic - best)));
    sum += w.back();
  }
  for (double& x : w) x /= sum;
  return w;
}

}  // namespace pendular
