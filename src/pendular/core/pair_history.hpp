#pragma once
// The fields of a pair's history (PairState) by name, and a pair's history packed on its own: a
// model part declares the fields it keeps (`history`), the model's layout is the union of its
// parts', and checkpoints (and any transfer of pairs between processes) carry a pair as the
// packed bytes of its layout's fields. Caches and transients are declared too but never packed:
// they are recomputed to the same bits, or matter within one evaluation only.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "pendular/core/pair_state_store.hpp"

namespace pendular {

enum class HistoryField : std::uint8_t {
  active,                  ///< the pair holds history
  in_contact,              ///< solids overlapped at the last evaluation
  ever_touched,            ///< solids have overlapped at some time
  bridge_formed,           ///< a liquid bridge joins the pair
  rebounded,               ///< a hard-sphere rebound fired during the current encounter
  has_previous_margin,     ///< previous_margin holds a value
  bridge_volume,           ///< m^3
  previous_margin,         ///< m, gap - rebound gap at the last evaluation
  tangential_spring,       ///< m, Mindlin displacement
  capillary_overlap_term,  ///< cache of the capillary law's volume term (shares previous_margin's
                           ///< bytes)
  capillary_term_cached,   ///< the cache holds a value
  bridge_formed_now,       ///< the bridge formed in the last evaluation
};
inline constexpr std::size_t history_field_count = 12;

enum class HistoryKind : std::uint8_t { flag, real, vector };

struct HistoryFieldInfo {
  std::string_view name;
  HistoryKind kind;
  bool packed;  ///< false: a cache or a transient, rebuilt after unpacking
};

inline constexpr std::array<HistoryFieldInfo, history_field_count> history_fields{{
    {"active", HistoryKind::flag, true},
    {"in_contact", HistoryKind::flag, true},
    {"ever_touched", HistoryKind::flag, true},
    {"bridge_formed", HistoryKind::flag, true},
    {"rebounded", HistoryKind::flag, true},
    {"has_previous_margin", HistoryKind::flag, true},
    {"bridge_volume", HistoryKind::real, true},
    {"previous_margin", HistoryKind::real, true},
    {"tangential_spring", HistoryKind::vector, true},
    {"capillary_overlap_term", HistoryKind::real, false},
    {"capillary_term_cached", HistoryKind::flag, false},
    {"bridge_formed_now", HistoryKind::flag, false},
}};

[[nodiscard]] constexpr const HistoryFieldInfo& info(HistoryField f) noexcept {
  return history_fields[static_cast<std::size_t>(f)];
}

/// The history fields a model keeps: a set, listed and packed in HistoryField order.
class HistoryLayout {
 public:
  constexpr HistoryLayout() = default;
  constexpr HistoryLayout& add(HistoryField f) noexcept {
    bits_ |= bit(f);
    return *this;
  }
  template <std::size_t N>
  constexpr HistoryLayout& add(const std::array<HistoryField, N>& fields) noexcept {
    for (const HistoryField f : fields) add(f);
    return *this;
  }
  constexpr HistoryLayout& remove(HistoryField f) noexcept {
    bits_ &= ~bit(f);
    return *this;
  }
  [[nodiscard]] constexpr bool has(HistoryField f) const noexcept { return (bits_ & bit(f)) != 0; }
  /// The fields that packing keeps.
  [[nodiscard]] constexpr HistoryLayout packed() const noexcept {
    HistoryLayout p;
    for (std::size_t k = 0; k < history_field_count; ++k) {
      const auto f = static_cast<HistoryField>(k);
      if (has(f) && info(f).packed) p.add(f);
    }
    return p;
  }
  /// Bytes of one packed pair: a byte of flag bits (if any flag is packed), then the reals and
  /// vectors in field order, little-endian doubles.
  [[nodiscard]] constexpr std::size_t packed_size() const noexcept {
    std::size_t size = 0;
    bool flags = false;
    for (std::size_t k = 0; k < history_field_count; ++k) {
      const auto f = static_cast<HistoryField>(k);
      if (!has(f) || !info(f).packed) continue;
      switch (info(f).kind) {
        case HistoryKind::flag:
          flags = true;
          break;
        case HistoryKind::real:
          size += sizeof(double);
          break;
        case HistoryKind::vector:
          size += 3 * sizeof(double);
          break;
      }
    }
    return size + (flags ? 1 : 0);
  }
  /// Whether every field of `other` is one of this layout's.
  [[nodiscard]] constexpr bool contains(const HistoryLayout& other) const noexcept {
    return (other.bits_ & ~bits_) == 0;
  }
  /// Two fields of the layout that share storage (the capillary cache and the rebound margin):
  /// a composition of parts must never keep both.
  [[nodiscard]] constexpr bool shares_storage() const noexcept {
    return has(HistoryField::capillary_overlap_term) && has(HistoryField::previous_margin);
  }
  /// "active,in_contact,...": the packed fields' names, as checkpoints record them.
  [[nodiscard]] std::string names() const;
  /// The layout of names() text, or nullopt with `unknown` set to the first name that is not a
  /// history field.
  [[nodiscard]] static std::optional<HistoryLayout> parse(std::string_view text,
                                                          std::string& unknown);
  friend constexpr bool operator==(const HistoryLayout&, const HistoryLayout&) = default;

 private:
  static constexpr std::uint32_t bit(HistoryField f) noexcept {
    return std::uint32_t{1} << static_cast<unsigned>(f);
  }
  std::uint32_t bits_ = 0;
};

/// Writes the packed fields of `layout` of `s` to out[0 .. layout.packed_size()).
void pack_history(const HistoryLayout& layout, const PairState& s,
                  std::span<std::byte> out) noexcept;

/// The state of packed bytes (the inverse of pack_history); fields outside the layout, caches and
/// transients take their defaults.
[[nodiscard]] PairState unpack_history(const HistoryLayout& layout,
                                       std::span<const std::byte> in) noexcept;

}  // namespace pendular
