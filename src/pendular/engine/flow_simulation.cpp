#include "pendular/engine/flow_simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <type_traits>
#include <utility>

#include "pendular/core/error.hpp"
#include "pendular/liquid/davis_models.hpp"

namespace pendular {

namespace {

PairMaterial wall_pair_material(const Wall& wall, const Material& particle) {
  const MaterialPairTable one({particle, wall.material}, {{wall.restitution, wall.restitution},
                                                          {wall.restitution, wall.restitution}});
  PairMaterial m = one.of(0, 1);
  m.friction = wall.friction;
  m.rolling_friction = wall.rolling_friction;
  return m;
}

}  // namespace

FlowSimulation::FlowSimulation(ParticleStore particles, MaterialPairTable materials,
                               AnyContactLaw law, AnyPairModel model, std::vector<Wall> walls,
                               FlowSettings settings)
    : particles_(std::move(particles)),
      materials_(std::move(materials)),
      law_(law),
      model_(model),
      walls_(std::move(walls)),
      wall_states_(walls_.size()),
      settings_(settings) {
  settings_.threads = std::max(1, settings_.threads);
  wet_ = !std::holds_alternative<DryModel>(model_);
  for (const Wall& w : walls_) {
    std::vector<PairMaterial> per_material;
    for (std::size_t m = 0; m < materials_.material_count(); ++m) {
      per_material.push_back(
          wall_pair_material(w, materials_.material(static_cast<MaterialIndex>(m))));
    }
    wall_materials_.push_back(std::move(per_material));
  }
  velocity_estimate_.resize(particles_.size());
  angular_velocity_estimate_.resize(particles_.size());
  rebuild();
  for (std::size_t k = 0; k < particles_.size(); ++k) start_force_evaluation(k);
  compute_forces(false);  // velocity-Verlet needs F(t = 0) for the first half kick
}

double FlowSimulation::compute_reach() const {
  double max_radius = 0.0;
  double max_film = 0.0;
  for (std::size_t k = 0; k < particles_.size(); ++k) {
    max_radius = std::max(max_radius, particles_.radius[k]);
    max_film =
        std::max(max_film, film_thickness_of(particles_.radius[k], particles_.liquid_volume[k]));
  }
  return std::visit(
      [&](const auto& m) -> double {
        using M = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<M, DryModel>) {
          return 0.0;
        } else if constexpr (std::is_same_v<M, EasoModel> || std::is_same_v<M, WashinoModel>) {
          // The rupture distance never exceeds (S_max - 1)(r_i + r_j).
          return (m.params.max_separation_ratio - 1.0) * 2.0 * max_radius;
        } else {
          return 2.0 * max_film;  // Davis: the films touch at h = h_i + h_j
        }
      },
      model_);
}

void FlowSimulation::rebuild() {
  // Films change as bridges form and rupture; the reach follows them.
  reach_ = compute_reach();
  const RebuildReport report = list_.build(particles_, settings_.domain, reach_, settings_.skin);
  dropped_states_ += report.dropped_states;
  // The velocity estimates live outside the store and follow its new order.
  for (std::vector<Vec3>* field : {&velocity_estimate_, &angular_velocity_estimate_}) {
    if (field->size() != report.order.size()) continue;
    std::vector<Vec3> sorted(field->size());
    for (std::size_t k = 0; k < report.order.size(); ++k) sorted[k] = (*field)[report.order[k]];
    field->swap(sorted);
  }
}

void FlowSimulation::start_force_evaluation(std::size_t k) noexcept {
  // v(t + dt) predicted from the half-step velocity and the previous force (see
  // integrate/velocity_verlet.hpp), then the force restarts from gravity.
  ParticleStore& p = particles_;
  const double h = 0.5 * settings_.time_step;
  velocity_estimate_[k] = p.velocity[k] + p.force[k] * (h * p.inverse_mass[k]);
  angular_velocity_estimate_[k] = p.angular_velocity[k] + p.torque[k] * (h * p.inverse_inertia(k));
  p.force[k] = settings_.gravity * p.mass[k];
  p.torque[k] = {};
}

void FlowSimulation::step() {
  const double dt = settings_.time_step;
  const double h = 0.5 * dt;
  ParticleStore& p = particles_;
  const std::size_t n = p.size();
  bool moved = false;
  // Half kick, drift, the skin test and the start of the force evaluation in one pass.
#pragma omp parallel for schedule(static) reduction(||       \
                                                    : moved) \
    num_threads(settings_.threads) if (n >= parallel_particle_threshold)
  for (std::size_t k = 0; k < n; ++k) {
    p.velocity[k] += p.force[k] * (h * p.inverse_mass[k]);
    p.angular_velocity[k] += p.torque[k] * (h * p.inverse_inertia(k));
    p.position[k] += p.velocity[k] * dt;
    moved = moved || list_.moved_too_far(k, p.position[k]);
    start_force_evaluation(k);
  }
  time_ += dt;
  ++step_count_;
  if (moved || !list_.built_for(n)) rebuild();
  compute_forces(true);
}

template <ContactLaw Law>
void FlowSimulation::add_wall_forces(std::size_t k, const Law& law,
                                     std::vector<CreatedWallContact>& created) {
  ParticleStore& p = particles_;
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const auto contact = wall_contact(walls_[w].shape, p.position[k], p.radius[k], time_);
    if (!contact || contact->gap >= 0.0) continue;
    const PairMaterial& m = wall_materials_[w][p.material[k]];
    // The wall is a sphere of infinite radius and mass: r_eff = r, m_eff = m, and the contact
    // point lies one radius from the centre.
    PairGeometry g;
    g.normal = contact->normal;
    g.gap = contact->gap;
    g.distance = p.radius[k] + contact->gap;
    g.radius_i = p.radius[k];
    g.effective_radius = p.radius[k];
    g.effective_mass = p.mass[k];
    g.lever_arm_i = p.radius[k];
    g.relative_velocity = velocity_estimate_[k] - contact->wall_velocity;
    g.approach_speed = dot(g.relative_velocity, g.normal);
    g.tangential_velocity = g.relative_velocity - g.normal * g.approach_speed +
                            cross(angular_velocity_estimate_[k] * p.radius[k], g.normal);
    const double overlap = -g.gap;
    const double normal = law.normal_force(g, m, overlap);
    auto& states = wall_states_[w];
    const auto it = states.find(p.id[k]);  // concurrent lookups only; inserts come after the loop
    WallContactState fresh;
    WallContactState& state = it != states.end() ? it->second : fresh;
    state.last_step = step_count_;
    Vec3 tangential;
    if (m.friction > 0.0) {
      tangential = mindlin_tangential_force(g, m, overlap, normal, state.tangential_spring,
                                            settings_.time_step);
    }
    if (it == states.end()) created.push_back({w, p.id[k], fresh});
    p.force[k] += tangential - g.normal * normal;
    p.torque[k] += cross(g.normal, tangential) * g.lever_arm_i;
    if (m.rolling_friction > 0.0) {
      p.torque[k] += rolling_resistance_torque(angular_velocity_estimate_[k] - contact->wall_spin,
                                               m, g.effective_radius, normal);
    }
  }
}

void FlowSimulation::compute_forces(bool closing_kick) {
  ParticleStore& p = particles_;
  const double h = 0.5 * settings_.time_step;
  created_.resize(static_cast<std::size_t>(settings_.threads));
  for (auto& c : created_) c.clear();
  std::visit(
      [&](const auto& model, const auto& law) {
        const auto finish = [&](std::size_t q, std::size_t thread) {
          if (!walls_.empty()) add_wall_forces(q, law, created_[thread]);
          if (closing_kick) {
            p.velocity[q] += p.force[q] * (h * p.inverse_mass[q]);
            p.angular_velocity[q] += p.torque[q] * (h * p.inverse_inertia(q));
          }
        };
        accumulate_list_pair_forces(model, law, p, velocity_estimate_, angular_velocity_estimate_,
                                    list_, materials_, settings_.time_step, reach_, wet_,
                                    settings_.threads, scratch_, finish);
      },
      model_, law_);
  if (walls_.empty()) return;
  // New contacts enter and ended ones leave the maps outside the parallel loop.
  for (auto& per_thread : created_)
    for (const CreatedWallContact& c : per_thread) wall_states_[c.wall].emplace(c.id, c.state);
  for (auto& states : wall_states_)
    std::erase_if(states, [&](const auto& entry) { return entry.second.last_step != step_count_; });
}

FlowStatistics FlowSimulation::statistics() const {
  FlowStatistics s;
  const ParticleStore& p = particles_;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const double v2 = dot(p.velocity[k], p.velocity[k]);
    s.translational_energy += 0.5 * p.mass[k] * v2;
    s.rotational_energy +=
        0.5 * dot(p.angular_velocity[k], p.angular_velocity[k]) / p.inverse_inertia(k);
    s.potential_energy -= p.mass[k] * dot(settings_.gravity, p.position[k]);
    s.max_speed = std::max(s.max_speed, std::sqrt(v2));
    s.film_liquid += p.liquid_volume[k];
  }
  std::size_t linked = 0;
  for (std::size_t k = 0; k < list_.pair_count(); ++k) {
    const PairState& st = list_.state(k);
    if (!st.active) continue;
    if (st.in_contact) ++s.contacts;
    if (st.bridge_formed) {
      ++s.bridges;
      s.bridge_liquid += st.bridge_volume;
    }
    if (st.in_contact || st.bridge_formed) ++linked;
  }
  for (const auto& states : wall_states_) s.wall_contacts += states.size();
  if (!p.empty())
    s.mean_coordination = 2.0 * static_cast<double>(linked) / static_cast<double>(p.size());
  return s;
}

double FlowSimulation::elastic_contact_force(std::size_t k) const {
  const ParticleStore& p = particles_;
  const std::uint32_t i = list_.first(k);
  const std::uint32_t j = list_.second(k);
  const PairGeometry g = make_pair_geometry(p.position[i], p.position[j] + list_.shift(k), Vec3{},
                                            Vec3{}, p.radius[i], p.radius[j], p.mass[i], p.mass[j]);
  if (g.gap >= 0.0) return 0.0;
  const PairMaterial& m = materials_.of(p.material[i], p.material[j]);
  return std::visit([&](const auto& law) { return law.normal_force(g, m, -g.gap); }, law_);
}

std::vector<std::uint32_t> FlowSimulation::coordination() const {
  std::vector<std::uint32_t> z(particles_.size(), 0);
  for (std::size_t k = 0; k < list_.pair_count(); ++k) {
    const PairState& st = list_.state(k);
    if (!st.active || !(st.in_contact || st.bridge_formed)) continue;
    ++z[list_.first(k)];
    ++z[list_.second(k)];
  }
  return z;
}

}  // namespace pendular
