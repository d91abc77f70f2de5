#include "pendular/io/toml_text.hpp"
#include "pendular/core/real_from_chars.hpp"

#include <fmt/format.h>

#include <cctype>
#include <charconv>

namespace pendular {

namespace {

bool number_char(char c) noexcept {
  return std::isdigit(static_cast<unsigned char>(c)) != 0 || c == '.' || c == 'e' || c == 'E' ||
         c == '+' || c == '-' || c == '_';
}

/// The shortest round-trip text of a float literal, or the literal itself if it is not one.
std::string shortest(std::string_view literal) {
  const bool is_float = literal.find_first_of(".eE") != std::string_view::npos;
  if (!is_float || literal.find('_') != std::string_view::npos) return std::string{literal};
  const char* begin = literal.data() + (literal.front() == '+' ? 1 : 0);
  double value = 0.0;
  const auto [end, ec] = real_from_chars(begin, literal.data() + literal.size(), value);
  if (ec != std::errc{} || end != literal.data() + literal.size()) return std::string{literal};
  std::string text = fmt::format("{}", value);
  if (text.find_first_of(".eEni") == std::string::npos) text += ".0";
  return text;
}

}  // namespace

std::string with_shortest_floats(std::string_view toml) {
  std::string out;
  out.reserve(toml.size());
  char quote = 0;        // inside a string: its quote character
  bool comment = false;  // after an unquoted '#', to the end of the line
  for (std::size_t k = 0; k < toml.size();) {
    const char c = toml[k];
    if (comment || quote != 0) {
      out += c;
      if (c == '\n') comment = false;
      if (quote == '"' && c == '\\' && k + 1 < toml.size()) {
        out += toml[++k];  // an escaped character, the quote included
      } else if (c == quote) {
        quote = 0;
      }
      ++k;
      continue;
    }
    if (c == '"' || c == '\'') {
      quote = c;
      out += c;
      ++k;
      continue;
    }
    if (c == '#') comment = true;
    // A value starts after '=', '[', ',' or a space; a key's digits follow a letter.
    const bool starts =
        (std::isdigit(static_cast<unsigned char>(c)) != 0 || c == '-' || c == '+') &&
        (k == 0 || std::string_view{" =[,\t"}.find(toml[k - 1]) != std::string_view::npos);
    if (!starts) {
      out += c;
      ++k;
      continue;
    }
    std::size_t end = k + 1;
    while (end < toml.size() && number_char(toml[end])) ++end;
    out += shortest(toml.substr(k, end - k));
    k = end;
  }
  return out;
}

}  // namespace pendular
