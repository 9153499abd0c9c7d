// Strict parsing of the numbers and words in volume headers: whole-field matches only, so
// "12abc", "", "nan" and "1e999" are refused rather than half-read.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dc::volume {

[[nodiscard]] std::string_view trim(std::string_view s);
[[nodiscard]] std::string toLower(std::string_view s);
// Splits on blanks (spaces, tabs), dropping empty pieces.
[[nodiscard]] std::vector<std::string_view> splitWords(std::string_view s);

[[nodiscard]] std::optional<std::int64_t> parseInt64(std::string_view s);
// A finite double; nullopt for anything else (text, nan, inf, overflow).
[[nodiscard]] std::optional<double> parseFinite(std::string_view s);
// n finite doubles separated by blanks or commas, e.g. "1 1 2" or "1,1,2".
[[nodiscard]] std::optional<std::vector<double>> parseFiniteList(std::string_view s);

}  // namespace dc::volume
