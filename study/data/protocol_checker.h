// Reads typed values out of a parsed JSON document and collects every problem with its line.
#pragma once

#include <array>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/data/json_lines.h"
#include "volume/base/enum_names.h"
#include "volume/base/result.h"

namespace dc::study {

class JsonChecker {
 public:
  JsonChecker(const JsonLines& lines, std::string file) : lines_(lines), file_(std::move(file)) {}

  void error(const std::string& pointer, const std::string& message);
  [[nodiscard]] std::vector<Error> takeErrors();
  [[nodiscard]] bool ok() const { return errors_.empty(); }
  [[nodiscard]] int lineOf(const std::string& pointer) const { return lines_.lineOf(pointer); }

  // "/display/refresh_hz" → "display.refresh_hz", "/datasets/0/id" → "datasets[0].id".
  [[nodiscard]] static std::string name(const std::string& pointer);

  // true when j is an object; reports keys outside `allowed`.
  bool object(const nlohmann::json& j, const std::string& pointer,
              std::initializer_list<std::string_view> allowed);
  // The member, or null (reported when required) when absent.
  const nlohmann::json* member(const nlohmann::json& obj, const std::string& pointer,
                               std::string_view key, bool required);

  // Each reads obj[key] into out when present and valid; out keeps its default otherwise.
  void number(const nlohmann::json& obj, const std::string& pointer, std::string_view key,
              double& out, double lo, double hi, bool required = false);
  void integer(const nlohmann::json& obj, const std::string& pointer, std::string_view key,
               int& out, int lo, int hi, bool required = false);
  void text(const nlohmann::json& obj, const std::string& pointer, std::string_view key,
            std::string& out, bool required = false);
  void choice(const nlohmann::json& obj, const std::string& pointer, std::string_view key,
              std::string& out, std::initializer_list<std::string_view> options,
              bool required = false);
  // One of the table's names, read into its enum value; true when it was.
  template <class E, std::size_t N>
  bool choice(const nlohmann::json& obj, const std::string& pointer, std::string_view key, E& out,
              const EnumNames<E, N>& table, bool required = false) {
    std::array<std::string_view, N> options;
    for (std::size_t i = 0; i < N; ++i) options[i] = table[i].name;
    std::string s;
    if (!choiceText(obj, pointer, key, s, options, required)) return false;
    out = *parseName(table, s);
    return true;
  }
  void boolean(const nlohmann::json& obj, const std::string& pointer, std::string_view key,
               bool& out);
  // A JSON array of exactly N numbers in [lo, hi].
  template <std::size_t N>
  bool numbers(const nlohmann::json& j, const std::string& pointer, std::array<double, N>& out,
               double lo, double hi) {
    if (!j.is_array() || j.size() != N) {
      error(pointer, name(pointer) + " must be an array of " + std::to_string(N) + " numbers");
      return false;
    }
    bool good = true;
    for (std::size_t i = 0; i < N; ++i) {
      const std::string p = childPointer(pointer, i);
      if (!j[i].is_number()) {
        error(p, name(p) + " must be a number, not " + std::string(j[i].type_name()));
        good = false;
      } else if (!inRange(j[i].get<double>(), lo, hi)) {
        error(p, name(p) + " = " + j[i].dump() + " is outside " + rangeText(lo, hi));
        good = false;
      } else {
        out[i] = j[i].get<double>();
      }
    }
    return good;
  }

  [[nodiscard]] static bool inRange(double v, double lo, double hi) { return v >= lo && v <= hi; }
  [[nodiscard]] static std::string rangeText(double lo, double hi);

 private:
  // true when obj[key] is present and one of options (then in out); reported otherwise.
  bool choiceText(const nlohmann::json& obj, const std::string& pointer, std::string_view key,
                  std::string& out, std::span<const std::string_view> options, bool required);

  const JsonLines& lines_;
  std::string file_;
  std::vector<Error> errors_;
};

}  // namespace dc::study
