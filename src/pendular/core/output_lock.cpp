#include "pendular/core/output_lock.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "pendular/core/atomic_file.hpp"
#include "pendular/core/error.hpp"

namespace pendular {

namespace {
constexpr const char* lock_file_name = ".pendular.lock";
}  // namespace

OutputDirectoryLock::OutputDirectoryLock(const std::filesystem::path& directory) {
  create_output_directory(directory);
  const std::filesystem::path file = directory / lock_file_name;
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw RuntimeFailure(fmt::format("{}: error: cannot create the lock file: {}", file.string(),
                                     std::strerror(errno)));
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    std::string holder(32, '\0');
    const ssize_t got = ::pread(fd_, holder.data(), holder.size(), 0);
    holder.resize(got > 0 ? static_cast<std::size_t>(got) : 0);
    while (!holder.empty() && (holder.back() == '\n' || holder.back() == '\0')) holder.pop_back();
    ::close(fd_);
    fd_ = -1;
    throw InputError(fmt::format(
        "{}: error: another pendular (process {}) is writing into this output directory; wait "
        "for it to end, or choose another directory",
        directory.string(), holder.empty() ? std::string{"unknown"} : holder));
  }
  // Only a second writer's message needs the PID: the lock holds without it.
  const std::string pid = std::to_string(::getpid()) + "\n";
  [[maybe_unused]] const bool recorded =
      ::ftruncate(fd_, 0) == 0 && ::pwrite(fd_, pid.data(), pid.size(), 0) >= 0;
}

OutputDirectoryLock::~OutputDirectoryLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the lock
}

void remove_stale_temporaries(const std::filesystem::path& directory) {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(directory, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() > 1 && name[0] == '.' && name.find(".tmp.") != std::string::npos &&
        entry.is_regular_file(ec)) {
      std::filesystem::remove(entry.path(), ec);
    }
  }
}

}  // namespace pendular
