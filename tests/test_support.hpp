#pragma once
// Helpers shared by tests: temporary files and running the pendular binary.
#include <sys/wait.h>
#include <array>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace pendular::testing {

/// A file in a fresh temporary directory, removed with the directory at destruction.
class TempFile {
 public:
  TempFile(const std::string& name, const std::string& contents) {
    char tmpl[] = "/tmp/pendular-test-XXXXXX";
    dir_ = ::mkdtemp(tmpl);
    path_ = dir_ / name;
    std::ofstream(path_) << contents;
  }
  ~TempFile() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  [[nodiscard]] std::filesystem::path dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  std::filesystem::path path_;
};

/// The whole file, bytes as they are (empty if it cannot be read).
/// A triangle of a binary STL: three vertices as the format's floats.
using StlTriangle = std::array<std::array<float, 3>, 3>;

/// Writes `triangles` as a binary STL (80-byte header, count, then per triangle a zero normal,
/// the vertices and a zero attribute).
inline void write_binary_stl(const std::filesystem::path& file,
                             const std::vector<StlTriangle>& triangles) {
  std::string bytes(80, ' ');
  const auto count = static_cast<std::uint32_t>(triangles.size());
  bytes.append(reinterpret_cast<const char*>(&count), 4);
  for (const StlTriangle& t : triangles) {
    const float zero[3] = {0, 0, 0};
    bytes.append(reinterpret_cast<const char*>(zero), 12);
    for (const auto& v : t) bytes.append(reinterpret_cast<const char*>(v.data()), 12);
    bytes.append(2, '\0');
  }
  std::ofstream(file, std::ios::binary) << bytes;
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct CommandResult {
  int exit_code;
  std::string output;  ///< stdout and stderr together
};

/// Runs a shell command line, capturing stdout and stderr and the exit status.
inline CommandResult run_command(const std::string& command) {
  const std::string cmd = command + " 2>&1";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), static_cast<int>(buf.size()), pipe) != nullptr) out += buf.data();
  const int status = ::pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

/// Runs `pendular ARGS` through the shell, capturing output and exit status.
inline CommandResult run_pendular(const std::string& args) {
  return run_command(std::string{PENDULAR_BINARY} + " " + args);
}

/// `path` in single quotes, for a shell command line.
inline std::string quoted(const std::filesystem::path& path) {
  std::string out = "'";
  out += path.string();
  out += '\'';
  return out;
}

/// Starts the shell command `background` (its process is then $pid), waits until a file that
/// the shell pattern `written` names exists, then runs `then`: a signal or a second command is
/// sent once the first is surely under way, however slow its start (a fixed delay failed under
/// ASan on a loaded CI). The wait is capped at 120 s so that a broken run cannot hang the test.
inline CommandResult run_once_written(const std::string& background, const std::string& written,
                                      const std::string& then) {
  return run_command(background + " & pid=$!; i=0; until ls " + written +
                     " > /dev/null 2>&1 || [ $i -ge 2400 ]; do sleep 0.05; i=$((i+1)); done; " +
                     then);
}

}  // namespace pendular::testing
