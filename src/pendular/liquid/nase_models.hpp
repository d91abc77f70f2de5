#pragma once
// The LIGGGHTS wet models as presets of the composed pair model (docs/physics.md §3.1, §3.2):
//   easo    - nase lubrication, contact rebound, easo bridge (at first solid contact), Soulie
//             capillary, tangential lubrication;
//   washino - the same with the washino bridge (within the rupture distance, on approach too,
//             a fraction f of each film) and Rabinovich capillary.
// `model.capillary` / `model.capillary_law` choose another law (docs/capillary-laws.md).
#include <cstddef>
#include <string_view>
#include <utility>
#include <variant>

#include "pendular/liquid/composed_model.hpp"
#include "pendular/liquid/parts/registry.hpp"

namespace pendular {

/// The capillary laws by their index in CapillaryParts (model_default: the preset's own), for
/// set-ups that build a preset directly; configs name laws through the registry
/// (`model.capillary`), which needs no entry here.
enum class CapillaryLaw { model_default, soulie, rabinovich, willett, lian_seville, mikami };

/// The easo/washino parameters in one struct, for set-ups that build a preset directly.
struct NaseParameters {
  LiquidProperties liquid;
  double min_separation_ratio = 1.01;  ///< S_min: viscous floor h_min = S_min r_eff
  double max_separation_ratio = 1.1;   ///< S_max: bridge cut-off (S_max - 1)(r_i + r_j)
  bool capillary = true;
  double bridge_volume_fraction = 0.05;  ///< washino: f, share of each film in the bridge
  CapillaryLaw capillary_law = CapillaryLaw::model_default;  ///< model_default: the model's own
};

template <class Bridge, CapillaryLaw OwnLaw>
class NaseBridgeModel : public ComposedModel<NaseLubrication, ContactRebound, Bridge, AnyCapillary,
                                             TangentialLubrication> {
 public:
  NaseBridgeModel() { set_params({}); }
  // Implicit, so that EasoModel{{params}} builds one.
  NaseBridgeModel(const NaseParameters& p) { set_params(p); }

  [[nodiscard]] const NaseParameters& params() const noexcept { return params_; }
  void set_params(const NaseParameters& p) {
    params_ = p;
    select_capillary(law_in_force(p.capillary_law), p.capillary);
    PartSource source;
    source.liquid = p.liquid;
    source.real = [&p](std::string_view key) {
      if (key == "model.min_separation_ratio") return p.min_separation_ratio;
      if (key == "model.max_separation_ratio") return p.max_separation_ratio;
      return p.bridge_volume_fraction;  // model.bridge_volume_fraction
    };
    source.has = [](std::string_view) { return false; };
    this->configure(source);
  }

  /// The law in force: the configured one, or the model's own.
  [[nodiscard]] CapillaryLaw capillary_law() const noexcept { return params_.capillary_law; }

  /// The tangential lubrication's damping coefficient (tests compare it with the closed form).
  [[nodiscard]] double tangential_damping(const PairGeometry& g, bool in_contact) const noexcept {
    return this->tangential.damping(g, in_contact);
  }
  using ComposedModel<NaseLubrication, ContactRebound, Bridge, AnyCapillary,
                      TangentialLubrication>::capillary_force;

 private:
  static constexpr CapillaryLaw law_in_force(CapillaryLaw configured) noexcept {
    return configured == CapillaryLaw::model_default ? OwnLaw : configured;
  }
  /// The capillary part of the law's index in CapillaryParts (NoCapillary where absent).
  void select_capillary(CapillaryLaw law, bool present) {
    emplace_index(present ? static_cast<std::size_t>(law) : 0,
                  std::make_index_sequence<std::variant_size_v<AnyCapillary>>{});
  }
  template <std::size_t... I>
  void emplace_index(std::size_t index, std::index_sequence<I...> /*all*/) {
    (void)((I == index ? (this->capillary.template emplace<I>(), true) : false) || ...);
  }

 public:
  /// Reads the parts' parameters (the capillary slot keeps its law) and mirrors them in params().
  void configure(const PartSource& source) {
    ComposedModel<NaseLubrication, ContactRebound, Bridge, AnyCapillary,
                  TangentialLubrication>::configure(source);
    params_.liquid = source.liquid;
    params_.min_separation_ratio = this->lubrication.min_separation_ratio;
    params_.max_separation_ratio = this->bridge.rupture.max_separation_ratio;
    if constexpr (requires { this->bridge.bridge_volume_fraction; })
      params_.bridge_volume_fraction = this->bridge.bridge_volume_fraction;
    params_.capillary = !std::holds_alternative<NoCapillary>(this->capillary);
    params_.capillary_law =
        params_.capillary ? static_cast<CapillaryLaw>(this->capillary.index()) : OwnLaw;
  }

 private:
  NaseParameters params_;
};

struct EasoModel : NaseBridgeModel<EasoBridge, CapillaryLaw::soulie> {
  using NaseBridgeModel::NaseBridgeModel;
  static constexpr std::string_view name = "easo";
  static constexpr std::string_view summary =
      "LIGGGHTS easo/capillary/viscous: Nase lubrication from first solid contact, Hertz rebound, "
      "Soulie capillary";
};

struct WashinoModel : NaseBridgeModel<WashinoBridge, CapillaryLaw::rabinovich> {
  using NaseBridgeModel::NaseBridgeModel;
  static constexpr std::string_view name = "washino";
  static constexpr std::string_view summary =
      "LIGGGHTS washino/capillary/viscous: Nase lubrication from bridge onset, Hertz rebound, "
      "Rabinovich capillary";
};

}  // namespace pendular
