#pragma once
// XXH3-64 (xxHash, Debian libxxhash): the checksum of what pendular reads back (checkpoints,
// sweep points) and the fingerprint of a run's configuration. Not a cryptographic hash: it
// finds damage (a flipped byte, a truncation), not forgery.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

namespace pendular {

/// The XXH3-64 hash of `bytes`.
[[nodiscard]] std::uint64_t xxh3_of(std::string_view bytes) noexcept;

/// The same as 16 lower-case hex digits.
[[nodiscard]] std::string xxh3_hex(std::string_view bytes);

/// XXH3-64 of bytes given piece by piece (a streamed checkpoint).
class StreamingChecksum {
 public:
  StreamingChecksum();
  ~StreamingChecksum();
  StreamingChecksum(const StreamingChecksum&) = delete;
  StreamingChecksum& operator=(const StreamingChecksum&) = delete;

  void add(const char* data, std::size_t size) noexcept;
  [[nodiscard]] std::uint64_t value() const noexcept;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace pendular
