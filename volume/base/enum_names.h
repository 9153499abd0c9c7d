// Enum <-> name tables, written once per enum and used by the command line, the protocol reader
// and JSON output: `inline constexpr EnumNames<Mode, 2> kModeNames{{{Mode::kA, "a"}, ...}};`,
// then toName, parseName and nameList (for error messages and --help) on that table.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dc {

template <class E>
struct EnumName {
  E value;
  std::string_view name;
};

template <class E, std::size_t N>
using EnumNames = std::array<EnumName<E>, N>;

// The name of e; "?" for a value the table lacks (a programmer error the tests catch).
template <class E, std::size_t N>
[[nodiscard]] constexpr std::string_view toName(const EnumNames<E, N>& table, E e) {
  for (const auto& [value, name] : table) {
    if (value == e) return name;
  }
  return "?";
}

// Exact, case-sensitive match: the spellings users write are the table's.
template <class E, std::size_t N>
[[nodiscard]] constexpr std::optional<E> parseName(const EnumNames<E, N>& table,
                                                   std::string_view name) {
  for (const auto& [value, n] : table) {
    if (n == name) return value;
  }
  return std::nullopt;
}

// "a, b, c" in table order, for error messages and --help; with lastSeparator " or ":
// "a, b or c".
template <class E, std::size_t N>
[[nodiscard]] std::string nameList(const EnumNames<E, N>& table, std::string_view separator = ", ",
                                   std::optional<std::string_view> lastSeparator = {}) {
  std::string out;
  for (std::size_t i = 0; i < N; ++i) {
    if (i > 0) out += (i + 1 == N && lastSeparator) ? *lastSeparator : separator;
    out += table[i].name;
  }
  return out;
}

template <class E, std::size_t N>
[[nodiscard]] std::vector<std::string> names(const EnumNames<E, N>& table) {
  std::vector<std::string> out;
  for (const auto& entry : table) out.emplace_back(entry.name);
  return out;
}

}  // namespace dc
