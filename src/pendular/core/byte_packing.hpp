#pragma once
// Values packed into bytes and read back, for messages between the processes of one run (the
// same program on the same kind of machine: native byte order, no versioning).
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>

namespace pendular {

template <class T>
void pack_value(std::string& out, const T& value) {
  static_assert(std::is_trivially_copyable_v<T>);
  out.append(reinterpret_cast<const char*>(&value), sizeof value);
}

inline void pack_text(std::string& out, std::string_view text) {
  pack_value(out, static_cast<std::uint64_t>(text.size()));
  out.append(text);
}

/// Reads what pack_value and pack_text wrote, in the same order; std::out_of_range past the end
/// (a message that does not hold what its reader expects is a program error).
class ByteReader {
 public:
  explicit ByteReader(std::string_view bytes) : bytes_(bytes) {}
  explicit ByteReader(std::string&&) = delete;  // it would read a destroyed string
  template <class T>
  T value() {
    static_assert(std::is_trivially_copyable_v<T>);
    T v;
    std::memcpy(&v, take(sizeof v).data(), sizeof v);
    return v;
  }
  std::string text() { return std::string{take(value<std::uint64_t>())}; }
  [[nodiscard]] bool at_end() const noexcept { return at_ == bytes_.size(); }
  [[nodiscard]] std::size_t remaining() const noexcept { return bytes_.size() - at_; }

 private:
  std::string_view take(std::size_t count) {
    if (count > bytes_.size() - at_) throw std::out_of_range("message ends before its contents");
    const std::string_view part = bytes_.substr(at_, count);
    at_ += count;
    return part;
  }
  std::string_view bytes_;
  std::size_t at_ = 0;
};

}  // namespace pendular
