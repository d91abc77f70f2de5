// The reference files' text and the comparison of a run with a file.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <vector>

#include "reference_data.hpp"

namespace pendular::reference {

namespace {

/// %.17g, or %.15g / %.16g where that reads back the same bits (1e-06 rather than
/// 9.9999999999999995e-07): exact, and stable as printf is.
std::string real_text(double v) {
  if (!std::isfinite(v)) throw std::invalid_argument("a reference value is not finite");
  for (const int digits : {15, 16}) {
    std::string s = fmt::format("{:.{}g}", v, digits);
    if (std::strtod(s.c_str(), nullptr) == v) return s;
  }
  return fmt::format("{:.17g}", v);
}

bool is_flat(const Document& v) {
  return v.is_array() &&
         std::none_of(v.begin(), v.end(), [](const Document& e) { return e.is_structured(); });
}

void write(const Document& v, int indent, std::string& out) {
  const std::string pad(static_cast<std::size_t>(indent) + 2, ' ');
  if (v.is_number_float()) {
    out += real_text(v.get<double>());
  } else if (v.is_primitive()) {
    out += v.dump();
  } else if (v.empty()) {
    out += v.is_array() ? "[]" : "{}";
  } else if (is_flat(v)) {
    out += '[';
    for (std::size_t k = 0; k < v.size(); ++k) {
      if (k > 0) out += ", ";
      write(v[k], 0, out);
    }
    out += ']';
  } else {
    out += v.is_array() ? "[\n" : "{\n";
    std::size_t k = 0;
    for (auto it = v.begin(); it != v.end(); ++it, ++k) {
      out += pad;
      if (v.is_object()) out += Document(it.key()).dump() + ": ";
      write(*it, indent + 2, out);
      out += k + 1 < v.size() ? ",\n" : "\n";
    }
    out += std::string(static_cast<std::size_t>(indent), ' ') + (v.is_array() ? "]" : "}");
  }
}

using nlohmann::json;

/// The comparison's findings: values that differ in kind (ids, flags, counts), and the worst of
/// the numbers, as its distance over the allowed one.
struct Findings {
  const json& tolerance;
  std::vector<std::string> differences;
  std::size_t outside = 0;
  double worst = 0.0;
  std::string worst_text;

  void differ(std::string what) { differences.push_back(std::move(what)); }

  void number(const std::string& where, const std::string& field, double expected, double got) {
    const double relative = tolerance.at("relative").get<double>();
    const double absolute = tolerance.at("absolute").at(field).get<double>();
    const double error = std::abs(got - expected);
    const double allowed = std::max(relative * std::abs(expected), absolute);
    const double score = error == 0.0 ? 0.0 : error / allowed;
    if (!(score <= 1.0)) ++outside;
    if (score > worst || std::isnan(score)) {
      worst = std::isnan(score) ? std::numeric_limits<double>::infinity() : score;
      worst_text = fmt::format(
          "{}: expected {}, got {}, relative error {:.3g} (tolerance: relative {:.3g}, absolute "
          "{:.3g})",
          where, real_text(expected), std::isfinite(got) ? real_text(got) : fmt::format("{}", got),
          expected != 0.0 ? error / std::abs(expected) : std::numeric_limits<double>::infinity(),
          relative, absolute);
    }
  }

  /// Field `field` of an entry: numbers within the tolerance, anything else equal.
  void value(const std::string& where, const std::string& field, const json& expected,
             const Document& got) {
    if (got.is_number_float() && expected.is_number()) {
      number(where, field, expected.get<double>(), got.get<double>());
    } else if (got.is_array() && expected.is_array() && got.size() == expected.size() &&
               std::all_of(got.begin(), got.end(),
                           [](const Document& g) { return g.is_number_float(); })) {
      for (std::size_t k = 0; k < got.size(); ++k)
        value(fmt::format("{}[{}]", where, k), field, expected[k], got[k]);
    } else if (expected != json(got)) {
      differ(fmt::format("{}: expected {}, got {}", where, expected.dump(), got.dump()));
    }
  }

  /// Entries (particles or pairs) matched by their `key` ("id" or "ids"), in the order both keep.
  void entries(const std::string& where, const std::string& what, const std::string& key,
               const json& expected, const Document& got) {
    const auto ids = [&](const auto& entry) {
      const auto& k = entry.at(key);
      std::vector<std::uint64_t> v;
      if (k.is_array()) {
        for (const auto& id : k) v.push_back(id.template get<std::uint64_t>());
      } else {
        v.push_back(k.template get<std::uint64_t>());
      }
      return v;
    };
    const auto name = [&](const auto& entry) {
      return fmt::format("{} {}", what, entry.at(key).dump());
    };
    std::size_t e = 0;
    std::size_t g = 0;
    while (e < expected.size() || g < got.size()) {
      if (g == got.size() || (e < expected.size() && ids(expected[e]) < ids(got[g]))) {
        differ(fmt::format("{}: {} is in the file, not in this run: {}", where, name(expected[e]),
                           expected[e].dump()));
        ++e;
      } else if (e == expected.size() || ids(got[g]) < ids(expected[e])) {
        differ(fmt::format("{}: {} is in this run, not in the file: {}", where, name(got[g]),
                           got[g].dump()));
        ++g;
      } else {
        const std::string at = fmt::format("{}: {}", where, name(got[g]));
        for (auto it = got[g].begin(); it != got[g].end(); ++it) {
          if (expected[e].contains(it.key())) {
            value(fmt::format("{} {}", at, it.key()), it.key(), expected[e][it.key()], *it);
          } else {
            differ(fmt::format("{} {}: not in the file", at, it.key()));
          }
        }
        ++e;
        ++g;
      }
    }
  }
};

}  // namespace

std::string format_document(const Document& d) {
  std::string out;
  write(d, 0, out);
  return out + "\n";
}

std::optional<std::string> mismatch(const json& expected, const Document& got) {
  // The set-up first: numbers of another packing or model are no measure of this one.
  for (const char* key : {"format", "case", "model", "config", "set_up"}) {
    if (!expected.contains(key) || expected[key] != json(got[key])) {
      return fmt::format(
          "the file's '{}' differs from the test's set-up; regenerate the reference data "
          "(scripts/regenerate-reference-data.sh) if the set-up was meant to change\n  file: "
          "{}\n  test: {}",
          key, expected.contains(key) ? expected[key].dump() : "(none)", got[key].dump());
    }
  }
  Findings f{expected.at("tolerance"), {}, 0, 0.0, {}};
  const json& shots = expected.at("snapshots");
  const Document& ours = got.at("snapshots");
  if (shots.size() != ours.size()) return "the file holds another number of snapshots";
  for (std::size_t s = 0; s < ours.size(); ++s) {
    const std::string where = fmt::format("after {} steps", ours[s].at("steps").get<int>());
    if (shots[s].at("steps") != json(ours[s].at("steps"))) return "the snapshots' steps differ";
    f.entries(where, "particle", "id", shots[s].at("particles"), ours[s].at("particles"));
    f.entries(where, "pair", "ids", shots[s].at("pairs"), ours[s].at("pairs"));
    for (auto it = ours[s].at("walls").begin(); it != ours[s].at("walls").end(); ++it) {
      f.value(fmt::format("{}: walls {}", where, it.key()), it.key(),
              shots[s].at("walls").at(it.key()), *it);
    }
  }
  if (f.differences.empty() && f.outside == 0) return std::nullopt;
  std::string report;
  for (std::size_t k = 0; k < std::min<std::size_t>(f.differences.size(), 8); ++k)
    report += f.differences[k] + "\n";
  if (f.differences.size() > 8)
    report += fmt::format("... {} differences in all\n", f.differences.size());
  if (f.outside > 0) {
    report +=
        fmt::format("{} values outside the tolerance; the worst: {}\n", f.outside, f.worst_text);
  }
  return report;
}

}  // namespace pendular::reference
