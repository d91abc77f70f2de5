// `pendular`: the command-line front end. Parses the command line, runs one sub-command and turns
// every error into a clear message on stderr and a documented exit code (pendular::ExitCode).
#include <fmt/format.h>
#include <malloc.h>

#include <iostream>
#include <map>

#include "commands.hpp"
#include "pendular/core/error.hpp"
#include "pendular/version.hpp"

namespace {
int run(int argc, char** argv) {
  using pendular::ExitCode;
  CLI::App app{"pendular: DEM of wet granular matter in the pendular regime"};
  app.set_version_flag("--version", std::string{pendular::version});
  app.require_subcommand(1);
  std::map<std::string, pendular::cli::Command> commands{
      {"collide", pendular::cli::add_collide(app)},
      {"check", pendular::cli::add_check(app)},
      {"models", pendular::cli::add_models(app)},
      {"sweep", pendular::cli::add_sweep(app)},
      {"analyze", pendular::cli::add_analyze(app)},
      {"fit", pendular::cli::add_fit(app)},
      {"synth-tracks", pendular::cli::add_synth_tracks(app)},
      {"run", pendular::cli::add_run(app)},
  };
  // CLI11 reports an unknown first word as a missing subcommand; name it and the valid ones.
  if (argc > 1 && argv[1][0] != '-' && commands.count(argv[1]) == 0) {
    std::string valid;
    for (const auto& entry : commands) valid += (valid.empty() ? "" : ", ") + entry.first;
    std::cerr << fmt::format("error: unknown command '{}'; the commands are {} (pendular --help)\n",
                             pendular::printable(argv[1], 80), valid);
    return static_cast<int>(ExitCode::input_error);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : static_cast<int>(ExitCode::input_error);
  }
  try {
    for (const auto& [name, run] : commands) {
      if (app.got_subcommand(name)) return run();
    }
  } catch (const pendular::InputError& e) {
    std::cerr << e.what() << '\n';
    return static_cast<int>(ExitCode::input_error);
  } catch (const pendular::RuntimeFailure& e) {
    std::cerr << "error: " << e.what() << '\n';
    return static_cast<int>(ExitCode::runtime_failure);
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << '\n';
    return static_cast<int>(ExitCode::runtime_failure);
  }
  return static_cast<int>(ExitCode::input_error);
}
}  // namespace

int main(int argc, char** argv) {
  // Arrays of 128 KiB and more come from mmap and go back to the system when freed. glibc raises
  // this threshold by itself after such a free (to the freed size: a sphere file's 9 MB), and
  // the many-particle set-up's arrays then landed in the heap, whose freed parts are not given
  // back: 1-2 % more peak memory in a 100k-particle bed. A fixed threshold keeps the rule.
  ::mallopt(M_MMAP_THRESHOLD, 128 * 1024);
  // Nothing may escape main: even building the command line (allocation) is guarded.
  try {
    return run(argc, argv);
  } catch (...) {
    std::cerr << "internal error: unexpected exception\n";
    return static_cast<int>(pendular::ExitCode::runtime_failure);
  }
}
