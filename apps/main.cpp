// `pendular`: the command-line front end. Parses the command line, runs one sub-command and turns
// every error into a clear message on stderr and a documented exit code (pendular::ExitCode).
#include <fmt/format.h>
#include <malloc.h>

#include <cstdio>
#include <iostream>
#include <map>
#include <streambuf>
#include <string>

#include "commands.hpp"
#include "pendular/core/error.hpp"
#include "pendular/core/process_group.hpp"
#include "pendular/version.hpp"

namespace {
using pendular::ExitCode;

/// Runs a command and turns what it throws into a message and an exit code. On several
/// processes only the root prints: an input error is every process's (each reads and checks
/// the same input), as is a SharedFailure; any other failure is this process's alone, and
/// ends every process (the others may wait for it in a collective) with its rank named.
int exit_code_of(const pendular::cli::Command& run) {
  const auto& group = pendular::ProcessGroup::world();
  const auto alone = [&](const std::string& message) {
    if (!group.distributed()) {
      std::cerr << message << '\n';
      return static_cast<int>(ExitCode::runtime_failure);
    }
    fmt::print(stderr, "rank {} of {}: {}\n", group.rank(), group.size(), message);
    std::fflush(stderr);
    group.abort(static_cast<int>(ExitCode::runtime_failure));
  };
  try {
    return run();
  } catch (const pendular::InputError& e) {
    std::cerr << e.what() << '\n';
    return static_cast<int>(ExitCode::input_error);
  } catch (const pendular::SharedFailure& e) {
    std::cerr << e.what() << '\n';
    return e.exit_code();
  } catch (const pendular::RuntimeFailure& e) {
    return alone(std::string{"error: "} + e.what());
  } catch (const std::exception& e) {
    return alone(std::string{"internal error: "} + e.what());
  }
}

int run(int argc, char** argv) {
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
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    // Every refusal starts with "error:", as the program's own do.
    std::cerr << fmt::format("error: {}\nrun with --help for the options\n", e.what());
    return static_cast<int>(ExitCode::input_error);
  }
  for (const auto& [name, run] : commands) {
    if (!app.got_subcommand(name)) continue;
    const auto& group = pendular::ProcessGroup::world();
    if (!group.distributed() || pendular::cli::shares_work(name)) return exit_code_of(run);
    // A command with nothing to share runs on the root; the others end with its exit code.
    const int code = group.is_root() ? exit_code_of(run) : 0;
    return std::stoi(group.broadcast(std::to_string(code)));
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
    const pendular::ProcessSession session(argc, argv);
    // Only the root speaks: the others' output would repeat its own (progress, results).
    const pendular::cli::QuietStreams quiet(!pendular::ProcessGroup::world().is_root());
    return run(argc, argv);
  } catch (const pendular::InputError& e) {
    std::cerr << e.what() << '\n';
    return static_cast<int>(pendular::ExitCode::input_error);
  } catch (...) {
    std::cerr << "internal error: unexpected exception\n";
    return static_cast<int>(pendular::ExitCode::runtime_failure);
  }
}
