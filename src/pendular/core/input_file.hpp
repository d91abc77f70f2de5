#pragma once
// Files read back whole (checkpoints, sweep points, scenarios, configurations): only a regular
// file is opened, so that a FIFO cannot block the read, a device cannot feed it without end and
// a directory cannot surface as a stream error; and its size is checked before it is read.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace pendular {

/// The bytes of `file`. Throws InputError "FILE: error: cannot read WHAT: REASON" when it is
/// missing, not a regular file (after links), larger than `max_bytes` or unreadable.
std::string read_input_file(const std::filesystem::path& file, std::string_view what,
                            std::uintmax_t max_bytes);

/// The machine's physical memory (bytes); 32 GiB where it cannot be read.
std::uintmax_t physical_memory() noexcept;

/// Half of it: the bound on a file read whole into memory whose size grows with the run (a
/// checkpoint).
inline std::uintmax_t half_physical_memory() noexcept {
  return physical_memory() / 2;
}

}  // namespace pendular
