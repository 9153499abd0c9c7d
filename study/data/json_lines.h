// Where each value of a JSON text sits: JSON pointer → 1-based line, for error messages
// (nlohmann-json keeps no positions, so a SAX pass over a counting iterator records them).
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "volume/base/result.h"

namespace dc::study {

class JsonLines {
 public:
  // The line of the value at `pointer` ("/datasets/head/source"); for a pointer that is not
  // there (a missing key), the line of its nearest parent that is.
  [[nodiscard]] int lineOf(const std::string& pointer) const;
  // The line of the key itself (same as the value's line unless the value starts later).
  void set(const std::string& pointer, int line) { lines_[pointer] = line; }

 private:
  std::map<std::string, int> lines_;
};

struct ParsedJson {
  nlohmann::json value;
  JsonLines lines;
};

// Deeper nesting of arrays and objects is refused before parsing (a protocol needs 5 levels).
inline constexpr int kMaxJsonDepth = 64;

// Parses `text` (named `file` in errors); a syntax error, or nesting deeper than
// kMaxJsonDepth, names its line.
[[nodiscard]] Result<ParsedJson> parseJsonWithLines(std::string_view text, const std::string& file);

// "/a/b" + "c" → "/a/b/c", escaping '~' and '/' as RFC 6901 does.
[[nodiscard]] std::string childPointer(const std::string& parent, std::string_view key);
[[nodiscard]] std::string childPointer(const std::string& parent, std::size_t index);

}  // namespace dc::study
