#pragma once
// The pair-model slot (`model.name`): how liquid acts between two particles, composed with the
// solid contact law. A std::variant chosen by name at set-up; the engine visits it once per step.
#include <concepts>
#include <string_view>
#include <variant>
#include <vector>

#include "pendular/liquid/davis_models.hpp"
#include "pendular/liquid/dry_model.hpp"
#include "pendular/liquid/nase_models.hpp"

namespace pendular {

template <class M>
concept PairModel = requires(const M model, const HertzContact& law, const PairGeometry& g,
                             const PairMaterial& m, PairState& s, PairLiquid& l) {
  { M::name } -> std::convertible_to<std::string_view>;
  { M::summary } -> std::convertible_to<std::string_view>;
  { model.interaction_range(g, l) }
  noexcept->std::same_as<double>;
  { model.evaluate(law, g, m, s, l, 1e-7) }
  noexcept->std::same_as<PairResponse>;
  { model.provably_bound(g, s, l, 0.0) }
  noexcept->std::same_as<bool>;
  { model.event_gaps(g, &s, l) }
  noexcept->std::same_as<EventGaps>;
};

using AnyPairModel = std::variant<DryModel, EasoModel, WashinoModel, DavisOgModel, DavisPgtModel>;

std::vector<std::string_view> pair_model_names();
bool make_pair_model(std::string_view name, AnyPairModel& out);

}  // namespace pendular
