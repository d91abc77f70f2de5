#pragma once
// One writer per output directory. A run or sweep holds an advisory lock (flock) on
// DIR/.pendular.lock while it writes there, so a second one started into the same directory
// refuses at once, naming the first one's process, instead of interleaving its frames with the
// first one's. The lock goes with the process however it ends (the kernel releases it), so a
// killed run leaves no stale lock, only its temporary files, which the next writer removes.
#include <filesystem>

namespace pendular {

class OutputDirectoryLock {
 public:
  /// Creates `directory` if missing and locks it; throws InputError naming the holder's PID
  /// when another process holds it, RuntimeFailure when the lock file cannot be made.
  explicit OutputDirectoryLock(const std::filesystem::path& directory);
  ~OutputDirectoryLock();
  OutputDirectoryLock(const OutputDirectoryLock&) = delete;
  OutputDirectoryLock& operator=(const OutputDirectoryLock&) = delete;

 private:
  int fd_ = -1;
};

/// Removes the temporary files (".NAME.tmp.PID.SERIAL") that a killed writer left in
/// `directory`; call it while holding the directory's lock.
void remove_stale_temporaries(const std::filesystem::path& directory);

}  // namespace pendular
