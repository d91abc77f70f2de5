#include "pendular/setup/model_setup.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <array>
#include <type_traits>

#include "pendular/core/constants.hpp"
#include "pendular/core/error.hpp"
#include "pendular/io/config.hpp"

namespace pendular {

namespace {

template <class... Parts>
std::vector<std::string> names_in(PartList<Parts...> /*list*/) {
  return {std::string{Parts::name}...};
}

/// The capillary law names of CapillaryParts, in the order of the CapillaryLaw enum
/// (model_default first, as "default").
std::vector<std::string> capillary_law_choices() {
  std::vector<std::string> names = names_in(CapillaryParts{});
  names.front() = "default";  // index 0 is NoCapillary: "default" means the preset's own
  return names;
}

/// The value of `key` from the selection's parameter structs (the parts read these).
double parameter_of(const ModelSelection& s, std::string_view key) {
  if (key == "model.min_separation_ratio") return s.nase.min_separation_ratio;
  if (key == "model.max_separation_ratio") return s.nase.max_separation_ratio;
  if (key == "model.bridge_volume_fraction") return s.nase.bridge_volume_fraction;
  if (key == "model.min_gap_ratio") return s.fixed_gap.min_gap_ratio;
  if (key == "model.min_gap") return s.fixed_gap.min_gap;
  if (key == "model.glass_transition_pressure") return s.glass_transition.glass_transition_pressure;
  throw std::logic_error(fmt::format("model part reads unknown key '{}'", key));
}

PartSource source_of(const ModelSelection& s) {
  PartSource source;
  source.liquid = s.nase.liquid;
  source.real = [&s](std::string_view key) { return parameter_of(s, key); };
  source.has = [&s](std::string_view key) {
    return key != "model.min_gap" || s.fixed_gap.min_gap > 0.0;
  };
  return source;
}

/// Sets a slot to the part named `name`: a fixed part must be that part; a choice takes it.
template <class Slot, class List>
bool set_slot(Slot& slot, List list, std::string_view name) {
  if constexpr (is_choice<Slot>) {
    return choose_part(list, name, slot);
  } else {
    return Slot::name == name;
  }
}

/// The first alternative of AnyPairModel whose fixed parts are `parts` (CustomModel takes any).
template <std::size_t I = 0>
bool build_model(const PartNames& parts, const PartSource& source, AnyPairModel& out) {
  if constexpr (I == std::variant_size_v<AnyPairModel>) {
    return false;
  } else {
    using Model = std::variant_alternative_t<I, AnyPairModel>;
    Model m;
    const bool fits = set_slot(m.lubrication, LubricationParts{}, parts.lubrication) &&
                      set_slot(m.rebound, ReboundParts{}, parts.rebound) &&
                      set_slot(m.bridge, BridgeParts{}, parts.bridge) &&
                      set_slot(m.capillary, CapillaryParts{}, parts.capillary) &&
                      set_slot(m.tangential, TangentialParts{}, parts.tangential);
    if (!fits) return build_model<I + 1>(parts, source, out);
    m.configure(source);
    out = std::move(m);
    return true;
  }
}

}  // namespace

CapillaryLaw capillary_law_from_name(std::string_view name) {
  const std::vector<std::string> names = capillary_law_choices();
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (names[k] == name) return static_cast<CapillaryLaw>(k);
  }
  throw InputError(fmt::format("key 'model.capillary_law': unknown capillary law '{}'; valid: {}",
                               name, fmt::join(names, ", ")));
}

PartNames ModelSelection::parts() const {
  PartNames p;
  if (!preset_parts(pair_model, p)) {
    throw InputError(fmt::format("unknown model '{}'; valid: {}", pair_model,
                                 fmt::join(pair_model_names(), ", ")));
  }
  if (!lubrication.empty()) p.lubrication = lubrication;
  if (!rebound.empty()) p.rebound = rebound;
  if (!bridge_volume.empty()) p.bridge = bridge_volume;
  if (!tangential.empty()) p.tangential = tangential;
  if (!nase.capillary) {
    p.capillary = NoCapillary::name;
  } else if (!capillary.empty()) {
    p.capillary = capillary;
  } else if (nase.capillary_law != CapillaryLaw::model_default) {
    static const std::vector<std::string> names = capillary_law_choices();
    p.capillary = names[static_cast<std::size_t>(nase.capillary_law)];
  }
  return p;
}

std::string ModelSelection::label() const {
  const AnyPairModel model = make_pair_model(*this);
  if (!std::holds_alternative<CustomModel>(model)) {
    return std::string{std::visit([](const auto& m) { return m.name; }, model)};
  }
  const PartNames p = parts();
  return fmt::format("{}+{}+{}+{}+{}", p.lubrication, p.rebound, p.bridge, p.capillary,
                     p.tangential);
}

std::optional<CompositionProblem> composition_problem(const PartNames& p) {
  CustomModel m;
  const auto unknown = [](std::string_view key, std::string_view name, auto list) {
    return CompositionProblem{
        key, fmt::format("unknown part '{}'; valid: {}", name, fmt::join(names_in(list), ", "))};
  };
  if (!choose_part(LubricationParts{}, p.lubrication, m.lubrication))
    return unknown(slot_key::lubrication, p.lubrication, LubricationParts{});
  if (!choose_part(ReboundParts{}, p.rebound, m.rebound))
    return unknown(slot_key::rebound, p.rebound, ReboundParts{});
  if (!choose_part(BridgeParts{}, p.bridge, m.bridge))
    return unknown(slot_key::bridge, p.bridge, BridgeParts{});
  if (!choose_part(CapillaryParts{}, p.capillary, m.capillary))
    return unknown(slot_key::capillary, p.capillary, CapillaryParts{});
  if (!choose_part(TangentialParts{}, p.tangential, m.tangential))
    return unknown(slot_key::tangential, p.tangential, TangentialParts{});
  m.configure(source_of(ModelSelection{}));
  const CompositionTraits t = m.traits();
  if (!t.bridge) {
    const auto needs_bridge = [&](std::string_view key, std::string_view name) {
      return CompositionProblem{
          key, fmt::format("{} = \"{}\" acts through a liquid bridge, but model.bridge_volume is "
                           "\"none\"; choose \"easo\" or \"washino\" (or a part that needs no "
                           "bridge)",
                           key, name)};
    };
    if (t.lubrication_on_bridge) return needs_bridge(slot_key::lubrication, p.lubrication);
    if (t.capillary) return needs_bridge(slot_key::capillary, p.capillary);
  }
  if (t.tangential && !t.lubrication_on_bridge && !t.lubrication_in_films) {
    return CompositionProblem{
        slot_key::tangential,
        fmt::format("model.tangential = \"{}\" acts where the normal lubrication does and with its "
                    "regularisation, but model.lubrication is \"none\"; choose \"nase\" or "
                    "\"davis\"",
                    p.tangential)};
  }
  return std::nullopt;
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
  s.fixed_gap.min_gap_ratio = c.real("model.min_gap_ratio");
  if (c.has_value("model.min_gap")) s.fixed_gap.min_gap = c.real("model.min_gap");
  s.glass_transition.glass_transition_pressure = c.real("model.glass_transition_pressure");
  const auto slot = [&](std::string_view key, std::string& out) {
    if (c.has_value(key)) out = c.text(key);
  };
  slot(slot_key::lubrication, s.lubrication);
  slot(slot_key::rebound, s.rebound);
  slot(slot_key::bridge, s.bridge_volume);
  slot(slot_key::tangential, s.tangential);
  // model.capillary: true (the preset's law), false or "none", or a law's name;
  // model.capillary_law: a law's name or "default", the older key.
  const std::string& capillary = c.text("model.capillary");
  const std::string& law = c.text("model.capillary_law");
  s.nase.capillary = capillary != "false" && capillary != "none";
  s.nase.capillary_law = capillary_law_from_name(law);
  if (s.nase.capillary && capillary != "true" && capillary != "default") {
    if (s.nase.capillary_law != CapillaryLaw::model_default && law != capillary) {
      c.fail("model.capillary_law",
             fmt::format("it names the law '{}' while model.capillary names '{}'; give one", law,
                         capillary));
    }
    s.nase.capillary_law = capillary_law_from_name(capillary);
  }
  PartNames parts;
  if (preset_parts(s.pair_model, parts)) {
    if (const auto problem = composition_problem(s.parts())) {
      // The slot the problem names, where the config chose it; else the preset.
      c.fail(c.is_explicit(problem->key) ? problem->key : std::string_view{"model.name"},
             problem->message);
    }
  }
  return s;
}

CompositionTraits traits_of(const ModelSelection& s) {
  return std::visit([](const auto& m) { return m.traits(); }, make_pair_model(s));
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
  const PartNames parts = s.parts();
  if (const auto problem = composition_problem(parts)) {
    throw InputError(fmt::format("key '{}': {}", problem->key, problem->message));
  }
  AnyPairModel model;
  if (!build_model(parts, source_of(s), model)) {
    throw std::logic_error("no pair model type fits the composition");
  }
  return model;
}

}  // namespace pendular
