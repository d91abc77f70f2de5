#pragma once
// The physical state a run starts from, checked before the engine is built (docs/hardening.md,
// "Checked before a run"): what passes every key's range but cannot run right is refused with
// the particles named, exit 2, instead of a run that writes NaN or loses its particles.
//   - a particle whose derived mass or moment of inertia is not a positive finite number
//     (a radius of 5e-324 m passes "(0, 1] m" but has no mass);
//   - coincident particles (the contact normal is undefined), and particles that overlap by
//     more than 1 % of the smaller radius unless simulation.allow_initial_overlap (a packing
//     taken from a settled run overlaps by far less);
//   - a particle behind or deep inside a wall;
//   - gravity along a closed axis that no wall confines (every particle would fall out of the
//     domain) unless simulation.allow_unconfined_fall.
#include <cstddef>
#include <span>

#include "pendular/core/particle_store.hpp"
#include "pendular/scenario/scenario_spec.hpp"

namespace pendular {

/// Where an inserted particle came from, for messages.
struct ParticleOrigin {
  /// `group` of a particle already in the run when a stage inserts others.
  static constexpr std::size_t in_the_run = static_cast<std::size_t>(-1);
  std::size_t group = 0;  ///< index of its [[insert]] group
  std::size_t index = 0;  ///< within the group (a sphere file's data row, from 0)
};

/// Each particle alone, before anything derives a time scale from it: inside the domain along
/// its closed axes, with a positive finite mass and moment of inertia. Throws InputError naming
/// the scenario, the particle and the way out. `origins[id]` is where the particle with that id
/// came from.
void check_particles_as_inserted(const ScenarioSpec& spec, const ParticleStore& particles,
                                 std::span<const ParticleOrigin> origins,
                                 std::size_t first_checked = 0);

/// Overlaps, walls and confinement; the same errors. Only the particles from slot
/// `first_checked` on are checked (those a stage inserts; the run's own may overlap a little).
void check_initial_state(const ScenarioSpec& spec, const ParticleStore& particles,
                         std::span<const ParticleOrigin> origins, std::size_t first_checked = 0);

/// Gravity along a closed axis that no wall confines; the set-up of every stage is checked.
void check_confinement(const ScenarioSpec& spec);

/// An overlap deeper than this fraction of the smaller radius is refused.
inline constexpr double allowed_initial_overlap = 0.01;

}  // namespace pendular
