#include "pendular/core/input_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "pendular/core/error.hpp"

namespace pendular {

namespace {
/// Closes a descriptor on every path out.
struct Descriptor {
  int fd;
  explicit Descriptor(int descriptor) noexcept : fd(descriptor) {}
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
};

std::string size_text(std::uintmax_t bytes) {
  return bytes >= 1000000 ? fmt::format("{:.1f} MB", static_cast<double>(bytes) / 1e6)
                          : fmt::format("{} bytes", bytes);
}
}  // namespace

std::string read_input_file(const std::filesystem::path& file, std::string_view what,
                            std::uintmax_t max_bytes) {
  const auto fail = [&](const std::string& reason) {
    return InputError(fmt::format("{}: error: cannot read {}: {}", file.string(), what, reason));
  };
  // O_NONBLOCK: opening a FIFO without a writer returns at once; it is refused below. The
  // checks are made on the open descriptor, so the file cannot change in between.
  const Descriptor d(::open(file.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC));
  if (d.fd < 0) {
    throw fail(errno == ENOENT ? std::string{"no such file"} : std::string{std::strerror(errno)});
  }
  struct stat info {};
  if (::fstat(d.fd, &info) != 0) throw fail(std::strerror(errno));
  if (!S_ISREG(info.st_mode)) {
    throw fail(S_ISDIR(info.st_mode) ? "it is a directory" : "not a regular file");
  }
  const auto size = static_cast<std::uintmax_t>(info.st_size);
  if (size > max_bytes) {
    throw fail(fmt::format("{} is larger than the {} such a file can hold", size_text(size),
                           size_text(max_bytes)));
  }
  std::string bytes(static_cast<std::size_t>(size), '\0');
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t got = ::read(d.fd, bytes.data() + done, bytes.size() - done);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) throw fail(std::strerror(errno));
    if (got == 0) break;  // shrunk while read: what is there is parsed (and checked) as is
    done += static_cast<std::size_t>(got);
  }
  bytes.resize(done);
  return bytes;
}

std::uintmax_t physical_memory() noexcept {
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long page = ::sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0) return std::uintmax_t{1} << 35;
  return static_cast<std::uintmax_t>(pages) * static_cast<std::uintmax_t>(page);
}

}  // namespace pendular
