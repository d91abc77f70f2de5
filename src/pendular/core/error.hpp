#pragma once
// Errors that reach the user: each says where (file:line:col or command-line argument), which key,
// what was wrong and what would be valid. The CLI turns them into a message and an exit code.
#include <stdexcept>
#include <string>

namespace pendular {

/// Exit codes of the `pendular` program, documented in the README.
enum class ExitCode : int {
  success = 0,
  runtime_failure = 1,  ///< the simulation itself failed (non-finite state, I/O error)
  input_error = 2,      ///< bad configuration, bad command line, unreadable input file
  undecided = 3,        ///< a run hit max_time before its outcome was decided
};

/// A problem with what the user gave us. `what()` is the complete, printable message.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A failure while running (e.g. the state became non-finite).
class RuntimeFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace pendular
