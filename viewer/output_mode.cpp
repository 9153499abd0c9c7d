#include "viewer/output_mode.h"

#include <array>
#include <utility>

namespace dc::viewer {
namespace {

constexpr std::array<std::pair<OutputMode, std::string_view>, 13> kNames{{
    {OutputMode::kQuadBuffer, "quad-buffer"},
    {OutputMode::kSideBySideFull, "side-by-side"},
    {OutputMode::kSideBySideHalf, "side-by-side-half"},
    {OutputMode::kTopBottom, "top-bottom"},
    {OutputMode::kAnaglyphGrey, "anaglyph-grey"},
    {OutputMode::kAnaglyphHalfColour, "anaglyph-half-colour"},
    {OutputMode::kAnaglyphDubois, "anaglyph-dubois"},
    {OutputMode::kAnaglyphGreenMagenta, "anaglyph-green-magenta"},
    {OutputMode::kRowInterlaced, "row-interlaced"},
    {OutputMode::kColumnInterlaced, "column-interlaced"},
    {OutputMode::kCheckerboard, "checkerboard"},
    {OutputMode::kMonoLeft, "mono-left"},
    {OutputMode::kMonoRight, "mono-right"},
}};

}  // namespace

std::string_view toString(OutputMode m) {
  for (const auto& [mode, name] : kNames) {
    if (mode == m) return name;
  }
  return "?";
}

std::optional<OutputMode> parseOutputMode(std::string_view name) {
  for (const auto& [mode, n] : kNames) {
    if (n == name) return mode;
  }
  return std::nullopt;
}

std::vector<std::string> outputModeNames() {
  std::vector<std::string> out;
  for (const auto& kv : kNames) out.emplace_back(kv.second);
  return out;
}

std::string outputModeList(bool withQuadBuffer) {
  std::string s;
  for (const auto& [mode, name] : kNames) {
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
