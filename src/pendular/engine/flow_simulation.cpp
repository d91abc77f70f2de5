#include "pendular/engine/flow_simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <type_traits>
#include <utility>

#include "pendular/core/error.hpp"
#include "pendular/core/permutation.hpp"
#include "pendular/integrate/verlet_passes_simd.hpp"
#include "pendular/liquid/dry_model.hpp"

namespace pendular {

namespace {

/// A non-wettable wall's link: the solid contact alone.
const DryModel dry_model;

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
      settings_(settings),
      wall_film_taken_(walls_.size(), 0.0) {
  settings_.threads = std::max(1, settings_.threads);
  wet_ = !std::holds_alternative<DryModel>(model_);
  for (const Wall& w : walls_) wall_materials_.push_back(wall_materials_of(w));
  velocity_estimate_.resize(particles_.size());
  angular_velocity_estimate_.resize(particles_.size());
  if (settings_.processes != nullptr) {
    decomposition_ = std::make_unique<FlowDecomposition>(*settings_.processes, settings_.domain);
    distribute_initial();
  } else {
    rebuild();
  }
  for (std::size_t k = 0; k < own_count(); ++k) start_force_evaluation(k);
  compute_forces(false);  // velocity-Verlet needs F(t = 0) for the first half kick
}

std::vector<PairMaterial> FlowSimulation::wall_materials_of(const Wall& wall) const {
  std::vector<PairMaterial> per_material;
  for (std::size_t m = 0; m < materials_.material_count(); ++m)
    per_material.push_back(
        wall_pair_material(wall, materials_.material(static_cast<MaterialIndex>(m))));
  return per_material;
}

HistoryLayout FlowSimulation::history_layout() const {
  return std::visit([](const auto& m) { return m.history_layout(); }, model_);
}

double FlowSimulation::compute_reach() const {
  double max_radius = 0.0;
  double max_film = 0.0;
  for (std::size_t k = 0; k < own_count(); ++k) {
    max_radius = std::max(max_radius, particles_.radius[k]);
    max_film =
        std::max(max_film, film_thickness_of(particles_.radius[k], particles_.liquid_volume[k]));
  }
  if (decomposition_) {
    max_radius = decomposition_->group->max(max_radius);
    max_film = decomposition_->group->max(max_film);
  }
  return std::visit([&](const auto& m) { return m.reach(max_radius, max_film); }, model_);
}

void FlowSimulation::place_walls() {
  walls_now_.resize(walls_.size());
  for (std::size_t w = 0; w < walls_.size(); ++w) walls_now_[w] = shape_at(walls_[w], time_);
}

void FlowSimulation::rebuild() {
  if (decomposition_) {
    rebuild_decomposed();
    return;
  }
  // Films change as bridges form and rupture; the reach follows them.
  reach_ = compute_reach();
  const RebuildReport report = list_.build(particles_, settings_.domain, reach_, settings_.skin);
  dropped_states_ += report.dropped_states;
  // The velocity estimates live outside the store and follow its new order.
  std::vector<bool> visited;
  for (std::vector<Vec3>* field : {&velocity_estimate_, &angular_velocity_estimate_}) {
    if (field->size() == report.order.size()) permute_in_place(*field, report.order, visited);
  }
}

void FlowSimulation::start_force_evaluation(std::size_t k) noexcept {
  const double h = 0.5 * settings_.time_step;
  start_force_evaluation(k, h * particles_.inverse_mass(k), h * particles_.inverse_inertia(k));
}

void FlowSimulation::start_force_evaluation(std::size_t k, double half_kick,
                                            double half_spin_kick) noexcept {
  // v(t + dt) predicted from the half-step velocity and the previous force (see
  // integrate/velocity_verlet.hpp), then the force restarts from gravity.
  ParticleStore& p = particles_;
  velocity_estimate_[k] = p.velocity[k] + p.force[k] * half_kick;
  angular_velocity_estimate_[k] = p.angular_velocity[k] + p.torque[k] * half_spin_kick;
  p.force[k] = settings_.gravity * p.mass[k];
  p.torque[k] = {};
}

VerletPassArrays FlowSimulation::verlet_pass_arrays() noexcept {
  ParticleStore& p = particles_;
  const VerletList::Snapshot& built = list_.snapshot();
  return {p.position.data(),
          p.velocity.data(),
          p.angular_velocity.data(),
          p.force.data(),
          p.torque.data(),
          p.radius.data(),
          p.mass.data(),
          velocity_estimate_.data(),
          angular_velocity_estimate_.data(),
          built.position_at_build.data(),
          built.build_origin,
          built.skin,
          settings_.gravity,
          settings_.time_step};
}

void FlowSimulation::step() {
  const double dt = settings_.time_step;
  const double h = 0.5 * dt;
  ParticleStore& p = particles_;
  const std::size_t n = own_count();
  bool moved = false;
  // Half kick, drift, the skin test and the start of the force evaluation in one pass; whole
  // blocks of particles through the vectorised pass where the processor has it (the same bits).
  const std::size_t vectorised =
      verlet_passes_simd_available() && list_.built_for(p.size()) ? n - n % verlet_pass_block : 0;
  const VerletPassArrays arrays = verlet_pass_arrays();
#pragma omp parallel for schedule(static) reduction(||       \
                                                    : moved) \
    num_threads(settings_.threads) if (vectorised >= parallel_particle_threshold)
  for (std::size_t first = 0; first < vectorised; first += verlet_pass_block)
    moved = open_step_block(arrays, first) || moved;
#pragma omp parallel for schedule(static) reduction(||       \
                                                    : moved) \
    num_threads(settings_.threads) if (n - vectorised >= parallel_particle_threshold)
  for (std::size_t k = vectorised; k < n; ++k) {
    // The kick factors serve the half kick and the prediction (one division, not two).
    const double half_kick = h * p.inverse_mass(k);
    const double half_spin_kick = h * p.inverse_inertia(k);
    p.velocity[k] += p.force[k] * half_kick;
    p.angular_velocity[k] += p.torque[k] * half_spin_kick;
    p.position[k] += p.velocity[k] * dt;
    moved = moved || list_.moved_too_far(k, p.position[k]);
    start_force_evaluation(k, half_kick, half_spin_kick);
  }
  ++step_count_;
  // step x dt, not a sum of steps: the time of step n is the same whichever run reached it.
  time_ = static_cast<double>(step_count_) * dt;
  if (decomposition_) moved = decomposition_->group->any(moved);
  if (moved || !list_.built_for(p.size())) rebuild();
  compute_forces(true);
}

template <class Model, ContactLaw Law>
FlowSimulation::WallJump FlowSimulation::add_wall_forces(std::size_t k, const Model& model,
                                                         const Law& law,
                                                         std::vector<CreatedWallContact>& created,
                                                         std::span<double> taken,
                                                         std::span<WallLoad> loads) {
  ParticleStore& p = particles_;
  WallJump jump;
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    WallLiquid liquid{p.liquid_volume[k], walls_[w].film_thickness, taken[w]};
    // A non-wettable wall meets every particle through the dry contact alone.
    const bool wet_link = walls_[w].wettable;
    if (wet_link && k < scratch_.films.size()) liquid.known = scratch_.films[k];  // the loop's
    // Beyond the reach no link can exist (one that did ends in end_wall_links): no lookup, and
    // for most particles not even the full contact geometry.
    const double reach = wet_link ? wall_reach(model, p.radius[k], liquid) : 0.0;
    if (wall_gap_lower_bound(walls_now_[w], p.position[k], p.radius[k], 0.0) >= reach) continue;
    const WallLinkSite site{k, w, wet_link, liquid, created, loads[w], jump};
    if (const auto* mesh = std::get_if<MeshWall>(&walls_now_[w])) {
      add_mesh_links(site, *mesh, reach, model, law);
      continue;
    }
    const auto contact = wall_contact(walls_now_[w], p.position[k], p.radius[k], 0.0, reach);
    // On a cylinder's axis: a link there ends (end_wall_links).
    if (!contact || contact->gap >= reach) continue;
    const WallLinkKey key{p.id[k], 0};
    add_wall_link(site, *contact, key, wall_states_[w].find(key), model, law);
  }
  return jump;
}

template <class Model, ContactLaw Law>
void FlowSimulation::add_mesh_links(const WallLinkSite& site, const MeshWall& mesh, double reach,
                                    const Model& model, const Law& law) {
  const ParticleStore& p = particles_;
  const std::size_t k = site.particle;
  const std::span<const MeshContact> found = mesh_contacts(mesh, p.position[k], p.radius[k], reach);
  // The particle's links with the mesh from the last evaluation. A link's contact index is the
  // lowest one free when it formed; those of links that end this evaluation are still taken, so
  // the indices stay below twice the most contacts.
  WallLinkTable& links = wall_states_[site.wall];
  const ParticleId id = p.id[k];
  const std::uint32_t indices = links.has_extra_links(id) ? 2 * max_mesh_contacts : 1;
  constexpr std::size_t most = 2 * max_mesh_contacts;
  std::array<std::uint32_t, most> held_index;  // filled up to held_count
  std::array<WallContactState*, most> held_state;
  std::size_t held_count = 0;
  for (std::uint32_t c = 0; c < indices; ++c) {
    if (WallContactState* s = links.find({id, c})) {
      held_index[held_count] = c;
      held_state[held_count++] = s;
    }
  }
  // Each contact continues the link whose normal is nearest to its own, within the angle that
  // merges a gently curved surface's faces (a contact jumps by less than it from face to face);
  // the contacts of one evaluation are farther apart than that, so no two take one link.
  const double continues = mesh_link_continues_[site.wall];
  std::array<bool, most> taken{};
  std::uint32_t next_free = 0;
  for (const MeshContact& local : found) {
    const WallContactGeometry contact = placed_contact(mesh, local, p.radius[k]);
    if (contact.gap >= reach) continue;
    std::size_t best = held_count;
    double best_alignment = continues;
    for (std::size_t h = 0; h < held_count; ++h) {
      if (taken[h]) continue;
      const Vec3& n = held_state[h]->normal;
      const bool unknown = n.x == 0.0 && n.y == 0.0 && n.z == 0.0;
      const double alignment = unknown ? 1.0 : dot(n, contact.normal);
      if (alignment >= best_alignment) {
        best = h;
        best_alignment = alignment;
      }
    }
    if (best < held_count) {
      taken[best] = true;
      add_wall_link(site, contact, {id, held_index[best]}, held_state[best], model, law);
      continue;
    }
    // A new link takes the lowest index no link of the particle holds.
    const auto in_use = [&](std::uint32_t index) {
      return std::find(held_index.begin(),
                       held_index.begin() + static_cast<std::ptrdiff_t>(held_count),
                       index) != held_index.begin() + static_cast<std::ptrdiff_t>(held_count);
    };
    while (in_use(next_free)) ++next_free;
    add_wall_link(site, contact, {id, next_free++}, nullptr, model, law);
  }
}

template <class Model, ContactLaw Law>
void FlowSimulation::add_wall_link(const WallLinkSite& site, const WallContactGeometry& contact,
                                   const WallLinkKey& key, WallContactState* held,
                                   const Model& model, const Law& law) {
  ParticleStore& p = particles_;
  const std::size_t k = site.particle;
  const std::size_t w = site.wall;
  const PairMaterial& m = wall_materials_[w][p.material[k]];
  // The wall is a sphere of infinite radius and mass (liquid/wall_liquid.hpp).
  PairGeometry g = wall_pair_geometry(contact.normal, contact.gap, p.radius[k], p.mass[k]);
  g.relative_velocity = velocity_estimate_[k] - contact.wall_velocity;
  g.approach_speed = dot(g.relative_velocity, g.normal);
  g.tangential_velocity = g.relative_velocity - g.normal * g.approach_speed +
                          cross(angular_velocity_estimate_[k] * p.radius[k], g.normal);
  // Concurrent lookups only; new links enter the table after the loop.
  WallContactState fresh;
  WallContactState& state = held != nullptr ? *held : fresh;
  const bool touching = g.gap < 0.0;
  double normal = 0.0;
  Vec3 tangential;
  if (touching) {
    normal = law.normal_force(g, m);
    if (m.friction > 0.0) {
      tangential =
          mindlin_tangential_force(g, m, normal, state.tangential_spring, settings_.time_step);
    }
  } else {
    state.tangential_spring = {};
  }
  const PairResponse r =
      site.wet
          ? wall_liquid_response(model, g, m, state.liquid, site.liquid, settings_.time_step)
          : wall_liquid_response(dry_model, g, m, state.liquid, site.liquid, settings_.time_step);
  if (!touching && r.finished) return;  // nothing acts; an existing link ends
  state.in_contact = touching;
  state.last_step = step_count_;
  state.normal = contact.normal;
  if (held == nullptr) site.created.push_back({w, key, fresh});
  tangential += r.tangential;
  const Vec3 on_particle = tangential - g.normal * (normal + r.viscous + r.capillary);
  p.force[k] += on_particle;
  p.torque[k] += cross(g.normal, tangential) * g.lever_arm_i;
  // The reaction on the wall, at the wall's surface point of the contact.
  Vec3 on_wall = -on_particle;
  Vec3 rolling;
  if (touching && m.rolling_friction > 0.0) {
    rolling = rolling_resistance_torque(angular_velocity_estimate_[k] - contact.wall_spin, m,
                                        g.effective_radius, normal);
    p.torque[k] += rolling;
  }
  if (r.impulse != 0.0) {
    // As the pair rebounds: a jump at impulse_lead_time before the end of the step.
    const Vec3 dv = g.normal * (-r.impulse * p.inverse_mass(k));
    site.jump.velocity += dv;
    site.jump.position += dv * r.impulse_lead_time;
    site.jump.happened = true;
    on_wall += g.normal * (r.impulse / settings_.time_step);
  }
  const Vec3 surface_point = p.position[k] + g.normal * (p.radius[k] + contact.gap);
  site.load.force += on_wall;
  site.load.torque += cross(surface_point - wall_reference_[w], on_wall) - rolling;
}

void FlowSimulation::update_wall_screens() {
  wall_screens_.clear();
  // The Davis models' wall reach depends on the films: they are not screened.
  const double reach_per_radius =
      std::visit([](const auto& m) { return m.wall_reach_per_radius(); }, model_);
  if (reach_per_radius < 0.0) return;
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const double reach = walls_[w].wettable ? reach_per_radius : 0.0;
    if (const auto* mesh = std::get_if<MeshWall>(&walls_now_[w])) {
      const Vec3 shift = mesh->offset;  // (q - pivot) + pivot + offset, unturned
      wall_screens_.push_back({Vec3{}, Vec3{}, reach, mesh, !mesh->rotated, mesh->box_lo + shift,
                               mesh->box_hi + shift});
      continue;
    }
    const auto* plane = std::get_if<PlaneWall>(&walls_now_[w]);
    if (plane == nullptr || plane->hole_radius > 0.0) {
      wall_screens_.clear();
      return;
    }
    wall_screens_.push_back(
        {plane_point_at(*plane, 0.0), plane->normal, reach, nullptr, false, {}, {}});
  }
}

bool FlowSimulation::beyond_every_wall(std::size_t first, std::size_t last) const noexcept {
  if (wall_screens_.size() != walls_.size()) return false;
  const ParticleStore& p = particles_;
  for (const WallScreen& w : wall_screens_) {
    // may_touch_a_wall's test for each particle, without a branch per particle.
    bool all_beyond = true;
    if (w.mesh != nullptr) {
      // Most blocks are clearly beyond; only one near the mesh's box takes the exact test.
      if (w.box_in_place) {
        for (std::size_t q = first; q < last; ++q) {
          const double r = p.radius[q];
          all_beyond &=
              box_clearly_beyond(w.box_lo, w.box_hi, p.position[q], r, w.reach_per_radius * r);
        }
      } else {
        for (std::size_t q = first; q < last; ++q) {
          const double r = p.radius[q];
          all_beyond &= mesh_clearly_beyond(*w.mesh, p.position[q], r, w.reach_per_radius * r);
        }
      }
      if (!all_beyond) {
        all_beyond = true;
        for (std::size_t q = first; q < last; ++q) {
          const double r = p.radius[q];
          all_beyond &= mesh_beyond(*w.mesh, p.position[q], r, w.reach_per_radius * r);
        }
      }
    } else {
      for (std::size_t q = first; q < last; ++q) {
        const double r = p.radius[q];
        all_beyond &= plane_height(w.point, w.normal, p.position[q]) - r >= w.reach_per_radius * r;
      }
    }
    if (!all_beyond) return false;
  }
  return true;
}

bool FlowSimulation::may_touch_a_wall(std::size_t k) const noexcept {
  if (wall_screens_.size() != walls_.size()) return true;
  const Vec3& x = particles_.position[k];
  const double r = particles_.radius[k];
  for (const WallScreen& w : wall_screens_) {
    // add_wall_forces' skip test: wall_gap_lower_bound >= wall_reach.
    const bool beyond = w.mesh != nullptr
                            ? mesh_beyond(*w.mesh, x, r, w.reach_per_radius * r)
                            : plane_height(w.point, w.normal, x) - r >= w.reach_per_radius * r;
    if (!beyond) return true;
  }
  return false;
}

void FlowSimulation::end_wall_links() {
  // Links not kept this evaluation end. One that still holds a bridge (the particle jumped past
  // the reach, or sits on a cylinder's axis) gives its liquid back here, in id order.
  std::vector<std::pair<ParticleId, double>> returned;
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    std::vector<std::pair<WallLinkKey, const WallLiquidState*>> orphans;
    for (const auto& [key, st] : wall_states_[w])
      if (st.last_step != step_count_ && st.liquid.pair.bridge_formed)
        orphans.emplace_back(key, &st.liquid);
    std::sort(orphans.begin(), orphans.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& [key, st] : orphans) {
      wall_film_taken_[w] -= st->pair.bridge_volume - st->particle_share;
      returned.emplace_back(key.id, st->particle_share);
    }
    wall_states_[w].erase_if([&](const WallLinkKey&, const WallContactState& st) {
      return st.last_step != step_count_;
    });
  }
  if (returned.empty()) return;
  std::unordered_map<ParticleId, std::size_t> slot;
  for (std::size_t k = 0; k < own_count(); ++k) slot.emplace(particles_.id[k], k);
  for (const auto& [id, volume] : returned) particles_.liquid_volume[slot.at(id)] += volume;
}

void FlowSimulation::close_step(std::size_t first, std::size_t last, const VerletPassArrays& arrays,
                                bool vectorised) noexcept {
  ParticleStore& p = particles_;
  const double h = 0.5 * settings_.time_step;
  const std::size_t whole =
      vectorised ? first + (last - first) / verlet_pass_block * verlet_pass_block : first;
  for (std::size_t block = first; block < whole; block += verlet_pass_block)
    close_step_block(arrays, block);
  for (std::size_t q = whole; q < last; ++q) {
    p.velocity[q] += p.force[q] * (h * p.inverse_mass(q));
    p.angular_velocity[q] += p.torque[q] * (h * p.inverse_inertia(q));
  }
}

template <class Model, ContactLaw Law>
void FlowSimulation::finish_particles(std::size_t first, std::size_t last, std::size_t thread,
                                      const Model& model, const Law& law, bool closing_kick,
                                      const VerletPassArrays& arrays, bool vectorised) {
  ParticleStore& p = particles_;
  std::vector<std::pair<std::size_t, WallJump>>& jumps = wall_jumps_[thread];
  jumps.clear();
  if (!walls_.empty() && !beyond_every_wall(first, last)) {
    for (std::size_t q = first; q < last; ++q) {
      if (!may_touch_a_wall(q)) continue;
      const std::size_t block = first / finish_block * walls_.size();
      const WallJump jump =
          add_wall_forces(q, model, law, created_[thread],
                          std::span(wall_taken_change_).subspan(block, walls_.size()),
                          std::span(wall_load_change_).subspan(block, walls_.size()));
      if (jump.happened) jumps.emplace_back(q, jump);
    }
  }
  if (closing_kick) close_step(first, last, arrays, vectorised);
  // A rebound is a jump, not a force of the step: after the closing kick, as the pairs'.
  for (const auto& [q, jump] : jumps) {
    p.velocity[q] += jump.velocity;
    p.position[q] += jump.position;
  }
}

void FlowSimulation::finish_own_particles(bool closing_kick) {
  const VerletPassArrays arrays = verlet_pass_arrays();
  const bool vectorised = verlet_passes_simd_available();
  const std::size_t owned = own_count();
  const std::size_t blocks = (owned + finish_block - 1) / finish_block;
  const int team = owned >= parallel_particle_threshold ? settings_.threads : 1;
  std::visit(
      [&](const auto& model, const auto& law) {
#pragma omp parallel for schedule(static) num_threads(team)
        for (std::size_t b = 0; b < blocks; ++b) {
          finish_particles(b * finish_block, std::min(owned, (b + 1) * finish_block),
                           static_cast<std::size_t>(omp_get_thread_num()), model, law, closing_kick,
                           arrays, vectorised);
        }
      },
      model_, law_);
}

void FlowSimulation::compute_forces(bool closing_kick) {
  if (decomposition_) {
    compute_forces_decomposed(closing_kick);
    return;
  }
  ParticleStore& p = particles_;
  const VerletPassArrays arrays = verlet_pass_arrays();
  const bool vectorised = verlet_passes_simd_available();
  const std::size_t finish_blocks = start_wall_evaluation(p.size());
  std::visit(
      [&](const auto& model, const auto& law) {
        const auto finish = [&](std::size_t first, std::size_t last, std::size_t thread) {
          finish_particles(first, last, thread, model, law, closing_kick, arrays, vectorised);
        };
        accumulate_list_pair_forces(model, law, p, velocity_estimate_, angular_velocity_estimate_,
                                    list_, materials_, settings_.time_step, reach_, wet_,
                                    settings_.threads, scratch_, finish);
      },
      model_, law_);
  finish_wall_evaluation(finish_blocks);
}

std::size_t FlowSimulation::start_wall_evaluation(std::size_t finished) {
  created_.resize(static_cast<std::size_t>(settings_.threads));
  for (auto& c : created_) c.clear();
  // Per finish block, not per thread: the sums then do not depend on which thread finished
  // which block, nor on the thread count.
  const std::size_t finish_blocks = (finished + finish_block - 1) / finish_block;
  wall_taken_change_.assign(walls_.empty() ? 0 : finish_blocks * walls_.size(), 0.0);
  wall_load_change_.assign(walls_.empty() ? 0 : finish_blocks * walls_.size(), WallLoad{});
  wall_jumps_.resize(static_cast<std::size_t>(settings_.threads));
  place_walls();
  wall_reference_.resize(walls_.size());
  mesh_link_continues_.resize(walls_.size());
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    wall_reference_[w] = load_reference_point(walls_now_[w]);
    if (const auto* mesh = std::get_if<MeshWall>(&walls_now_[w]))
      mesh_link_continues_[w] =
          std::cos(std::max(mesh->flat_angle, TriangleMesh::default_flat_angle));
  }
  update_wall_screens();
  return finish_blocks;
}

void FlowSimulation::finish_wall_evaluation(std::size_t finish_blocks) {
  wall_loads_.assign(walls_.size(), WallLoad{});
  if (walls_.empty()) return;
  // New contacts enter and ended ones leave the maps outside the parallel loop.
  for (auto& per_thread : created_)
    for (const CreatedWallContact& c : per_thread) wall_states_[c.wall].insert(c.key, c.state);
  for (std::size_t b = 0; b < finish_blocks; ++b)  // block order: reproducible sums
    for (std::size_t w = 0; w < walls_.size(); ++w) {
      wall_film_taken_[w] += wall_taken_change_[b * walls_.size() + w];
      wall_loads_[w].force += wall_load_change_[b * walls_.size() + w].force;
      wall_loads_[w].torque += wall_load_change_[b * walls_.size() + w].torque;
    }
  end_wall_links();
}

FlowStatistics FlowSimulation::statistics() const {
  FlowStatistics s;
  const ParticleStore& p = particles_;
  for (std::size_t k = 0; k < own_count(); ++k) {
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
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    // In id order, so that a restarted run (maps rebuilt in another order) sums the same bits.
    std::vector<std::pair<WallLinkKey, double>> bridges;
    for (const auto& [key, st] : wall_states_[w]) {
      if (st.in_contact) ++s.wall_contacts;
      if (st.liquid.pair.bridge_formed) bridges.emplace_back(key, st.liquid.pair.bridge_volume);
    }
    std::sort(bridges.begin(), bridges.end());
    s.wall_bridges += bridges.size();
    for (const auto& b : bridges) s.wall_bridge_liquid += b.second;
    s.wall_film_taken += wall_film_taken_[w];
  }
  s.wall_film_taken += retired_wall_film_taken_;
  s.removed_liquid = removed_liquid_;
  if (decomposition_) sum_over_processes(s, linked);
  if (particle_count() > 0)
    s.mean_coordination = 2.0 * static_cast<double>(linked) / static_cast<double>(particle_count());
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
  return std::visit([&](const auto& law) { return law.normal_force(g, m); }, law_);
}

double FlowSimulation::stored_elastic_energy_bound() const {
  const ParticleStore& p = particles_;
  double energy = 0.0;
  for (std::size_t k = 0; k < list_.pair_count(); ++k) {
    const std::uint32_t i = list_.first(k);
    const std::uint32_t j = list_.second(k);
    const Vec3 d = p.position[j] + list_.shift(k) - p.position[i];
    const double depth = p.radius[i] + p.radius[j] - norm(d);
    if (depth > 0.0) energy += elastic_contact_force(k) * depth;
  }
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    for (std::size_t k = 0; k < own_count(); ++k) {
      const auto contact = wall_contact(walls_now_[w], p.position[k], p.radius[k], 0.0);
      if (!contact || contact->gap >= 0.0) continue;
      const PairGeometry g =
          wall_pair_geometry(contact->normal, contact->gap, p.radius[k], p.mass[k]);
      const PairMaterial& m = wall_materials_[w][p.material[k]];
      energy +=
          std::visit([&](const auto& law) { return law.normal_force(g, m); }, law_) * -contact->gap;
    }
  }
  if (decomposition_) {
    double total[1] = {energy};
    decomposition_->group->sum_in_place(std::span<double>(total));
    energy = total[0];
  }
  return energy;
}

std::vector<std::uint32_t> FlowSimulation::coordination() const {
  std::vector<std::uint32_t> z(particles_.size(), 0);
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    for (std::size_t k = list_.pairs_from(i); k < list_.pairs_from(i + 1); ++k) {
      const PairState st = list_.state(k);
      if (!st.active || !(st.in_contact || st.bridge_formed)) continue;
      ++z[i];
      ++z[list_.second(k)];
    }
  }
  return z;
}

}  // namespace pendular
