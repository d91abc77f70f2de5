#pragma once
// A slot of the composed pair model holds either one part (a preset: every call resolves at
// compile time) or a run-time choice among the slot's parts (a std::variant: one jump per call,
// never a virtual call). `with_part` calls `f` on the part either way.
#include <cstddef>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>

namespace pendular {

template <class... Parts>
struct PartList {};

template <class... Parts>
std::variant<Parts...> choice_of(PartList<Parts...> /*list*/);
/// The run-time choice among a slot's registered parts.
template <class List>
using Choice = decltype(choice_of(List{}));

template <class Slot>
inline constexpr bool is_choice = false;
template <class... Parts>
inline constexpr bool is_choice<std::variant<Parts...>> = true;

template <class Part, class F>
requires(!is_choice<std::remove_cvref_t<Part>>) [[gnu::always_inline]] inline decltype(auto)
    with_part(Part& part, F&& f) {
  return std::forward<F>(f)(part);
}
/// Calls f on the part a choice holds: a chain of index tests the compiler inlines, with no
/// exception path (a choice is never valueless: parts do not throw on construction).
template <std::size_t I = 0, class Choice, class F>
[[gnu::always_inline]] inline decltype(auto) visit_part(Choice& choice, F& f) {
  constexpr std::size_t count = std::variant_size_v<std::remove_const_t<Choice>>;
  if constexpr (I + 1 == count) {
    return f(*std::get_if<I>(&choice));
  } else {
    if (choice.index() == I) return f(*std::get_if<I>(&choice));
    return visit_part<I + 1>(choice, f);
  }
}
template <class... Parts, class F>
[[gnu::always_inline]] inline decltype(auto) with_part(const std::variant<Parts...>& choice,
                                                       F&& f) {
  return visit_part(choice, f);
}
template <class... Parts, class F>
[[gnu::always_inline]] inline decltype(auto) with_part(std::variant<Parts...>& choice, F&& f) {
  return visit_part(choice, f);
}

/// Whether the slot holds `Part`: a slot that is `Part`, or a choice holding it.
template <class Part, class Slot>
[[nodiscard]] constexpr bool slot_holds(const Slot& slot) noexcept {
  if constexpr (std::is_same_v<Slot, Part>) {
    return true;
  } else if constexpr (is_choice<Slot>) {
    return std::holds_alternative<Part>(slot);
  } else {
    return false;
  }
}

/// The `Part` a slot holds; only where slot_holds<Part>(slot).
template <class Part, class Slot>
[[nodiscard]] const Part& part_held(const Slot& slot) noexcept {
  if constexpr (std::is_same_v<Slot, Part>) {
    return slot;
  } else {
    return *std::get_if<Part>(&slot);
  }
}

/// The part's name, whichever the slot holds.
template <class Slot>
[[nodiscard]] std::string_view part_name(const Slot& slot) {
  return with_part(slot, [](const auto& p) -> std::string_view { return p.name; });
}

}  // namespace pendular
