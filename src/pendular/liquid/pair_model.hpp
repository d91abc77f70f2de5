#pragma once
// The pair-model slot (`model.name`): how liquid acts between two particles, composed with the
// solid contact law. A std::variant chosen by name at set-up; the engine visits it once per step.
#include <concepts>
#include <string_view>
#include <variant>
#include <vector>

#include "pendular/liquid/dry_model.hpp"

namespace pendular {

template <class M>
concept PairModel = requires(const M model, const HertzContact& law, const PairGeometry& g,
                             const PairMaterial& m, PairState& s) {
  { M::name } -> std::convertible_to<std::string_view>;
  { M::summary } -> std::convertible_to<std::string_view>;
  { model.interaction_range(g) }
  noexcept->std::same_as<double>;
  { model.evaluate(law, g, m, s) }
  noexcept->std::same_as<PairResponse>;
};

using AnyPairModel = std::variant<DryModel>;

std::vector<std::string_view> pair_model_names();
bool make_pair_model(std::string_view name, AnyPairModel& out);

}  // namespace pendular
