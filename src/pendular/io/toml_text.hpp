#pragma once
// TOML text as people read it: toml++ writes a double with all 17 significant digits
// (0.34999999999999998 for 0.35); the same text with each float in its shortest form that
// reads back to the same double (0.35).
#include <string>
#include <string_view>

namespace pendular {

/// `toml` with every float literal outside strings rewritten in the shortest form that parses
/// to the same double (still a float: "2.0", not "2"); integers, strings and keys unchanged.
std::string with_shortest_floats(std::string_view toml);

}  // namespace pendular
