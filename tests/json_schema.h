// A validator for the subset of JSON Schema (draft 2020-12) that DepthCue's schemas in
// protocols/ use, so tests can check files against them (Debian has no C++ validator we use):
// type, const, enum, minimum/maximum and their exclusive forms, minLength, pattern, properties,
// required, additionalProperties, items, prefixItems, minItems/maxItems, uniqueItems, allOf,
// anyOf, oneOf, not, and $ref to a pointer inside the same schema ("#/$defs/name").
// A keyword outside the subset is reported as an error rather than ignored.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace dc::testing {

struct SchemaViolation {
  std::string pointer;  // into the instance, "/systems/0/settings"
  std::string message;
};

class JsonSchema {
 public:
  explicit JsonSchema(nlohmann::json schema) : root_(std::move(schema)) {}
  [[nodiscard]] const nlohmann::json& root() const { return root_; }

  // Every violation found (empty: valid) against the root, or against the subschema at
  // `schemaPointer` ("#/$defs/technique").
  [[nodiscard]] std::vector<SchemaViolation> validate(const nlohmann::json& instance,
                                                      const std::string& schemaPointer = "#") const;
  // The subschema at a "#/..." pointer, $refs followed; throws when it does not exist.
  [[nodiscard]] const nlohmann::json& at(const std::string& schemaPointer) const;

 private:
  void check(const nlohmann::json& s, const nlohmann::json& v, const std::string& ptr,
             std::vector<SchemaViolation>& out) const;
  const nlohmann::json root_;
};

// "/a/0: message; /b: message" (for test failure output).
[[nodiscard]] std::string describe(const std::vector<SchemaViolation>& violations);

}  // namespace dc::testing
