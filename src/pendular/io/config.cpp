#include "pendular/io/config.hpp"

#include <fmt/format.h>

#include <toml++/toml.h>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "pendular/core/error.hpp"
#include "pendular/io/toml_guard.hpp"

namespace pendular {

namespace {

std::string where(const ValueOrigin& o) {
  const std::string w = o.describe();
  return w == "default" ? std::string{"<built-in default>"} : w;
}

[[noreturn]] void throw_at(const ValueOrigin& o, std::string_view key, std::string_view what,
                           const OptionSpec* spec) {
  std::string msg = fmt::format("{}: error: key '{}': {}", where(o), printable(key), what);
  if (spec != nullptr) msg += fmt::format("; valid: {}", describe_valid(*spec));
  throw InputError(msg);
}

ValueOrigin origin_of(const toml::node& node, const std::string& file) {
  ValueOrigin o;
  o.kind = ValueOrigin::Kind::file;
  o.file = file;
  o.line = node.source().begin.line;
  o.column = node.source().begin.column;
  return o;
}

std::string_view toml_type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a real number";
    case toml::node_type::boolean:
      return "a boolean";
    default:
      return "a date/time";
  }
}

[[noreturn]] void wrong_type(const OptionSpec& spec, const toml::node& n, const ValueOrigin& o) {
  throw_at(o, spec.key,
           fmt::format("expected {} but got {}", type_name(spec.type), toml_type_name(n)), &spec);
}

/// Converts a TOML node to the option's type or throws naming the key and the expected type.
OptionValue convert(const OptionSpec& spec, const toml::node& n, const ValueOrigin& o) {
  switch (spec.type) {
    case OptionType::real:
      if (const auto* f = n.as_floating_point()) return f->get();
      if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
      break;
    case OptionType::integer:
      if (const auto* i = n.as_integer()) return i->get();
      break;
    case OptionType::boolean:
      if (const auto* b = n.as_boolean()) return b->get();
      break;
    case OptionType::text:
      if (const auto* s = n.as_string()) return s->get();
      // A choice of parts that also takes true/false (model.capillary).
      if (const auto* b = n.as_boolean();
          b != nullptr &&
          std::find(spec.choices.begin(), spec.choices.end(), "true") != spec.choices.end()) {
        return std::string{b->get() ? "true" : "false"};
      }
      break;
  }
  wrong_type(spec, n, o);
}

/// Checks a converted value against the option's range or choices.
void check_value(const OptionSpec& spec, const OptionValue& v, const ValueOrigin& o) {
  if (const auto* d = std::get_if<double>(&v)) {
    if (!std::isfinite(*d))
      throw_at(o, spec.key, fmt::format("{} is not a finite number", *d), &spec);
    if (!spec.range.contains(*d))
      throw_at(o, spec.key, fmt::format("{} is out of range", *d), &spec);
  } else if (const auto* i = std::get_if<std::int64_t>(&v)) {
    if (!spec.range.contains(static_cast<double>(*i)))
      throw_at(o, spec.key, fmt::format("{} is out of range", *i), &spec);
  } else if (const auto* s = std::get_if<std::string>(&v)) {
    if (!spec.choices.empty() &&
        std::find(spec.choices.begin(), spec.choices.end(), *s) == spec.choices.end())
      throw_at(o, spec.key, fmt::format("unknown value \"{}\"", printable(*s)), &spec);
  }
}

[[noreturn]] void unknown_key(const ValueOrigin& o, const std::string& key) {
  std::string what = "unknown key";
  if (const auto hint = closest_option(key)) what += fmt::format(" (did you mean '{}'?)", *hint);
  throw InputError(fmt::format("{}: error: key '{}': {}; see `pendular check --help` for all keys",
                               where(o), printable(key), what));
}

bool is_table_prefix(std::string_view prefix) {
  for (const OptionSpec& s : option_table())
    if (s.key.size() > prefix.size() && s.key.starts_with(prefix) && s.key[prefix.size()] == '.')
      return true;
  return false;
}

}  // namespace

std::string ValueOrigin::describe() const {
  switch (kind) {
    case Kind::built_in_default:
      return "default";
    case Kind::file:
      return fmt::format("{}:{}:{}", file, line, column);
    case Kind::command_line:
      return fmt::format("--set {}", printable(argument));
  }
  return {};
}

Config Config::defaults() {
  Config c;
  for (const OptionSpec& s : option_table()) c.entries_[s.key] = {s.default_value, {}};
  return c;
}

Config Config::load(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw InputError(
        fmt::format("{}: error: cannot read configuration file: {}", name,
                    std::filesystem::exists(file, ec) ? "not a regular file" : "no such file"));
  }
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) {
    throw InputError(fmt::format("{}: error: cannot read configuration file", name));
  }
  Config c = parse(text.str(), name);
  c.stem_ = file.stem().string();
  return c;
}

Config Config::parse(std::string_view text, const std::string& name) {
  return parse(text, name, {});
}

Config Config::parse(std::string_view text, const std::string& name,
                     std::span<const std::string> foreign) {
  Config c = defaults();
  c.source_name_ = name;
  toml::table root;
  check_toml_key_parts(text, name);
  try {
    root = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}:{}: error: invalid TOML: {}", name, e.source().begin.line,
                                 e.source().begin.column, e.description()));
  }
  // Walk every leaf, so that nothing in the file is silently ignored.
  const auto walk = [&](const auto& self, const toml::table& table,
                        const std::string& prefix) -> void {
    for (const auto& [k, node] : table) {
      const std::string key =
          prefix.empty() ? std::string{k.str()} : prefix + "." + std::string{k.str()};
      if (prefix.empty() && std::find(foreign.begin(), foreign.end(), key) != foreign.end())
        continue;
      const ValueOrigin o = origin_of(node, name);
      if (const auto* sub = node.as_table()) {
        if (!is_table_prefix(key)) {
          if (find_option(key) != nullptr)
            throw_at(o, key, "expected a value but got a table", find_option(key));
          unknown_key(o, key);
        }
        self(self, *sub, key);
        continue;
      }
      const OptionSpec* spec = find_option(key);
      if (spec == nullptr) {
        if (is_table_prefix(key)) throw_at(o, key, "expected a table", nullptr);
        unknown_key(o, key);
      }
      c.set(*spec, convert(*spec, node, o), o);
    }
  };
  walk(walk, root, "");
  c.validate();
  return c;
}

void Config::apply_override(std::string_view assignment) {
  ValueOrigin o;
  o.kind = ValueOrigin::Kind::command_line;
  o.argument = std::string{assignment};
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0) {
    throw InputError(
        fmt::format("--set {}: error: expected KEY=VALUE, e.g. --set sphere1.speed=0.2",
                    printable(assignment)));
  }
  const std::string key{assignment.substr(0, eq)};
  const std::string text{assignment.substr(eq + 1)};
  const OptionSpec* spec = find_option(key);
  if (spec == nullptr) unknown_key(o, key);
  OptionValue value;
  check_toml_key_parts(text, "--set " + printable(assignment));
  try {
    const toml::table t = toml::parse("value = " + text);
    value = convert(*spec, *t.get("value"), o);
  } catch (const toml::parse_error&) {
    // Strings may be given bare on the command line: --set contact.model=hooke.
    if (spec->type != OptionType::text)
      throw_at(o, key,
               fmt::format("cannot read '{}' as {}", printable(text), type_name(spec->type)), spec);
    value = text;
  }
  set(*spec, std::move(value), o);
}

void Config::set(const OptionSpec& spec, OptionValue value, ValueOrigin origin) {
  check_value(spec, value, origin);
  entries_[spec.key] = {std::move(value), std::move(origin)};
}

void Config::validate() const {
  for (const std::string sphere : {"sphere1", "sphere2"}) {
    const std::string film = sphere + ".film_thickness";
    const std::string content = sphere + ".liquid_content";
    if (is_explicit(film) && has_value(content)) {
      fail(content, fmt::format("give either {} or {}, not both (film_thickness set at {})", film,
                                content, where(origin(film))));
    }
    const double radius = real(sphere + ".radius");
    if (real(film) >= radius) {
      fail(film, fmt::format("film of {} m is not thinner than the particle radius {} m",
                             real(film), radius));
    }
  }
}

const Config::Entry& Config::entry(std::string_view key) const {
  const auto it = entries_.find(key);
  if (it == entries_.end()) throw std::logic_error(fmt::format("no option '{}'", key));
  return it->second;
}

double Config::real(std::string_view key) const {
  return std::get<double>(entry(key).value);
}
std::int64_t Config::integer(std::string_view key) const {
  return std::get<std::int64_t>(entry(key).value);
}
bool Config::boolean(std::string_view key) const {
  return std::get<bool>(entry(key).value);
}
const std::string& Config::text(std::string_view key) const {
  return std::get<std::string>(entry(key).value);
}
bool Config::has_value(std::string_view key) const {
  return !std::holds_alternative<std::monostate>(entry(key).value);
}
bool Config::is_explicit(std::string_view key) const {
  return entry(key).origin.kind != ValueOrigin::Kind::built_in_default;
}
const ValueOrigin& Config::origin(std::string_view key) const {
  return entry(key).origin;
}

std::string Config::case_name() const {
  if (!text("name").empty()) return text("name");
  return stem_.empty() ? std::string{"default"} : stem_;
}

void Config::fail(std::string_view key, std::string_view what) const {
  throw_at(entry(key).origin, key, what, find_option(key));
}

std::string Config::to_toml() const {
  std::string out = fmt::format("# effective configuration (source: {})\n", source_name_);
  std::string table;
  for (const OptionSpec& s : option_table()) {
    const auto dot = s.key.rfind('.');
    const std::string t = dot == std::string::npos ? std::string{} : s.key.substr(0, dot);
    const std::string leaf = dot == std::string::npos ? s.key : s.key.substr(dot + 1);
    if (t != table) {
      out += fmt::format("\n[{}]\n", t);
      table = t;
    }
    const Entry& e = entry(s.key);
    const std::string unit = s.unit.empty() || s.unit == "-" ? std::string{} : s.unit + "; ";
    if (!has_value(s.key)) {
      out += fmt::format("# {} = (unset)  # {}optional\n", leaf, unit);
    } else {
      out +=
          fmt::format("{} = {}  # {}{}\n", leaf, format_value(e.value), unit, e.origin.describe());
    }
  }
  return out;
}

nlohmann::json Config::to_json() const {
  nlohmann::json j = nlohmann::json::object();
  for (const OptionSpec& s : option_table()) {
    const Entry& e = entry(s.key);
    nlohmann::json v;
    std::visit(
        [&](const auto& x) {
          if constexpr (!std::is_same_v<std::decay_t<decltype(x)>, std::monostate>) v = x;
        },
        e.value);
    const auto dot = s.key.find('.');
    if (dot == std::string::npos) {
      j[s.key] = v;
    } else {
      j[s.key.substr(0, dot)][s.key.substr(dot + 1)] = v;
    }
  }
  return j;
}

}  // namespace pendular
