#pragma once
// The contact law and pair model chosen in a config's [contact], [model] and [liquid] tables,
// shared by the two-sphere experiments and the many-particle scenarios.
#include <string>
#include <string_view>

#include "pendular/contact/contact_law.hpp"
#include "pendular/liquid/pair_model.hpp"

namespace pendular {

class Config;

struct ModelSelection {
  std::string contact_law = "hertz";  ///< contact.model
  double characteristic_velocity = 1.0;
  std::string pair_model = "dry";              ///< model.name
  NaseParameters nase;                         ///< easo / washino parameters, with the liquid
  FixedReboundGap fixed_gap;                   ///< davis-og
  GlassTransitionReboundGap glass_transition;  ///< davis-pgt
};

/// The law named as in `model.capillary_law` (capillary_law_names); InputError otherwise.
CapillaryLaw capillary_law_from_name(std::string_view name);

/// Reads contact.*, model.* and liquid.* (angles converted to radians).
ModelSelection model_selection_from(const Config& config);

/// The named law and model with their parameters; InputError for an unknown name.
AnyContactLaw make_contact_law(const ModelSelection& selection);
AnyPairModel make_pair_model(const ModelSelection& selection);

}  // namespace pendular
