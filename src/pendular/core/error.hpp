#pragma once
// Errors that reach the user: each says where (file:line:col or command-line argument), which key,
// what was wrong and what would be valid. The CLI turns them into a message and an exit code.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace pendular {

/// Exit codes of the `pendular` program, documented in docs/cli.md.
enum class ExitCode : int {
  success = 0,
  runtime_failure = 1,  ///< the simulation itself failed (non-finite state, I/O error)
  input_error = 2,      ///< bad configuration, bad command line, unreadable input file
  undecided = 3,        ///< a run hit max_time before its outcome was decided
};

/// `text` as it may appear inside a message: control characters (a NUL would cut the message
/// short) become \xNN, and text longer than `max_length` bytes is cut with "...".
inline std::string printable(std::string_view text, std::size_t max_length = 80) {
  std::string out;
  for (const char ch : text.substr(0, max_length)) {
    const auto byte = static_cast<unsigned char>(ch);
    if (byte < 0x20 || byte == 0x7f) {
      constexpr char hex[] = "0123456789abcdef";
      out += "\\x";
      out += hex[byte >> 4U];
      out += hex[byte & 0xfU];
    } else {
      out += ch;
    }
  }
  if (text.size() > max_length) out += "...";
  return out;
}

/// A problem with what the user gave us. `what()` is the complete, printable message (control
/// characters other than newlines are escaped, whatever the input held), at most
/// `max_message_length` bytes: a message that echoes a huge input keeps its start (where, which
/// key, what) and says how much was left out.
class InputError : public std::runtime_error {
 public:
  static constexpr std::size_t max_message_length = 4000;

  explicit InputError(const std::string& message) : std::runtime_error(escape_controls(message)) {}

 private:
  static std::string escape_controls(const std::string& full) {
    const std::string message = full.size() <= max_message_length
                                    ? full
                                    : full.substr(0, max_message_length) + "... (" +
                                          std::to_string(full.size() - max_message_length) +
                                          " more characters of the message left out)";
    std::string out;
    std::size_t start = 0;
    for (std::size_t end = message.find('\n');; end = message.find('\n', start)) {
      out += printable(std::string_view{message}.substr(
                           start, end == std::string::npos ? std::string::npos : end - start),
                       std::string::npos);
      if (end == std::string::npos) break;
      out += '\n';
      start = end + 1;
    }
    return out;
  }
};

/// A failure while running (e.g. the state became non-finite).
class RuntimeFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace pendular
