#pragma once

// One table per enum names each value once; the name, the parse and the "'a', 'b' or 'c'" list
// of an error message are all read from it, so a new value cannot be spelled two ways.

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

namespace obsverify {

template <typename E, std::size_t N>
using EnumNames = std::array<std::pair<E, std::string_view>, N>;

// The name of `e`, or `missing` for a value the table leaves out (a "none" value that has a
// display name but must not be accepted by FromName).
template <typename E, std::size_t N>
constexpr std::string_view NameOf(const EnumNames<E, N>& table, E e,
                                  std::string_view missing = {}) {
  for (const auto& [value, name] : table)
    if (value == e) return name;
  return missing;
}

// The value named `name`; nullopt for a name the table does not hold.
template <typename E, std::size_t N>
constexpr std::optional<E> FromName(const EnumNames<E, N>& table, std::string_view name) {
  for (const auto& [value, text] : table)
    if (text == name) return value;
  return std::nullopt;
}

// "'a', 'b' or 'c'", in table order, for an error message.
template <typename E, std::size_t N>
std::string AlternativesText(const EnumNames<E, N>& table) {
  std::string out;
  for (std::size_t i = 0; i < N; ++i) {
    if (i > 0) out += i + 1 == N ? " or " : ", ";
    out.append("'").append(table[i].second).append("'");
  }
  return out;
}

// True when no value and no name appears twice (checked by static_assert next to each table).
template <typename E, std::size_t N>
constexpr bool NamesAreUnique(const EnumNames<E, N>& table) {
  for (std::size_t i = 0; i < N; ++i)
    for (std::size_t j = i + 1; j < N; ++j)
      if (table[i].first == table[j].first || table[i].second == table[j].second) return false;
  return true;
}

}  // namespace obsverify
