#include "tests/json_schema.h"

#include <cmath>
#include <regex>
#include <set>
#include <stdexcept>

namespace dc::testing {
namespace {

using nlohmann::json;

// clang-format off
const std::set<std::string> kKnownKeywords = {
    "$schema", "$id", "$defs", "$ref", "$comment", "title", "description", "examples",
    "default", "type", "const", "enum", "minimum", "maximum", "exclusiveMinimum",
    "exclusiveMaximum", "minLength", "pattern", "properties", "required",
    "additionalProperties", "items", "prefixItems", "minItems", "maxItems", "uniqueItems",
    "allOf", "anyOf", "oneOf", "not"};
// clang-format on

bool hasType(const json& v, const std::string& type) {
  if (type == "object") return v.is_object();
  if (type == "array") return v.is_array();
  if (type == "string") return v.is_string();
  if (type == "boolean") return v.is_boolean();
  if (type == "null") return v.is_null();
  if (type == "number") return v.is_number();
  // JSON Schema: an integer is any number with a zero fractional part.
  if (type == "integer")
    return v.is_number_integer() ||
           (v.is_number_float() && std::floor(v.get<double>()) == v.get<double>());
  throw std::invalid_argument("unknown schema type \"" + type + "\"");
}

std::string child(const std::string& ptr, const std::string& key) {
  std::string escaped;
  for (char c : key) escaped += c == '~' ? "~0" : c == '/' ? "~1" : std::string(1, c);
  return ptr + "/" + escaped;
}

}  // namespace

const json& JsonSchema::at(const std::string& schemaPointer) const {
  if (schemaPointer.empty() || schemaPointer[0] != '#')
    throw std::invalid_argument("only local $refs (\"#/...\") are supported: " + schemaPointer);
  const json* s = &root_.at(json::json_pointer(schemaPointer.substr(1)));
  for (int depth = 0; s->is_object() && s->contains("$ref"); ++depth) {
    if (depth > 32) throw std::invalid_argument("$ref cycle at " + schemaPointer);
    s = &at((*s)["$ref"].get<std::string>());
  }
  return *s;
}

std::vector<SchemaViolation> JsonSchema::validate(const json& instance,
                                                  const std::string& schemaPointer) const {
  std::vector<SchemaViolation> out;
  check(at(schemaPointer), instance, "", out);
  return out;
}

void JsonSchema::check(const json& s, const json& v, const std::string& ptr,
                       std::vector<SchemaViolation>& out) const {
  if (s.is_boolean()) {
    if (!s.get<bool>()) out.push_back({ptr, "no value is allowed here"});
    return;
  }
  for (const auto& [key, value] : s.items()) {
    if (!kKnownKeywords.contains(key))
      throw std::invalid_argument("schema keyword \"" + key + "\" is outside the subset");
  }
  auto fail = [&](const std::string& m) { out.push_back({ptr, m}); };
  if (s.contains("$ref")) check(at(s["$ref"].get<std::string>()), v, ptr, out);
  if (s.contains("type")) {
    const json& t = s["type"];
    bool any = false;
    if (t.is_string()) any = hasType(v, t.get<std::string>());
    for (const auto& one : t.is_array() ? t : json::array()) any = any || hasType(v, one);
    if (!any) {
      fail("must be of type " + t.dump() + ", not " + v.type_name());
      return;  // the other keywords would only repeat it
    }
  }
  if (s.contains("const") && v != s["const"]) fail("must be " + s["const"].dump());
  if (s.contains("enum")) {
    bool found = false;
    for (const auto& e : s["enum"]) found = found || e == v;
    if (!found) fail(v.dump() + " is not one of " + s["enum"].dump());
  }
  if (v.is_number()) {
    const double d = v.get<double>();
    if (s.contains("minimum") && !(d >= s["minimum"].get<double>()))
      fail(v.dump() + " < minimum " + s["minimum"].dump());
    if (s.contains("maximum") && !(d <= s["maximum"].get<double>()))
      fail(v.dump() + " > maximum " + s["maximum"].dump());
    if (s.contains("exclusiveMinimum") && !(d > s["exclusiveMinimum"].get<double>()))
      fail(v.dump() + " ≤ exclusiveMinimum " + s["exclusiveMinimum"].dump());
    if (s.contains("exclusiveMaximum") && !(d < s["exclusiveMaximum"].get<double>()))
      fail(v.dump() + " ≥ exclusiveMaximum " + s["exclusiveMaximum"].dump());
  }
  if (v.is_string()) {
    const auto& str = v.get_ref<const std::string&>();
    if (s.contains("minLength") && str.size() < s["minLength"].get<std::size_t>())
      fail("must have at least " + s["minLength"].dump() + " characters");
    if (s.contains("pattern") && !std::regex_search(str, std::regex(s["pattern"].get<std::string>(),
                                                                    std::regex::ECMAScript)))
      fail(v.dump() + " does not match " + s["pattern"].dump());
  }
  if (v.is_object()) {
    const json props = s.value("properties", json::object());
    for (const auto& r : s.value("required", json::array())) {
      if (!v.contains(r.get<std::string>()))
        fail("missing required key \"" + r.get<std::string>() + "\"");
    }
    for (const auto& [key, value] : v.items()) {
      if (props.contains(key)) {
        check(props[key], value, child(ptr, key), out);
      } else if (s.contains("additionalProperties")) {
        const json& extra = s["additionalProperties"];
        if (extra.is_boolean() && !extra.get<bool>())
          out.push_back({child(ptr, key), "unknown key \"" + key + "\""});
        else
          check(extra, value, child(ptr, key), out);
      }
    }
  }
  if (v.is_array()) {
    const json prefix = s.value("prefixItems", json::array());
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (i < prefix.size())
        check(prefix[i], v[i], child(ptr, std::to_string(i)), out);
      else if (s.contains("items"))
        check(s["items"], v[i], child(ptr, std::to_string(i)), out);
    }
    if (s.contains("minItems") && v.size() < s["minItems"].get<std::size_t>())
      fail("must have at least " + s["minItems"].dump() + " items");
    if (s.contains("maxItems") && v.size() > s["maxItems"].get<std::size_t>())
      fail("must have at most " + s["maxItems"].dump() + " items");
    if (s.value("uniqueItems", false)) {
      for (std::size_t i = 0; i < v.size(); ++i)
        for (std::size_t k = i + 1; k < v.size(); ++k)
          if (v[i] == v[k])
            fail("items " + std::to_string(i) + " and " + std::to_string(k) + " are equal");
    }
  }
  for (const auto& sub : s.value("allOf", json::array())) check(sub, v, ptr, out);
  auto passes = [&](const json& sub) {
    std::vector<SchemaViolation> tmp;
    check(sub, v, ptr, tmp);
    return tmp.empty();
  };
  if (s.contains("anyOf")) {
    bool any = false;
    for (const auto& sub : s["anyOf"]) any = any || passes(sub);
    if (!any) fail("matches none of anyOf");
  }
  if (s.contains("oneOf")) {
    int n = 0;
    std::vector<SchemaViolation> closest;
    for (const auto& sub : s["oneOf"]) {
      std::vector<SchemaViolation> tmp;
      check(sub, v, ptr, tmp);
      if (tmp.empty())
        ++n;
      else if (closest.empty() || tmp.size() < closest.size())
        closest = tmp;
    }
    if (n == 0) {
      fail("matches none of oneOf; closest: " + describe(closest));
    } else if (n > 1) {
      fail("matches " + std::to_string(n) + " of oneOf (exactly one allowed)");
    }
  }
  if (s.contains("not") && passes(s["not"]))
    fail("matches a schema it must not: " + s["not"].dump());
}

std::string describe(const std::vector<SchemaViolation>& violations) {
  std::string s;
  for (const auto& v : violations)
    s += (s.empty() ? "" : "; ") + (v.pointer.empty() ? std::string("(root)") : v.pointer) + ": " +
         v.message;
  return s;
}

}  // namespace dc::testing
