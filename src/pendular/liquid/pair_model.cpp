#include "pendular/liquid/pair_model.hpp"

#include <utility>

namespace pendular {

static_assert(PairModel<DryModel>);
static_assert(PairModel<EasoModel>);
static_assert(PairModel<WashinoModel>);
static_assert(PairModel<DavisOgModel>);
static_assert(PairModel<DavisPgtModel>);

namespace {
template <std::size_t... I>
std::vector<std::string_view> names_of(std::index_sequence<I...>) {
  return {std::variant_alternative_t<I, AnyPairModel>::name...};
}
template <std::size_t... I>
bool make_by_name(std::string_view name, AnyPairModel& out, std::index_sequence<I...>) {
  return ((std::variant_alternative_t<I, AnyPairModel>::name == name ? (out.emplace<I>(), true)
                                                                     : false) ||
          ...);
}
}  // namespace

std::vector<std::string_view> pair_model_names() {
  return names_of(std::make_index_sequence<std::variant_size_v<AnyPairModel>>{});
}

bool make_pair_model(std::string_view name, AnyPairModel& out) {
  return make_by_name(name, out, std::make_index_sequence<std::variant_size_v<AnyPairModel>>{});
}

}  // namespace pendular
