#pragma once
// One candidate pair of the many-particle loop once its geometry is known: the interaction test,
// the pair model with friction, and what the pair adds to the force, torque and film-change
// buffers and to the rebound list. The scalar loop runs it for every pair; the vectorised wet
// kernel for the lanes that leave its common path (a bridge forming or rupturing), so that both
// give the same bits.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "pendular/contact/contact_law.hpp"
#include "pendular/contact/material.hpp"
#include "pendular/core/pair_state_store.hpp"
#include "pendular/force/pair_kernel.hpp"
#include "pendular/liquid/film_thickness_table.hpp"

namespace pendular {

/// A hard-sphere rebound found in the loop, applied after it.
struct PendingImpulse {
  std::size_t pair = 0;  ///< list index, for a fixed application order
  std::uint32_t i = 0;
  std::uint32_t j = 0;
  Vec3 normal;
  double impulse = 0.0;
  double lead_time = 0.0;
};

/// gap < interaction_range, through the model's cheaper test where it has one.
template <class Model>
[[nodiscard]] bool within_interaction_range(const Model& model, const PairGeometry& g,
                                            const PairLiquid& liquid) noexcept {
  if constexpr (requires { model.within_interaction_range(g, liquid); }) {
    return model.within_interaction_range(g, liquid);
  } else {
    return g.gap < model.interaction_range(g, liquid);
  }
}

/// What one thread's pairs did to the liquid in an evaluation.
struct LiquidEvents {
  std::size_t formed = 0;  ///< bridges formed
  std::size_t moved = 0;   ///< pairs that changed a film (a bridge formed or ruptured)
};

/// Where one thread's pairs add what they produce.
struct ListPairSinks {
  /// Slot q's force, torque and film change are at [q - first_slot] (a thread's buffers cover
  /// only the slots that another thread may add to as well).
  Vec3* force = nullptr;
  Vec3* torque = nullptr;
  double* liquid_change = nullptr;  ///< film changes (m^3); null for a dry run
  std::size_t first_slot = 0;
  LiquidEvents* events = nullptr;  ///< the thread's, for this evaluation
  std::vector<PendingImpulse>* impulses = nullptr;
};

/// The pair at list slot k, (i, j), with geometry g; `film` holds the films at the start of the
/// evaluation (no pair sees another's transfers of the same step), `thickness` their thickness
/// where the model's parts need it (else null).
template <class Model, ContactLaw Law>
[[gnu::always_inline]] inline void evaluate_list_pair(
    const Model& model, const Law& law, const PairGeometry& g, std::size_t k, std::uint32_t i,
    std::uint32_t j, PairState& state, const double* film, const PairMaterial& m,
    const Vec3& relative_spin, double dt, const ListPairSinks& out,
    const FilmThicknessTable* thickness = nullptr) noexcept {
  double film_i = film[i];
  double film_j = film[j];
  PairLiquid liquid{film_i, film_j};
  if (thickness != nullptr) {
    liquid.known_i = (*thickness)[i];
    liquid.known_j = (*thickness)[j];
  }
  if (!state.active && !within_interaction_range(model, g, liquid)) return;
  state.active = true;
  const bool had_bridge = state.bridge_formed;
  Vec3 rolling_torque;
  const PairResponse r =
      evaluate_pair(model, law, g, m, state, liquid, relative_spin, dt, rolling_torque);
  const PairForces f = pair_forces(g, r, rolling_torque);
  out.force[i - out.first_slot] += f.on_i;
  out.force[j - out.first_slot] -= f.on_i;
  out.torque[i - out.first_slot] += f.torque_i;
  out.torque[j - out.first_slot] += f.torque_j;
  if (out.liquid_change != nullptr) {
    out.liquid_change[i - out.first_slot] += film_i - film[i];
    out.liquid_change[j - out.first_slot] += film_j - film[j];
    out.events->moved += film_i != film[i] || film_j != film[j] ? 1 : 0;
    state.bridge_formed_now = state.bridge_formed && !had_bridge;
    if (state.bridge_formed_now) ++out.events->formed;
  }
  if (r.impulse != 0.0)
    out.impulses->push_back({k, i, j, g.normal, r.impulse, r.impulse_lead_time});
  if (r.finished) state = PairState{};
}

}  // namespace pendular
