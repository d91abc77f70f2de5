// Floats written as people read them (io/toml_text.hpp): the shortest text that reads back to
// the same double, everything else untouched.
#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "pendular/core/real_from_chars.hpp"
#include "pendular/io/toml_text.hpp"

namespace pendular {
namespace {

TEST(TomlText, FloatsTakeTheirShortestRoundTripForm) {
  EXPECT_EQ(with_shortest_floats("a = 0.34999999999999998\n"), "a = 0.35\n");
  EXPECT_EQ(with_shortest_floats("hi = [ 0.029999999999999999, -3.9999999999999998e-06 ]\n"),
            "hi = [ 0.03, -4e-06 ]\n");
  EXPECT_EQ(with_shortest_floats("e = 10000000.0\n"), "e = 10000000.0\n");  // stays a float
  EXPECT_EQ(with_shortest_floats("n = 3000\n"), "n = 3000\n");              // an integer
  EXPECT_EQ(with_shortest_floats("s = '0.34999999999999998' # 0.10000000000000001\n"),
            "s = '0.34999999999999998' # 0.10000000000000001\n");
  EXPECT_EQ(with_shortest_floats("q = \"a \\\" 0.10000000000000001\"\n"),
            "q = \"a \\\" 0.10000000000000001\"\n");
  EXPECT_EQ(with_shortest_floats("x2 = 1.5\n"), "x2 = 1.5\n");
}

// Random doubles through toml++'s own writer and back: the same bits.
TEST(TomlText, EveryFloatReadsBackToTheSameBits) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> mantissa(-10.0, 10.0);
  std::uniform_int_distribution<int> exponent(-300, 300);
  toml::table table;
  toml::array values;
  for (int k = 0; k < 2000; ++k) values.push_back(std::ldexp(mantissa(rng), exponent(rng) / 3));
  table.insert("v", values);
  std::ostringstream text;
  text << toml::toml_formatter{table};
  const toml::table back = toml::parse(with_shortest_floats(text.str()));
  const toml::array& read = *back["v"].as_array();
  ASSERT_EQ(read.size(), values.size());
  for (std::size_t k = 0; k < read.size(); ++k) {
    ASSERT_TRUE(read[k].is_floating_point()) << k;
    EXPECT_EQ(read[k].as_floating_point()->get(), values[k].as_floating_point()->get()) << k;
  }
}

}  // namespace
}  // namespace pendular

// The browser build's number reader (strtod, where libc++ has no floating-point from_chars)
// reads every text as the native build's std::from_chars does: value, end and error alike.
TEST(RealFromChars, StrtodPathReadsAsFromChars) {
  const std::vector<std::string> texts = {"0",
                                          "-0",
                                          "1.5",
                                          "0.2",
                                          "12",
                                          "3e-7",
                                          "1.0000000000000002",
                                          "2.2250738585072014e-308",
                                          "4.9e-324",
                                          "1e-400",
                                          "1e400",
                                          "-1e400",
                                          "0x1p3",
                                          "+1",
                                          " 1",
                                          "",
                                          "-",
                                          "1e",
                                          "1e+",
                                          "inf",
                                          "-inf",
                                          "nan",
                                          "1.5abc",
                                          ".5",
                                          "5.",
                                          "1_000",
                                          "0.1e1x",
                                          "7.9602e3,8"};
  std::vector<std::string> all = texts;
  std::mt19937_64 random(7);
  for (int k = 0; k < 2000; ++k) {  // random doubles in shortest and in 17-digit form
    const auto v = std::bit_cast<double>(random());
    if (!std::isfinite(v)) continue;
    char buffer[64];
    all.emplace_back(buffer, std::to_chars(buffer, buffer + sizeof buffer, v).ptr);
    all.emplace_back(
        buffer,
        std::to_chars(buffer, buffer + sizeof buffer, v, std::chars_format::scientific, 16).ptr);
  }
  for (const std::string& t : all) {
    double a = -123.0;
    double b = -123.0;
    const auto ra = std::from_chars(t.data(), t.data() + t.size(), a);
    const auto rb = pendular::strtod_from_chars(t.data(), t.data() + t.size(), b);
    EXPECT_EQ(ra.ec, rb.ec) << '"' << t << '"';
    EXPECT_EQ(ra.ptr - t.data(), rb.ptr - t.data()) << '"' << t << '"';
    if (ra.ec == std::errc{} && !std::isnan(a)) {
      EXPECT_EQ(std::bit_cast<std::uint64_t>(a), std::bit_cast<std::uint64_t>(b))
          << '"' << t << '"';
    }
  }
}
