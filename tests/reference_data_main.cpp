// pendular_reference_data: writes the reference-data bank (tests/reference_data.hpp).
//   pendular_reference_data --write DIR [CASE...]   every case, or those named, to DIR/CASE.json
//   pendular_reference_data --list                  the case names
// scripts/regenerate-reference-data.sh runs it on tests/reference.
#include <fmt/format.h>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "pendular/core/atomic_file.hpp"
#include "reference_data.hpp"

namespace {

int usage() {
  std::fputs("usage: pendular_reference_data --write DIR [CASE...] | --list\n", stderr);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace pendular::reference;
  const std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if (args.size() == 1 && args[0] == "--list") {
      for (const ReferenceCase& c : reference_cases()) fmt::print("{}\n", c.name);
      return 0;
    }
    if (args.size() < 2 || args[0] != "--write") return usage();
    const std::filesystem::path dir = args[1];
    std::vector<const ReferenceCase*> cases;
    for (std::size_t k = 2; k < args.size(); ++k) cases.push_back(&reference_case(args[k]));
    if (cases.empty()) {
      for (const ReferenceCase& c : reference_cases()) cases.push_back(&c);
    }
    std::filesystem::create_directories(dir);
    for (const ReferenceCase* c : cases) {
      // The scalar loop writes the files; the test holds every instruction set to them.
      const Document d = run_reference_case(*c);
      const std::filesystem::path file = dir / (c->name + ".json");
      pendular::write_file_atomically(file, format_document(d));
      fmt::print(
          "{}: {} ({} particles; pairs with history: {} after 0 steps, {} after {}; {} "
          "list builds)\n",
          file.string(), d["model"].get<std::string>(), d["set_up"]["particles"].get<std::size_t>(),
          d["snapshots"][0]["pairs"].size(), d["snapshots"][1]["pairs"].size(),
          d["snapshots"][1]["steps"].get<int>(), d["list_builds"].get<int>());
    }
    return 0;
  } catch (const std::exception& e) {
    fmt::print(stderr, "pendular_reference_data: {}\n", e.what());
    return 1;
  }
}
