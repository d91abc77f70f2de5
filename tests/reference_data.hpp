#pragma once
// The reference-data bank (tests/reference/, CONTRIBUTING.md "Reference data"): for each pair
// model a seeded packing's particle states, forces and torques and every pair's history after one
// force evaluation and after 100 steps, stored as JSON that diffs line by line. The test rebuilds
// the packing and compares within the file's tolerance; pendular_reference_data rewrites the
// files, so a change of physics is reviewed as a diff of them.
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pendular/force/dry_contact_simd.hpp"

namespace pendular::reference {

using Document = nlohmann::ordered_json;

struct ReferenceCase {
  std::string name;                ///< the file's stem: tests/reference/NAME.json
  std::vector<std::string> model;  ///< the [model] table's lines (TOML)
};

/// The seven cases: the five presets and two compositions of parts.
const std::vector<ReferenceCase>& reference_cases();
/// The case of that name; std::out_of_range if there is none.
const ReferenceCase& reference_case(std::string_view name);

/// Builds the case's packing, runs it with the vectorised kernels capped at `simd` and returns
/// the whole document: the set-up (config, seed, sizes, time step, tolerance) and the snapshots.
Document run_reference_case(const ReferenceCase& c, DryContactSimd simd = DryContactSimd::none);

/// The document as the files hold it: one value per line, arrays of numbers on one line, every
/// real as %.17g (reads back bit for bit). Throws std::invalid_argument for a non-finite number.
std::string format_document(const Document& d);

/// Why `got` does not match `expected` within the tolerance `expected` states: a different set-up,
/// particles or pairs missing, other flags, or the worst value (particle or pair, field and
/// component, expected, got, relative error) and how many values lie outside; nullopt if it
/// matches.
std::optional<std::string> mismatch(const nlohmann::json& expected, const Document& got);

}  // namespace pendular::reference
