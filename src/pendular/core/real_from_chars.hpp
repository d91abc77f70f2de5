#pragma once
// std::from_chars for a double, where the standard library has it (GCC's libstdc++), and the same
// contract through strtod where it does not (LLVM 14's libc++, which the WebAssembly build of
// the browser explorer uses). Both round correctly, so both builds read every number alike.
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <string>
#include <system_error>

namespace pendular {

/// std::from_chars(first, last, value) by strtod (in the "C" locale, the program's).
inline std::from_chars_result strtod_from_chars(const char* first, const char* last,
                                                double& value) {
  // from_chars takes no leading blank or '+', and reads a hexadecimal "0x..." as the "0";
  // strtod would take all three.
  const char* p = first;
  if (p != last && *p == '-') ++p;
  if (p == last || *p == '+' || *p == ' ' || *p == '\t' || *p == '\n' || *p == '\r' || *p == '\f' ||
      *p == '\v')
    return {first, std::errc::invalid_argument};
  if (*p == '0' && p + 1 != last && (p[1] == 'x' || p[1] == 'X')) {
    value = *first == '-' ? -0.0 : 0.0;
    return {p + 1, std::errc{}};
  }
  const std::string text(first, last);  // strtod needs the terminating NUL
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str()) return {first, std::errc::invalid_argument};
  const char* stop = first + (end - text.c_str());
  // strtod flags a subnormal result too; from_chars only one that overflows or rounds to zero.
  if (errno == ERANGE && (v == 0.0 || std::isinf(v))) return {stop, std::errc::result_out_of_range};
  value = v;
  return {stop, std::errc{}};
}

inline std::from_chars_result real_from_chars(const char* first, const char* last, double& value) {
#if defined(__cpp_lib_to_chars) || defined(__GLIBCXX__)
  return std::from_chars(first, last, value);
#else
  return strtod_from_chars(first, last, value);
#endif
}

}  // namespace pendular
