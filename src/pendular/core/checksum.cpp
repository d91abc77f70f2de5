#include "pendular/core/checksum.hpp"

#include <fmt/format.h>
#include <xxhash.h>

#include <new>

namespace pendular {

std::uint64_t xxh3_of(std::string_view bytes) noexcept {
  return XXH3_64bits(bytes.data(), bytes.size());
}

std::string xxh3_hex(std::string_view bytes) {
  return fmt::format("{:016x}", xxh3_of(bytes));
}

struct StreamingChecksum::State {
  XXH3_state_t* xxh;
};

StreamingChecksum::StreamingChecksum() : state_(std::make_unique<State>()) {
  state_->xxh = XXH3_createState();
  if (state_->xxh == nullptr) throw std::bad_alloc();
  XXH3_64bits_reset(state_->xxh);
}

StreamingChecksum::~StreamingChecksum() {
  XXH3_freeState(state_->xxh);
}

void StreamingChecksum::add(const char* data, std::size_t size) noexcept {
  XXH3_64bits_update(state_->xxh, data, size);
}

std::uint64_t StreamingChecksum::value() const noexcept {
  return XXH3_64bits_digest(state_->xxh);
}

}  // namespace pendular
