#pragma once
// Closed sets of choices (a camera model, a filter, a trial's outcome) are enums. Their names are the
// text that scenes, CSV and JSON files carry: an enum opts in by specialising ChoiceNames with one name
// per enumerator, in declaration order (enumerators 0, 1, ... with no gaps). ToString and Parse are the
// two directions of that one table; text is parsed once, where it comes in (the scene loader, a
// command-line argument), and code past that boundary compares enums.

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace eyecatch {

// Specialise as: template <> struct ChoiceNames<E> {
//   static constexpr std::array<std::string_view, N> kNames{"first", "second", ...}; };
template <typename E>
struct ChoiceNames;

template <typename E>
std::string ToString(E choice) {
  return std::string(ChoiceNames<E>::kNames.at(static_cast<std::size_t>(choice)));
}

// The enumerator named `text` exactly, or nullopt.
template <typename E>
std::optional<E> Parse(std::string_view text) {
  const auto& names = ChoiceNames<E>::kNames;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == text) return static_cast<E>(i);
  }
  return std::nullopt;
}

// "first | second | ...", for documentation and messages.
template <typename E>
std::string ChoiceList() {
  std::string out;
  for (std::string_view name : ChoiceNames<E>::kNames) out += (out.empty() ? "" : " | ") + std::string(name);
  return out;
}

}  // namespace eyecatch
