// libFuzzer target: the configuration reader (TOML text and --set assignments). Every input must
// either load or be rejected with an InputError whose message says where and what; any other
// exception, crash or sanitizer report is a finding.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "pendular/core/error.hpp"
#include "pendular/io/config.hpp"
#include "pendular/setup/collision_spec.hpp"
#include "pendular/setup/time_step_safety.hpp"

namespace {
void require_clear_message(const pendular::InputError& e) {
  const std::string_view msg = e.what();
  if (msg.find("error:") == std::string_view::npos) __builtin_trap();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const pendular::Config c = pendular::Config::parse(text, "fuzz.toml");
    (void)c.to_toml();
    const pendular::CollisionSpec spec = pendular::collision_spec_from(c);
    (void)pendular::time_step_report(spec).describe(spec.time_step);
  } catch (const pendular::InputError& e) {
    require_clear_message(e);
  }
  try {
    pendular::Config c = pendular::Config::defaults();
    c.apply_override(text);
    c.validate();
  } catch (const pendular::InputError& e) {
    require_clear_message(e);
  }
  return 0;
}
