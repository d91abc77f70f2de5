#include "pendular/contact/contact_law.hpp"

#include <utility>

namespace pendular {

static_assert(ContactLaw<HertzContact>);
static_assert(ContactLaw<HookeContact>);

namespace {
template <std::size_t... I>
std::vector<std::string_view> names_of(std::index_sequence<I...>) {
  return {std::variant_alternative_t<I, AnyContactLaw>::name...};
}

template <std::size_t... I>
bool make_by_name(std::string_view name, AnyContactLaw& out, std::index_sequence<I...>) {
  return ((std::variant_alternative_t<I, AnyContactLaw>::name == name ? (out.emplace<I>(), true)
                                                                      : false) ||
          ...);
}
}  // namespace

std::vector<std::string_view> contact_law_names() {
  return names_of(std::make_index_sequence<std::variant_size_v<AnyContactLaw>>{});
}

bool make_contact_law(std::string_view name, AnyContactLaw& out) {
  return make_by_name(name, out, std::make_index_sequence<std::variant_size_v<AnyContactLaw>>{});
}

}  // namespace pendular
