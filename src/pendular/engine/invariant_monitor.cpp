#include "pendular/engine/invariant_monitor.hpp"

#include <fmt/format.h>

#include <cmath>
#include <string>

#include "pendular/core/atomic_file.hpp"
#include "pendular/core/error.hpp"
#include "pendular/engine/simulation.hpp"

namespace pendular {

namespace {

Vec3 momentum_of(const ParticleStore& p) {
  Vec3 total;
  for (std::size_t k = 0; k < p.size(); ++k) total += p.velocity[k] * p.mass[k];
  return total;
}

double kinetic_energy_of(const ParticleStore& p) {
  double e = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    e += 0.5 * p.mass[k] * dot(p.velocity[k], p.velocity[k]) +
         0.5 / p.inverse_inertia(k) * dot(p.angular_velocity[k], p.angular_velocity[k]);
  }
  return e;
}

std::string state_csv(const ParticleStore& p, std::uint64_t step, double time) {
  std::string out = fmt::format(
      "# pendular: last state that passed the invariant checks, step {}, t = {:.17g} s\n", step,
      time);
  out += "id,x,y,z,vx,vy,vz,wx,wy,wz,radius,mass,liquid_volume\n";
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Vec3& x = p.position[k];
    const Vec3& v = p.velocity[k];
    const Vec3& w = p.angular_velocity[k];
    out += fmt::format(
        "{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},"
        "{:.17g},{:.17g},{:.17g}\n",
        p.id[k], x.x, x.y, x.z, v.x, v.y, v.z, w.x, w.y, w.z, p.radius[k], p.mass[k],
        p.liquid_volume[k]);
  }
  return out;
}

}  // namespace

double total_liquid(const Simulation& sim) {
  double total = 0.0;
  for (double v : sim.particles().liquid_volume) total += v;
  for (const auto& entry : sim.pair_states()) total += entry.second.bridge_volume;
  return total;
}

InvariantMonitor::InvariantMonitor(const Simulation& sim, InvariantOptions options)
    : options_(std::move(options)) {
  const ParticleStore& p = sim.particles();
  momentum0_ = momentum_of(p);
  for (std::size_t k = 0; k < p.size(); ++k) momentum_scale_ += p.mass[k] * norm(p.velocity[k]);
  liquid0_ = total_liquid(sim);
  kinetic0_ = kinetic_energy_of(p);
  last_good_ = p;
  last_good_step_ = sim.step_count();
  last_good_time_ = sim.time();
}

void InvariantMonitor::after_step(const Simulation& sim) {
  if (options_.every > 0 && sim.step_count() % options_.every == 0) check(sim);
}

void InvariantMonitor::check(const Simulation& sim) {
  const ParticleStore& p = sim.particles();
  ++checks_;
  std::string bad;
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (!is_finite(p.position[k]) || !is_finite(p.velocity[k]) ||
        !is_finite(p.angular_velocity[k]) || !is_finite(p.force[k]) ||
        !std::isfinite(p.liquid_volume[k])) {
      bad += (bad.empty() ? "" : ", ") + std::to_string(p.id[k]);
    }
  }
  if (!bad.empty()) fail(sim, "non-finite position, velocity, force or liquid", bad);

  const double kinetic = kinetic_energy_of(p);
  if (kinetic0_ > 0.0 && kinetic > options_.blowup_factor * kinetic0_) {
    std::size_t fastest = 0;
    for (std::size_t k = 1; k < p.size(); ++k)
      if (norm(p.velocity[k]) > norm(p.velocity[fastest])) fastest = k;
    fail(sim,
         fmt::format("blow-up: kinetic energy {:.4g} J is over {} times the initial {:.4g} J",
                     kinetic, options_.blowup_factor, kinetic0_),
         std::to_string(p.id[fastest]));
  }
  if (options_.closed_system && momentum_scale_ > 0.0) {
    const double drift = norm(momentum_of(p) - momentum0_) / momentum_scale_;
    if (drift > options_.momentum_tolerance) {
      fail(sim,
           fmt::format("momentum drifted by {:.3g} (relative; tolerance {:.3g})", drift,
                       options_.momentum_tolerance),
           "all");
    }
  }
  if (liquid0_ > 0.0) {
    const double drift = std::abs(total_liquid(sim) - liquid0_) / liquid0_;
    if (drift > options_.liquid_tolerance) {
      fail(sim,
           fmt::format("total liquid changed by {:.3g} (relative; tolerance {:.3g})", drift,
                       options_.liquid_tolerance),
           "all");
    }
  }
  last_good_ = p;
  last_good_step_ = sim.step_count();
  last_good_time_ = sim.time();
}

void InvariantMonitor::fail(const Simulation& sim, const std::string& what,
                            const std::string& ids) const {
  write_file_atomically(options_.dump, state_csv(last_good_, last_good_step_, last_good_time_));
  throw RuntimeFailure(fmt::format(
      "invariant check failed at step {} (t = {:.9g} s): {}; particle ids: {}; the last good "
      "state (step {}, t = {:.9g} s) is in {}",
      sim.step_count(), sim.time(), what, ids, last_good_step_, last_good_time_,
      options_.dump.string()));
}

}  // namespace pendular
