// libFuzzer target: the checkpoint reader behind `pendular run --restart`. Every input must load
// into a state the engine can step, or be rejected with an InputError that names the file; any
// other exception, crash, hang or sanitizer report is a finding. Format 5 inputs stop at the
// checksum, so the seed corpus also holds the same checkpoints in format 4 (no checksum), whose
// mutations reach every field of the reader.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>

#include "pendular/core/error.hpp"
#include "pendular/engine/flow_simulation.hpp"
#include "pendular/scenario/scenario_setup.hpp"
#include "pendular/scenario/scenario_spec.hpp"

#ifndef PENDULAR_FUZZ_SCENARIO
#error "PENDULAR_FUZZ_SCENARIO names the set-up whose checkpoints are read"
#endif

namespace {

const pendular::ScenarioSpec& scenario() {
  static const pendular::ScenarioSpec spec = pendular::load_scenario(PENDULAR_FUZZ_SCENARIO);
  return spec;
}

std::filesystem::path input_file() {
  static const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("fuzz-checkpoint-" + std::to_string(::getpid()));
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  {
    std::ofstream out(input_file(), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  pendular::FlowSimulation sim = pendular::make_flow_simulation(scenario());
  bool loaded = false;
  try {
    (void)sim.load_checkpoint(input_file());
    loaded = true;
  } catch (const pendular::InputError& e) {
    if (std::string_view{e.what()}.find(input_file().string()) == std::string_view::npos)
      __builtin_trap();
  }
  // A state that loads must step without undefined behaviour (a rebuild of the neighbour list
  // included: its displacement test runs every step).
  if (loaded)
    for (int k = 0; k < 3; ++k) sim.step();
  return 0;
}
