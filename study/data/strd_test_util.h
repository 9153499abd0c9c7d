// Test helpers: where the NIST StRD reference files live.
#pragma once

#include <filesystem>
#include <string>

namespace dc::study::test {

inline std::string sharedData(const std::string& rel) {
  return std::string(DEPTHCUE_SHARED_DIR) + "/data/" + rel;
}
inline bool haveSharedData(const std::string& rel) {
  return std::filesystem::exists(sharedData(rel));
}

}  // namespace dc::study::test
