#pragma once
// The dry (solid) contact law slot: a compile-time concept, a std::variant of the alternatives,
// and a by-name registry that folds over the variant. The pair loop is instantiated per law, so
// there is no virtual call per contact.
#include <concepts>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "pendular/contact/hertz.hpp"
#include "pendular/contact/hooke.hpp"

namespace pendular {

template <class L>
concept ContactLaw = requires(const L law, const PairGeometry& g, const PairMaterial& m) {
  { L::name } -> std::convertible_to<std::string_view>;
  { L::summary } -> std::convertible_to<std::string_view>;
  { law.normal_force(g, m) }
  noexcept->std::same_as<double>;
  { law.normal_force_parts(g, m) }
  noexcept->std::same_as<NormalForceParts>;
};

using AnyContactLaw = std::variant<HertzContact, HookeContact>;

/// Names of all contact laws, in variant order.
std::vector<std::string_view> contact_law_names();

/// Default-constructed law of the given name; nullopt-like failure is reported by the caller
/// through `contact_law_names()`. Returns false if the name is unknown.
bool make_contact_law(std::string_view name, AnyContactLaw& out);

}  // namespace pendular
