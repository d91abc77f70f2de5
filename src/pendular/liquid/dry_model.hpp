#pragma once
// The "dry" pair model: the solid contact law alone, no liquid.
#include <string_view>

#include "pendular/contact/contact_law.hpp"
#include "pendular/core/pair_state_store.hpp"
#include "pendular/force/pair_response.hpp"
#include "pendular/liquid/pair_liquid.hpp"

namespace pendular {

struct DryModel {
  static constexpr std::string_view name = "dry";
  static constexpr std::string_view summary = "solid contact only (the contact.model law)";

  /// Largest gap at which a pair without history starts to interact (m).
  [[nodiscard]] double interaction_range(const PairGeometry&, const PairLiquid&) const noexcept {
    return 0.0;
  }

  /// Only solid contact (gap 0, always an event) changes the force.
  [[nodiscard]] EventGaps event_gaps(const PairGeometry&, const PairState*,
                                     const PairLiquid&) const noexcept {
    return {0.0, 0.0};
  }

  /// A dry pair is never bound: the elastic contact always gives the momentum back.
  [[nodiscard]] bool provably_bound(const PairGeometry&, const PairState&, const PairLiquid&,
                                    double /*contact_spring_force*/) const noexcept {
    return false;
  }

  template <ContactLaw Law>
  [[nodiscard]] PairResponse evaluate(const Law& law, const PairGeometry& g, const PairMaterial& m,
                                      PairState& state, PairLiquid& /*liquid*/,
                                      double /*dt*/) const noexcept {
    PairResponse r;
    if (g.gap < 0.0) {
      state.in_contact = true;
      state.ever_touched = true;
      r.contact = law.normal_force(g, m);
    } else {
      state.in_contact = false;
      r.finished = true;
    }
    return r;
  }
};

}  // namespace pendular
