#pragma once
// A validated configuration: every option of the table with its effective value and where that
// value came from (built-in default, file:line:col, or a --set argument). Loading either succeeds
// completely or throws InputError; a Config is never half-valid.
#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <string_view>

#include "pendular/io/options.hpp"

namespace pendular {

/// Where a value came from, for error messages and the effective-config record.
struct ValueOrigin {
  enum class Kind { built_in_default, file, command_line };
  Kind kind = Kind::built_in_default;
  std::string file;  ///< the config file (kind == file)
  std::uint32_t line = 0;
  std::uint32_t column = 0;
  std::string argument;  ///< the --set argument (kind == command_line)

  /// "case.toml:3:10", "--set sphere1.radius=0.01" or "default".
  [[nodiscard]] std::string describe() const;
};

class Config {
 public:
  /// All options at their built-in defaults.
  static Config defaults();
  /// Reads and validates a TOML file; throws InputError naming file:line:col and key.
  static Config load(const std::filesystem::path& file);
  /// Reads and validates TOML text; `name` stands for the file in messages.
  static Config parse(std::string_view text, const std::string& name);
  /// As above, skipping the top-level keys and tables in `foreign` (a scenario file reads those
  /// itself and leaves [contact], [model] and [liquid] to the option table).
  static Config parse(std::string_view text, const std::string& name,
                      std::span<const std::string> foreign);

  /// Applies "KEY=VALUE" (dotted key, VALUE in TOML syntax; bare words allowed for strings).
  void apply_override(std::string_view assignment);

  /// Cross-key checks (film thinner than the particle, not both film and liquid content, ...).
  /// Call after all overrides; throws InputError.
  void validate() const;

  [[nodiscard]] double real(std::string_view key) const;
  [[nodiscard]] std::int64_t integer(std::string_view key) const;
  [[nodiscard]] bool boolean(std::string_view key) const;
  [[nodiscard]] const std::string& text(std::string_view key) const;
  /// True if the key has a value (optional keys may have none).
  [[nodiscard]] bool has_value(std::string_view key) const;
  /// True if the value was given explicitly (file or --set) rather than by default.
  [[nodiscard]] bool is_explicit(std::string_view key) const;
  [[nodiscard]] const ValueOrigin& origin(std::string_view key) const;

  /// The config file this came from, or "<built-in default>".
  [[nodiscard]] const std::string& source_name() const noexcept { return source_name_; }
  /// `name`, or the file stem, or "default".
  [[nodiscard]] std::string case_name() const;

  /// The effective configuration as TOML, every key, with its origin as a comment.
  [[nodiscard]] std::string to_toml() const;
  /// The effective configuration as a JSON object {table: {key: value}}.
  [[nodiscard]] nlohmann::json to_json() const;

  /// Throws InputError "<where>: error: key 'K' ...: <what>; valid: <range>".
  [[noreturn]] void fail(std::string_view key, std::string_view what) const;

 private:
  struct Entry {
    OptionValue value;
    ValueOrigin origin;
  };
  const Entry& entry(std::string_view key) const;
  void set(const OptionSpec& spec, OptionValue value, ValueOrigin origin);

  std::map<std::string, Entry, std::less<>> entries_;
  std::string source_name_ = "<built-in default>";
  std::string stem_;
};

}  // namespace pendular
