#pragma once
// A many-particle scenario as read from its TOML file (docs/scenarios.md): the box, the particle
// solid, the contact law and pair model (the [contact], [model] and [liquid] tables of the
// two-sphere configs), walls, insertion groups, run length and outputs. Reading either succeeds
// completely or throws InputError naming file:line:col, the key and its valid range.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "pendular/contact/material.hpp"
#include "pendular/experiments/model_setup.hpp"
#include "pendular/neighbor/domain.hpp"
#include "pendular/scenario/insertion.hpp"
#include "pendular/walls/wall.hpp"

namespace pendular {

struct InsertionGroup {
  enum class Method { lattice, random, file };
  Method method = Method::lattice;
  InsertionRegion region;
  RadiusDistribution radii;
  std::size_t count = 0;       ///< lattice: 0 = fill the region
  double gap_fraction = 0.05;  ///< lattice spacing 2 r_max (1 + gap_fraction)
  /// lattice: each centre moves by up to jitter * r_max * gap_fraction along each axis (seeded),
  /// so that a poured lattice does not stack into columns; 0 keeps the perfect lattice.
  double jitter = 0.5;
  std::uint64_t seed = 1;
  std::filesystem::path file;   ///< method = file (relative paths are resolved at reading)
  Vec3 velocity;                ///< m/s of every particle of the group (file: added to the file's)
  double liquid_content = 0.0;  ///< liquid volume / solid volume of each particle's film
  double film_thickness = 0.0;  ///< m, alternative to liquid_content (one of them is zero)
  std::string where;            ///< file:line:col of the group, for messages
};

struct OutputSpec {
  std::filesystem::path directory;
  double vtk_interval = 0.0;         ///< s, 0: none
  double series_interval = 0.0;      ///< s, 0: none
  double checkpoint_interval = 0.0;  ///< s, 0: only at the end
  bool progress = true;              ///< progress bar (on a terminal)
};

struct ScenarioSpec {
  std::string name;
  std::filesystem::path source;  ///< the scenario file
  Domain domain;
  Material material;  ///< the particles' solid
  double restitution = 0.5;
  double friction = 0.0;
  double rolling_friction = 0.0;
  ModelSelection models;
  Vec3 gravity{0.0, 0.0, -9.81};
  double time_step = 1e-6;
  std::uint64_t steps = 0;     ///< steps to run (from simulation.steps or duration / dt)
  std::optional<double> skin;  ///< m; default 0.1 of the largest particle diameter
  int threads = 0;             ///< 0: all cores
  bool allow_unsafe_time_step = false;
  std::vector<Wall> walls;
  std::vector<InsertionGroup> groups;
  OutputSpec output;
  /// Hash of everything but the run length and outputs: a checkpoint continues only the same
  /// physics.
  std::string fingerprint;
  /// The effective scenario (file plus --set overrides), TOML, stored with the outputs.
  std::string effective_toml;
};

/// Reads a scenario file; `overrides` are KEY=VALUE (TOML value) assignments like
/// simulation.steps=100 applied before validation.
ScenarioSpec load_scenario(const std::filesystem::path& file,
                           const std::vector<std::string>& overrides = {});
ScenarioSpec parse_scenario(std::string_view text, const std::string& name,
                            const std::vector<std::string>& overrides = {});

/// True if the file is a scenario (has a [domain] table) rather than a two-sphere config.
bool is_scenario_file(const std::filesystem::path& file);

}  // namespace pendular
