#include "pendular/core/pair_history.hpp"

namespace pendular {

namespace {

bool* flag_of(PairState& s, HistoryField f) noexcept {
  switch (f) {
    case HistoryField::active:
      return &s.active;
    case HistoryField::in_contact:
      return &s.in_contact;
    case HistoryField::ever_touched:
      return &s.ever_touched;
    case HistoryField::bridge_formed:
      return &s.bridge_formed;
    case HistoryField::rebounded:
      return &s.rebounded;
    case HistoryField::has_previous_margin:
      return &s.has_previous_margin;
    case HistoryField::capillary_term_cached:
      return &s.capillary_term_cached;
    case HistoryField::bridge_formed_now:
      return &s.bridge_formed_now;
    default:
      return nullptr;
  }
}

double* reals_of(PairState& s, HistoryField f) noexcept {
  switch (f) {
    case HistoryField::bridge_volume:
      return &s.bridge_volume;
    case HistoryField::previous_margin:
      return &s.previous_margin;
    case HistoryField::capillary_overlap_term:
      return &s.capillary_overlap_term;
    case HistoryField::tangential_spring:
      return &s.tangential_spring.x;
    default:
      return nullptr;
  }
}

template <class Visit>
void for_each_packed(const HistoryLayout& layout, Visit&& visit) {
  for (std::size_t k = 0; k < history_field_count; ++k) {
    const auto f = static_cast<HistoryField>(k);
    if (layout.has(f) && info(f).packed) visit(f);
  }
}

}  // namespace

std::string HistoryLayout::names() const {
  std::string text;
  for_each_packed(*this, [&](HistoryField f) {
    if (!text.empty()) text += ',';
    text += info(f).name;
  });
  return text;
}

std::optional<HistoryLayout> HistoryLayout::parse(std::string_view text, std::string& unknown) {
  HistoryLayout layout;
  while (!text.empty()) {
    const std::size_t comma = text.find(',');
    const std::string_view name = text.substr(0, comma);
    bool found = false;
    for (std::size_t k = 0; k < history_field_count; ++k) {
      if (history_fields[k].name == name && history_fields[k].packed) {
        layout.add(static_cast<HistoryField>(k));
        found = true;
      }
    }
    if (!found) {
      unknown = std::string(name);
      return std::nullopt;
    }
    text = comma == std::string_view::npos ? std::string_view{} : text.substr(comma + 1);
  }
  return layout;
}

void pack_history(const HistoryLayout& layout, const PairState& s,
                  std::span<std::byte> out) noexcept {
  auto& state = const_cast<PairState&>(s);  // read through the same accessors as unpack
  std::uint8_t flags = 0;
  unsigned flag_bit = 0;
  bool any_flag = false;
  std::size_t at = 0;
  for_each_packed(layout, [&](HistoryField f) {
    if (info(f).kind == HistoryKind::flag) any_flag = true;
  });
  if (any_flag) at = 1;
  for_each_packed(layout, [&](HistoryField f) {
    if (info(f).kind == HistoryKind::flag) {
      if (*flag_of(state, f)) flags = static_cast<std::uint8_t>(flags | (1U << flag_bit));
      ++flag_bit;
      return;
    }
    const std::size_t bytes = (info(f).kind == HistoryKind::vector ? 3 : 1) * sizeof(double);
    std::memcpy(out.data() + at, reals_of(state, f), bytes);
    at += bytes;
  });
  if (any_flag) out[0] = static_cast<std::byte>(flags);
}

PairState unpack_history(const HistoryLayout& layout, std::span<const std::byte> in) noexcept {
  PairState s;
  bool any_flag = false;
  for_each_packed(layout, [&](HistoryField f) {
    if (info(f).kind == HistoryKind::flag) any_flag = true;
  });
  const auto flags = any_flag ? static_cast<std::uint8_t>(in[0]) : std::uint8_t{0};
  std::size_t at = any_flag ? 1 : 0;
  unsigned flag_bit = 0;
  for_each_packed(layout, [&](HistoryField f) {
    if (info(f).kind == HistoryKind::flag) {
      *flag_of(s, f) = ((flags >> flag_bit) & 1U) != 0;
      ++flag_bit;
      return;
    }
    const std::size_t bytes = (info(f).kind == HistoryKind::vector ? 3 : 1) * sizeof(double);
    std::memcpy(reals_of(s, f), in.data() + at, bytes);
    at += bytes;
  });
  return s;
}

}  // namespace pendular
