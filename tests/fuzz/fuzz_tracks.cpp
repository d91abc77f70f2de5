// libFuzzer target: the track-file reader and the collision analysis behind `pendular analyze`.
// Every input must be analysed or rejected with an InputError that says where and what; any
// other exception, crash, hang or sanitizer report is a finding.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "pendular/core/error.hpp"
#include "pendular/experiments/track_analysis.hpp"
#include "pendular/reports/track_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const pendular::Tracks tracks = pendular::parse_tracks(text, "fuzz.csv");
    (void)pendular::analyze_tracks(tracks);
  } catch (const pendular::InputError& e) {
    if (std::string_view{e.what()}.find("error") == std::string_view::npos) __builtin_trap();
  }
  return 0;
}
