#include "study/data/protocol_checker.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "volume/base/format.h"

namespace dc::study {

void JsonChecker::error(const std::string& pointer, const std::string& message) {
  errors_.push_back(Error{ErrorCode::kBadInput, message, file_, lines_.lineOf(pointer)});
}

std::vector<Error> JsonChecker::takeErrors() {
  // File order; stable so that problems on one line keep the order they were found in.
  std::stable_sort(errors_.begin(), errors_.end(),
                   [](const Error& a, const Error& b) { return a.line < b.line; });
  return std::move(errors_);
}

std::string JsonChecker::name(const std::string& pointer) {
  std::string out;
  std::size_t pos = 1;
  while (pos <= pointer.size() && !pointer.empty()) {
    std::size_t next = pointer.find('/', pos);
    if (next == std::string::npos) next = pointer.size();
    std::string seg;
    for (std::size_t i = pos; i < next; ++i) {
      if (pointer[i] == '~' && i + 1 < next) {
        seg += pointer[i + 1] == '1' ? '/' : '~';
        ++i;
      } else {
        seg += pointer[i];
      }
    }
    const bool index = !seg.empty() && std::all_of(seg.begin(), seg.end(), ::isdigit);
    if (index)
      out += "[" + seg + "]";
    else
      out += (out.empty() ? "" : ".") + seg;
    pos = next + 1;
  }
  return out.empty() ? "the protocol" : out;
}

std::string JsonChecker::rangeText(double lo, double hi) {
  const double big = std::numeric_limits<double>::max();
  if (hi >= big) return strf("[%g, ∞)", lo);
  if (lo <= -big) return strf("(−∞, %g]", hi);
  return strf("[%g, %g]", lo, hi);
}

bool JsonChecker::object(const nlohmann::json& j, const std::string& pointer,
                         std::initializer_list<std::string_view> allowed) {
  if (!j.is_object()) {
    error(pointer, name(pointer) + " must be an object, not " + std::string(j.type_name()));
    return false;
  }
  for (const auto& [key, value] : j.items()) {
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    std::string known;
    for (auto a : allowed) known += (known.empty() ? "" : ", ") + std::string(a);
    const std::string p = childPointer(pointer, key);
    error(p, strf("unknown key \"%s\" in %s (known: %s)", key.c_str(), name(pointer).c_str(),
                  known.c_str()));
  }
  return true;
}

const nlohmann::json* JsonChecker::member(const nlohmann::json& obj, const std::string& pointer,
                                          std::string_view key, bool required) {
  if (!obj.is_object()) return nullptr;
  auto it = obj.find(std::string(key));
  if (it == obj.end()) {
    if (required) error(pointer, "missing required key " + name(childPointer(pointer, key)));
    return nullptr;
  }
  return &*it;
}

void JsonChecker::number(const nlohmann::json& obj, const std::string& pointer,
                         std::string_view key, double& out, double lo, double hi, bool required) {
  const nlohmann::json* v = member(obj, pointer, key, required);
  if (!v) return;
  const std::string p = childPointer(pointer, key);
  if (!v->is_number()) {
    error(p, name(p) + " must be a number, not " + std::string(v->type_name()));
  } else if (const double d = v->get<double>(); !std::isfinite(d) || !inRange(d, lo, hi)) {
    error(p, name(p) + " = " + v->dump() + " is outside " + rangeText(lo, hi));
  } else {
    out = d;
  }
}

void JsonChecker::integer(const nlohmann::json& obj, const std::string& pointer,
                          std::string_view key, int& out, int lo, int hi, bool required) {
  const nlohmann::json* v = member(obj, pointer, key, required);
  if (!v) return;
  const std::string p = childPointer(pointer, key);
  if (!v->is_number_integer()) {
    error(p, name(p) + " must be an integer, not " +
                 (v->is_number() ? v->dump() : std::string(v->type_name())));
  } else if (const auto i = v->get<std::int64_t>(); i < lo || i > hi) {
    error(p, name(p) + " = " + v->dump() + strf(" is outside [%d, %d]", lo, hi));
  } else {
    out = static_cast<int>(i);
  }
}

void JsonChecker::text(const nlohmann::json& obj, const std::string& pointer, std::string_view key,
                       std::string& out, bool required) {
  const nlohmann::json* v = member(obj, pointer, key, required);
  if (!v) return;
  const std::string p = childPointer(pointer, key);
  if (!v->is_string()) {
    error(p, name(p) + " must be a string, not " + std::string(v->type_name()));
  } else if (v->get<std::string>().empty()) {
    error(p, name(p) + " must not be empty");
  } else {
    out = v->get<std::string>();
  }
}

void JsonChecker::choice(const nlohmann::json& obj, const std::string& pointer,
                         std::string_view key, std::string& out,
                         std::initializer_list<std::string_view> options, bool required) {
  (void)choiceText(obj, pointer, key, out, std::span(options.begin(), options.size()), required);
}

bool JsonChecker::choiceText(const nlohmann::json& obj, const std::string& pointer,
                             std::string_view key, std::string& out,
                             std::span<const std::string_view> options, bool required) {
  std::string s;
  const std::size_t before = errors_.size();
  text(obj, pointer, key, s, required);
  if (errors_.size() != before || s.empty()) return false;
  if (std::find(options.begin(), options.end(), s) != options.end()) {
    out = s;
    return true;
  }
  std::string known;
  for (auto o : options) known += (known.empty() ? "" : ", ") + std::string(o);
  const std::string p = childPointer(pointer, key);
  error(p, name(p) + " = \"" + s + "\" is not one of: " + known);
  return false;
}

void JsonChecker::boolean(const nlohmann::json& obj, const std::string& pointer,
                          std::string_view key, bool& out) {
  const nlohmann::json* v = member(obj, pointer, key, false);
  if (!v) return;
  const std::string p = childPointer(pointer, key);
  if (!v->is_boolean()) {
    error(p, name(p) + " must be true or false, not " + std::string(v->type_name()));
  } else {
    out = v->get<bool>();
  }
}

}  // namespace dc::study
