#pragma once
// Typed, validated reads from one TOML table of a scenario file: each read names its key, unit
// and valid range, errors point at file:line:col, and `finish()` rejects keys nobody read, so a
// misspelt key never passes silently. (The flat option table in options.cpp serves the
// two-sphere configs; scenarios have arrays of walls and insertion groups.)
#include <toml++/toml.h>

#include <array>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "pendular/core/vec3.hpp"
#include "pendular/io/options.hpp"

namespace pendular {

/// "file:line:col" of a node's source, or the --set argument that gave it.
std::string toml_location(const toml::source_region& s, const std::string& file);

/// A value node as TOML text ("0.5", "[1, 2]", "'text'"), as `--set` takes it.
std::string toml_value_text(const toml::node& node);

/// A key as a scenario's reader asks for it (for `run --help`, scenario/scenario_keys.hpp):
/// its dotted name, its type, its default ("required" where it has none) and its valid values.
struct ReadKey {
  std::string key;
  std::string type;
  std::string fallback;
  std::string valid;
};

class TomlTableReader {
 public:
  /// While set (one thread), every typed read appends its key here, read or defaulted.
  static void log_keys_to(std::vector<ReadKey>* log) noexcept;

  /// `path` names the table in messages: "simulation", "wall[2]". `table` may be null (absent).
  TomlTableReader(const toml::table* table, std::string file, std::string path);

  [[nodiscard]] bool has(std::string_view key) const;
  double real(std::string_view key, std::optional<double> fallback, const Range& range,
              std::string_view unit);
  std::int64_t integer(std::string_view key, std::optional<std::int64_t> fallback,
                       const Range& range);
  bool boolean(std::string_view key, std::optional<bool> fallback);
  std::string text(std::string_view key, std::optional<std::string> fallback,
                   const std::vector<std::string>& choices = {});
  Vec3 vec3(std::string_view key, std::optional<Vec3> fallback, std::string_view unit);
  /// A direction: vec3() scaled to unit length; the zero vector is refused.
  Vec3 direction(std::string_view key, std::optional<Vec3> fallback, std::string_view unit = "-");
  std::array<bool, 3> bool3(std::string_view key, std::array<bool, 3> fallback);
  /// A non-empty array of numbers, strings or booleans, each as TOML text (strings quoted), as
  /// given to --set; for tables that list values of another key ([study] values).
  std::vector<std::string> scalar_list(std::string_view key);
  /// A non-empty array of strings, unquoted; `what` names them in the message for another
  /// element ("expected wall names (strings)").
  std::vector<std::string> string_list(std::string_view key, std::string_view what);
  /// The key's array of tables ([[wall]], [[stage.move]]), marked as read; empty if absent.
  std::vector<const toml::table*> tables(std::string_view key);

  /// The key's node, marked as read (null if absent): for a sub-table or an array of tables
  /// that another reader reads.
  const toml::node* take(std::string_view key) { return node(key); }

  /// Logs a key that its caller reads by hand (take()), for the key log.
  void note(std::string_view key, std::string_view type, std::string fallback,
            std::string_view valid) const;

  /// Throws InputError for every key of the table that no read asked for.
  void finish() const;
  /// "file:line:col" of the key's value (or of the table, or the file).
  [[nodiscard]] std::string where(std::string_view key) const;
  [[noreturn]] void fail(std::string_view key, std::string_view what,
                         std::string_view valid = {}) const;

 private:
  const toml::node* node(std::string_view key);
  [[nodiscard]] std::string full_key(std::string_view key) const;

  const toml::table* table_;
  std::string file_;
  std::string path_;
  std::set<std::string, std::less<>> read_;
};

}  // namespace pendular
