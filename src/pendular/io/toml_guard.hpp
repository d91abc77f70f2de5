#pragma once
// What toml++ is not handed: its parser and its tables recurse once per part of a dotted key
// (`a.b.c = 1`, `[a.b.c]`), so a key of some 100 000 parts overflows the stack. pendular's keys
// have at most a few parts; a text whose keys have more is refused before it is parsed.
#include <cstddef>
#include <string>
#include <string_view>

namespace pendular {

/// The most parts of one dotted key accepted in a TOML text.
inline constexpr std::size_t max_toml_key_parts = 64;

/// Throws InputError ("NAME:LINE: error: ...") where a dotted key of `text` has more than
/// max_toml_key_parts parts. Strings and comments are skipped; a number's decimal point is one
/// dot between two parts, so no number reaches the bound.
void check_toml_key_parts(std::string_view text, const std::string& name);

}  // namespace pendular
