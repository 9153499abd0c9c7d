#include "viewer/output_mode.h"

namespace dc::viewer {
std::string_view toString(OutputMode m) {
  return toName(kOutputModeNames, m);
}

std::optional<OutputMode> parseOutputMode(std::string_view name) {
  return parseName(kOutputModeNames, name);
}

std::vector<std::string> outputModeNames() {
  return names(kOutputModeNames);
}

std::string outputModeList(bool withQuadBuffer) {
  std::string s;
  for (const auto& [mode, name] : kOutputModeNames) {
    if (!withQuadBuffer && mode == OutputMode::kQuadBuffer) continue;
    if (!s.empty()) s += ", ";
    s += name;
  }
  return s;
}

bool showsBothEyes(OutputMode m) {
  return m != OutputMode::kMonoLeft && m != OutputMode::kMonoRight;
}

}  // namespace dc::viewer
