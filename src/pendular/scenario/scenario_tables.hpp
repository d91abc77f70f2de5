#pragma once
// Readers of the scenario tables that both the scenario and its stages hold: an insertion
// region, an [[insert]] group and a [[wall]] (scenario_spec.cpp).
#include <cstddef>
#include <filesystem>

#include "pendular/io/toml_reader.hpp"
#include "pendular/scenario/scenario_spec.hpp"

namespace pendular {

/// region = "box" (lo, hi) or "cylinder" (base_center, axis, radius, height).
InsertionRegion read_region(TomlTableReader& r);
/// An [[insert]] group; relative sphere-file paths resolve against `base`; `index` seeds it;
/// its `material` names one of `s.materials`.
InsertionGroup read_group(TomlTableReader& r, const std::filesystem::path& base, std::size_t index,
                          const ScenarioSpec& s);
/// A [[wall]], its solid defaulting to the particles' of `s`; named "wall[index]" by default.
Wall read_wall(TomlTableReader& r, std::size_t index, const ScenarioSpec& s);

}  // namespace pendular
