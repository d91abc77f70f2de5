#include "pendular/io/toml_guard.hpp"

#include <fmt/format.h>

#include "pendular/core/error.hpp"

namespace pendular {

namespace {

bool is_bare_key_char(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-';
}

/// Where the string opened at `at` (a quote) ends: the index of its last quote (the text's
/// size where it does not end). `line` counts the newlines inside it.
std::size_t string_end(std::string_view text, std::size_t at, std::size_t& line) {
  const char quote = text[at];
  const std::string_view opening = text.substr(at, 3);
  const bool triple = opening.size() == 3 && opening[1] == quote && opening[2] == quote;
  for (std::size_t end = at + (triple ? 3 : 1); end < text.size(); ++end) {
    if (text[end] == '\n') ++line;
    if (quote == '"' && text[end] == '\\') {
      if (end + 1 < text.size() && text[end + 1] == '\n') ++line;
      ++end;  // an escaped character, a quote included
      continue;
    }
    if (text[end] == quote && (!triple || text.substr(end, 3) == opening))
      return triple ? end + 2 : end;
  }
  return text.size();
}

}  // namespace

void check_toml_key_parts(std::string_view text, const std::string& name) {
  std::size_t line = 1;
  std::size_t dots = 0;      // dots of the current chain of parts
  bool after_part = false;   // the last token was a part (a bare key or a string)
  bool dot_pending = false;  // and a dot followed it
  const auto end_of_key = [&] {
    after_part = dot_pending = false;
    dots = 0;
  };
  const auto part = [&] {
    dots = dot_pending ? dots + 1 : 0;
    if (dots + 1 > max_toml_key_parts) {
      throw InputError(fmt::format(
          "{}:{}: error: a dotted key of more than {} parts; pendular's keys have at most a few",
          name, line, max_toml_key_parts));
    }
    after_part = true;
    dot_pending = false;
  };
  for (std::size_t at = 0; at < text.size(); ++at) {
    const char c = text[at];
    if (c == ' ' || c == '\t') continue;  // between the parts and the dots of one key
    if (c == '.') {
      if (after_part && !dot_pending) {
        dot_pending = true;
      } else {
        end_of_key();  // not between two parts
      }
    } else if (c == '#') {  // a comment, to the end of its line
      at = text.find('\n', at);
      if (at == std::string_view::npos) break;
      ++line;
      end_of_key();
    } else if (c == '"' || c == '\'') {  // a string: one part, however many dots it holds
      at = string_end(text, at, line);
      part();
    } else if (is_bare_key_char(c)) {
      while (at + 1 < text.size() && is_bare_key_char(text[at + 1])) ++at;
      part();
    } else {
      if (c == '\n') ++line;
      end_of_key();  // '=', a bracket, a comma, a newline: the key has ended
    }
  }
}

}  // namespace pendular
