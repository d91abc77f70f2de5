#include "pendular/core/atomic_file.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "pendular/core/error.hpp"

namespace pendular {

void create_output_directory(const std::filesystem::path& directory) {
  std::error_code ec;
  std::filesystem::create_directories(directory, ec);
  if (ec || !std::filesystem::is_directory(directory)) {
    throw RuntimeFailure(fmt::format("{}: error: cannot create the output directory: {}",
                                     directory.string(), ec ? ec.message() : "not a directory"));
  }
}

std::string output_directory_problem(const std::filesystem::path& directory) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path absolute = fs::absolute(directory, ec);
  fs::path at = ec ? directory : absolute;
  // The directory itself, or the nearest existing folder above it, which would hold it.
  while (!fs::exists(at, ec)) {
    if (!at.has_parent_path() || at.parent_path() == at) break;
    at = at.parent_path();
  }
  if (!fs::is_directory(at, ec)) {
    return at == absolute ? fmt::format("{} exists and is not a directory", directory.string())
                          : fmt::format("{} is not a directory", at.string());
  }
  if (::access(at.c_str(), W_OK | X_OK) != 0) {
    return fmt::format("{} is not writable ({})", at.string(), std::strerror(errno));
  }
  return {};
}

void write_file_atomically(const std::filesystem::path& path, std::string_view contents) {
  write_file_atomically(path,
                        [&](const ByteSink& sink) { sink(contents.data(), contents.size()); });
}

void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(const ByteSink&)>& produce) {
  // Unique per writer: the process id, and a serial number for the threads of one process
  // (two sweep workers may write the same point file).
  static std::atomic<std::uint64_t> serial{0};
  const std::filesystem::path tmp =
      path.parent_path() / fmt::format(".{}.tmp.{}.{}", path.filename().string(), ::getpid(),
                                       serial.fetch_add(1, std::memory_order_relaxed));
  const auto fail = [&](const char* what) {
    const std::string reason = std::strerror(errno);
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw RuntimeFailure(fmt::format("{}: error: cannot {}: {}", path.string(), what, reason));
  };
  if (!path.parent_path().empty()) {
    std::error_code dir_error;
    std::filesystem::create_directories(path.parent_path(), dir_error);  // failure shows below
  }
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) fail("create output file");
  bool written = true;
  try {
    produce([&](const char* data, std::size_t size) {
      written = written && std::fwrite(data, 1, size, f) == size;
    });
  } catch (...) {
    std::fclose(f);
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw;
  }
  const bool flushed = std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
  if (std::fclose(f) != 0 || !written || !flushed) fail("write output file");
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    errno = ec.value();
    fail("rename output file into place");
  }
}

}  // namespace pendular
