// `pendular`: the command-line front end. Parses the command line, runs one sub-command and turns
// every error into a clear message on stderr and a documented exit code (pendular::ExitCode).
#include <fmt/format.h>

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
  // Nothing may escape main: even building the command line (allocation) is guarded.
  try {
    return run(argc, argv);
  } catch (...) {
    std::cerr << "internal error: unexpected exception\n";
    return static_cast<int>(pendular::ExitCode::runtime_failure);
  }
}
