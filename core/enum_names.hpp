// Closed choices as their names, declared once per enum: the config schema reads and writes them
// by these names, the docs list them, and output files and messages show them.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace rocklab::core {

// Enums as strings, in one place per enum:
//   template <> struct core::EnumNames<Bridge> {
//     static constexpr std::array<std::pair<Bridge, std::string_view>, 3> kValues{{
//         {Bridge::kQuarter, "quarter"}, {Bridge::kHalf, "half"}, {Bridge::kFull, "full"}}};
//   };
template <class E>
struct EnumNames;

template <class E>
concept NamedEnum = std::is_enum_v<E> && requires {
  EnumNames<E>::kValues;
};

template <NamedEnum E>
std::string_view EnumToString(E value) {
  for (const auto& [v, name] : EnumNames<E>::kValues) {
    if (v == value) return name;
  }
  return "?";
}

template <NamedEnum E>
std::optional<E> EnumFromString(std::string_view text) {
  for (const auto& [v, name] : EnumNames<E>::kValues) {
    if (name == text) return v;
  }
  return std::nullopt;
}

template <NamedEnum E>
std::vector<std::string> EnumChoices() {
  std::vector<std::string> out;
  for (const auto& entry : EnumNames<E>::kValues) out.emplace_back(entry.second);
  return out;
}

}  // namespace rocklab::core
