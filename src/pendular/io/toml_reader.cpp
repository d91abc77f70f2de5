#include "pendular/io/toml_reader.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "pendular/core/error.hpp"

namespace pendular {

std::string toml_location(const toml::source_region& s, const std::string& file) {
  std::string path = s.path ? std::string{*s.path} : file;
  // A value given on the command line is named by its argument ("--set KEY=VALUE") alone.
  if (s.begin.line == 0 || path.starts_with("--set ")) return path;
  return fmt::format("{}:{}:{}", path, s.begin.line, s.begin.column);
}

std::string toml_value_text(const toml::node& node) {
  std::ostringstream text;
  text << toml::toml_formatter{toml::table{{"v", node}}};
  std::string line = text.str();  // "v = VALUE", with TOML's quoting
  line = line.substr(line.find('=') + 1);
  line.erase(0, line.find_first_not_of(' '));
  line.erase(line.find_last_not_of(" \n") + 1);
  return line;
}

namespace {

std::optional<double> as_number(const toml::node& n) {
  if (const auto* f = n.as_floating_point()) return f->get();
  if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
  return std::nullopt;
}

}  // namespace

TomlTableReader::TomlTableReader(const toml::table* table, std::string file, std::string path)
    : table_(table), file_(std::move(file)), path_(std::move(path)) {}

std::string TomlTableReader::full_key(std::string_view key) const {
  return path_.empty() ? std::string{key} : fmt::format("{}.{}", path_, key);
}

bool TomlTableReader::has(std::string_view key) const {
  return table_ != nullptr && table_->get(key) != nullptr;
}

const toml::node* TomlTableReader::node(std::string_view key) {
  read_.emplace(key);
  return table_ == nullptr ? nullptr : table_->get(key);
}

std::string TomlTableReader::where(std::string_view key) const {
  if (table_ != nullptr) {
    if (const toml::node* n = table_->get(key)) return toml_location(n->source(), file_);
    return toml_location(table_->source(), file_);
  }
  return file_;
}

void TomlTableReader::fail(std::string_view key, std::string_view what,
                           std::string_view valid) const {
  std::string message = fmt::format("{}: error: key '{}': {}", where(key), full_key(key), what);
  if (!valid.empty()) message += fmt::format("; valid: {}", valid);
  throw InputError(message);
}

namespace {

thread_local std::vector<ReadKey>* key_log = nullptr;

template <class T>
std::string fallback_text(const std::optional<T>& fallback) {
  return fallback ? fmt::format("{}", *fallback) : std::string{"required"};
}

}  // namespace

void TomlTableReader::log_keys_to(std::vector<ReadKey>* log) noexcept {
  key_log = log;
}

void TomlTableReader::note(std::string_view key, std::string_view type, std::string fallback,
                           std::string_view valid) const {
  if (key_log != nullptr)
    key_log->push_back({full_key(key), std::string{type}, std::move(fallback), std::string{valid}});
}

double TomlTableReader::real(std::string_view key, std::optional<double> fallback,
                             const Range& range, std::string_view unit) {
  const std::string valid = fmt::format("{} {}", range.describe(), unit);
  note(key, "real", fallback_text(fallback), valid);
  const toml::node* n = node(key);
  if (n == nullptr) {
    if (!fallback) fail(key, "is missing", valid);
    return *fallback;
  }
  const auto v = as_number(*n);
  if (!v) fail(key, "expected a number", valid);
  if (!std::isfinite(*v)) fail(key, fmt::format("{} is not finite", *v), valid);
  if (!range.contains(*v)) fail(key, fmt::format("{} is out of range", *v), valid);
  return *v;
}

std::int64_t TomlTableReader::integer(std::string_view key, std::optional<std::int64_t> fallback,
                                      const Range& range) {
  const std::string valid = fmt::format("integer in {}", range.describe());
  note(key, "integer", fallback_text(fallback), valid);
  const toml::node* n = node(key);
  if (n == nullptr) {
    if (!fallback) fail(key, "is missing", valid);
    return *fallback;
  }
  const auto* i = n->as_integer();
  if (i == nullptr) fail(key, "expected an integer", valid);
  if (!range.contains(static_cast<double>(i->get())))
    fail(key, fmt::format("{} is out of range", i->get()), valid);
  return i->get();
}

bool TomlTableReader::boolean(std::string_view key, std::optional<bool> fallback) {
  note(key, "boolean", fallback ? (*fallback ? "true" : "false") : "required", "true or false");
  const toml::node* n = node(key);
  if (n == nullptr) {
    if (!fallback) fail(key, "is missing", "true or false");
    return *fallback;
  }
  const auto* b = n->as_boolean();
  if (b == nullptr) fail(key, "expected true or false", "true or false");
  return b->get();
}

std::string TomlTableReader::text(std::string_view key, std::optional<std::string> fallback,
                                  const std::vector<std::string>& choices) {
  const std::string valid = choices.empty() ? std::string{"a string"}
                                            : fmt::format("one of {}", fmt::join(choices, ", "));
  note(key, "text", fallback ? fmt::format("\"{}\"", *fallback) : "required", valid);
  const toml::node* n = node(key);
  if (n == nullptr) {
    if (!fallback) fail(key, "is missing", valid);
    return *fallback;
  }
  const auto* s = n->as_string();
  if (s == nullptr) fail(key, "expected a string", valid);
  std::string value{s->get()};
  if (!choices.empty() && std::find(choices.begin(), choices.end(), value) == choices.end())
    fail(key, fmt::format("unknown value \"{}\"", printable(value)), valid);
  return value;
}

Vec3 TomlTableReader::vec3(std::string_view key, std::optional<Vec3> fallback,
                           std::string_view unit) {
  const std::string valid = fmt::format("an array of 3 finite numbers [x, y, z] in {}", unit);
  note(key, "vector",
       fallback ? fmt::format("[{}, {}, {}]", fallback->x, fallback->y, fallback->z) : "required",
       valid);
  const toml::node* n = node(key);
  if (n == nullptr) {
    if (!fallback) fail(key, "is missing", valid);
    return *fallback;
  }
  const auto* a = n->as_array();
  if (a == nullptr || a->size() != 3) fail(key, "expected 3 numbers", valid);
  std::array<double, 3> c{};
  for (std::size_t k = 0; k < 3; ++k) {
    const auto v = as_number(*a->get(k));
    if (!v || !std::isfinite(*v))
      fail(key, fmt::format("component {} is not a finite number", k), valid);
    c[k] = *v;
  }
  return {c[0], c[1], c[2]};
}

Vec3 TomlTableReader::direction(std::string_view key, std::optional<Vec3> fallback,
                                std::string_view unit) {
  const Vec3 d = vec3(key, fallback, unit);
  if (!(norm(d) > 0.0)) fail(key, "must not be the zero vector");
  return d * (1.0 / norm(d));
}

std::array<bool, 3> TomlTableReader::bool3(std::string_view key, std::array<bool, 3> fallback) {
  note(key, "booleans", fmt::format("[{}, {}, {}]", fallback[0], fallback[1], fallback[2]),
       "an array of 3 booleans [x, y, z]");
  const toml::node* n = node(key);
  if (n == nullptr) return fallback;
  const auto* a = n->as_array();
  constexpr std::string_view valid = "an array of 3 booleans [x, y, z]";
  if (a == nullptr || a->size() != 3) fail(key, "expected 3 booleans", valid);
  std::array<bool, 3> out{};
  for (std::size_t k = 0; k < 3; ++k) {
    const auto* b = a->get(k)->as_boolean();
    if (b == nullptr) fail(key, fmt::format("component {} is not a boolean", k), valid);
    out[k] = b->get();
  }
  return out;
}

std::vector<std::string> TomlTableReader::scalar_list(std::string_view key) {
  constexpr std::string_view valid = "a non-empty array of numbers, strings or booleans";
  note(key, "list", "-", valid);
  const toml::node* n = node(key);
  if (n == nullptr) fail(key, "is missing", valid);
  const auto* a = n->as_array();
  if (a == nullptr || a->empty()) fail(key, "expected a non-empty array", valid);
  std::vector<std::string> out;
  for (std::size_t k = 0; k < a->size(); ++k) {
    const toml::node& e = *a->get(k);
    if (!(e.is_number() || e.is_string() || e.is_boolean()))
      fail(key, fmt::format("element {} is not a number, string or boolean", k), valid);
    if (const auto v = as_number(e); v && !std::isfinite(*v))
      fail(key, fmt::format("element {} is not finite", k), valid);
    std::string line;
    if (const auto* i = e.as_integer()) {
      line = fmt::format("{}", i->get());
    } else if (const auto* f = e.as_floating_point()) {
      line = fmt::format("{}", f->get());  // shortest text that reads back exactly
      if (line.find_first_of(".eE") == std::string::npos) line += ".0";
    } else if (const auto* b = e.as_boolean()) {
      line = b->get() ? "true" : "false";
    } else {
      line = toml_value_text(e);
    }
    out.push_back(line);
  }
  return out;
}

std::vector<std::string> TomlTableReader::string_list(std::string_view key, std::string_view what) {
  std::vector<std::string> names;
  for (const std::string& text : scalar_list(key)) {
    // TOML text of a string: quoted with " or '.
    if (text.size() < 2 || (text.front() != '"' && text.front() != '\''))
      fail(key, fmt::format("expected {} (strings)", what));
    names.push_back(text.substr(1, text.size() - 2));
  }
  return names;
}

std::vector<const toml::table*> TomlTableReader::tables(std::string_view key) {
  std::vector<const toml::table*> out;
  const toml::node* n = node(key);
  if (n == nullptr) return out;
  const auto* array = n->as_array();
  if (array == nullptr || !array->is_array_of_tables())
    fail(key, fmt::format("expected [[{}]] tables", full_key(key)));
  for (const toml::node& t : *array) out.push_back(t.as_table());
  return out;
}

void TomlTableReader::finish() const {
  if (table_ == nullptr) return;
  for (const auto& [k, n] : *table_) {
    if (read_.contains(k.str())) continue;
    std::string what = "unknown key";
    if (const auto hint = closest_name(k.str(), {read_.begin(), read_.end()}))
      what += fmt::format(" (did you mean '{}'?)", *hint);
    throw InputError(fmt::format("{}: error: key '{}': {}; see docs/scenarios.md for the keys",
                                 toml_location(n.source(), file_), full_key(k.str()), what));
  }
}

}  // namespace pendular
