#include "pendular/experiments/model_setup.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <type_traits>

#include "pendular/core/constants.hpp"
#include "pendular/core/error.hpp"
#include "pendular/io/config.hpp"

namespace pendular {

CapillaryLaw capillary_law_from_name(std::string_view name) {
  for (std::size_t k = 0; k < capillary_law_names.size(); ++k) {
    if (capillary_law_names[k] == name) return static_cast<CapillaryLaw>(k);
  }
  throw InputError(fmt::format("key 'model.capillary_law': unknown capillary law '{}'; valid: {}",
                               name, fmt::join(capillary_law_names, ", ")));
}

ModelSelection model_selection_from(const Config& c) {
  ModelSelection s;
  s.contact_law = c.text("contact.model");
  s.characteristic_velocity = c.real("contact.characteristic_velocity");
  s.pair_model = c.text("model.name");
  LiquidProperties& liquid = s.nase.liquid;
  liquid.viscosity = c.real("liquid.viscosity");
  liquid.surface_tension = c.real("liquid.surface_tension");
  liquid.contact_angle = c.real("liquid.contact_angle") * pi / 180.0;
  s.nase.min_separation_ratio = c.real("model.min_separation_ratio");
  s.nase.max_separation_ratio = c.real("model.max_separation_ratio");
  s.nase.bridge_volume_fraction = c.real("model.bridge_volume_fraction");
  s.nase.capillary = c.boolean("model.capillary");
  s.nase.capillary_law = capillary_law_from_name(c.text("model.capillary_law"));
  s.fixed_gap.min_gap_ratio = c.real("model.min_gap_ratio");
  if (c.has_value("model.min_gap")) s.fixed_gap.min_gap = c.real("model.min_gap");
  s.glass_transition.glass_transition_pressure = c.real("model.glass_transition_pressure");
  return s;
}

AnyContactLaw make_contact_law(const ModelSelection& s) {
  AnyContactLaw law;
  if (!make_contact_law(s.contact_law, law)) {
    throw InputError(fmt::format("unknown contact law '{}'; valid: {}", s.contact_law,
                                 fmt::join(contact_law_names(), ", ")));
  }
  if (auto* hooke = std::get_if<HookeContact>(&law)) {
    hooke->characteristic_velocity = s.characteristic_velocity;
  }
  return law;
}

AnyPairModel make_pair_model(const ModelSelection& s) {
  AnyPairModel model;
  if (!make_pair_model(s.pair_model, model)) {
    throw InputError(fmt::format("unknown model '{}'; valid: {}", s.pair_model,
                                 fmt::join(pair_model_names(), ", ")));
  }
  std::visit(
      [&](auto& m) {
        using M = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<M, EasoModel> || std::is_same_v<M, WashinoModel>) {
          m.set_params(s.nase);
        } else if constexpr (std::is_same_v<M, DavisOgModel>) {
          m.liquid = s.nase.liquid;
          m.rebound_gap = s.fixed_gap;
        } else if constexpr (std::is_same_v<M, DavisPgtModel>) {
          m.liquid = s.nase.liquid;
          m.rebound_gap = s.glass_transition;
        }
      },
      model);
  return model;
}

}  // namespace pendular
