#pragma once
// The one table of configuration options. For each key it holds the type, default, unit, valid
// range and help text; validation, `--help`, `pendular check` and the effective-config record all
// read it, so a key is documented and checked in exactly one place.
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace pendular {

enum class OptionType { real, integer, boolean, text };

/// A configured value; monostate means "no value" (an optional key left unset).
using OptionValue = std::variant<std::monostate, double, std::int64_t, bool, std::string>;

/// Closed or open numeric interval. Infinite bounds mean unbounded.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_inclusive = true;
  bool max_inclusive = true;

  [[nodiscard]] bool contains(double v) const noexcept;
  /// e.g. "(0, 1]" or "[0, inf)".
  [[nodiscard]] std::string describe() const;
};

struct OptionSpec {
  std::string key;  ///< dotted: "sphere1.radius"
  OptionType type = OptionType::real;
  OptionValue default_value;  ///< monostate: optional, no default
  std::string unit;           ///< SI unit, "-" for dimensionless, "" for text/bool
  Range range;
  std::vector<std::string> choices;  ///< for text options with a fixed set of values
  std::string help;
};

/// Every option pendular knows, in the order they are printed.
std::span<const OptionSpec> option_table();

/// The spec of `key`, or nullptr if there is no such option.
const OptionSpec* find_option(std::string_view key);

/// The candidate closest to `name` by edit distance (at most 3 edits), for "did you mean" hints.
std::optional<std::string> closest_name(std::string_view name,
                                        const std::vector<std::string>& candidates);

/// The known key closest to `key` by edit distance, for "did you mean" hints.
std::optional<std::string> closest_option(std::string_view key);

/// "real", "integer", "boolean", "string".
std::string_view type_name(OptionType t);

/// The value as TOML source text ("0.0127", "true", "\"hertz\"").
std::string format_value(const OptionValue& v);

/// The valid values of an option, for error messages and help: "(0, 1] m" or "one of hertz, hooke".
std::string describe_valid(const OptionSpec& spec);

/// Formatted table of all options (key, type, default, unit, range, help) for `--help`.
std::string options_help();

}  // namespace pendular
