// The ways a stereo pair reaches the eyes (seed 004 §4.3): one enum shared by the display
// profiles, the compositor and the command line.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "volume/base/enum_names.h"

namespace dc::viewer {

enum class OutputMode {
  kQuadBuffer,            // GL_STEREO back-left/back-right buffers (shutter glasses)
  kSideBySideFull,        // two full eye images next to each other (mirror stereoscope)
  kSideBySideHalf,        // each eye squeezed to half width, low-pass filtered first (3D TV)
  kTopBottom,             // left eye above the right, full size each
  kAnaglyphGrey,          // red-cyan from each eye's luminance
  kAnaglyphHalfColour,    // red from left luminance, green/blue from right colour
  kAnaglyphDubois,        // red-cyan, Dubois least-squares matrices
  kAnaglyphGreenMagenta,  // green from the left eye, red/blue from the right (luminance)
  kRowInterlaced,         // even rows left, odd rows right (line-polarised displays)
  kColumnInterlaced,      // even columns left, odd right (parallax barrier)
  kCheckerboard,          // (x + y) even left, odd right (DLP 3D)
  kMonoLeft,
  kMonoRight,
};

inline constexpr EnumNames<OutputMode, 13> kOutputModeNames{{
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

[[nodiscard]] std::string_view toString(OutputMode m);
[[nodiscard]] std::optional<OutputMode> parseOutputMode(std::string_view name);
[[nodiscard]] std::vector<std::string> outputModeNames();
// "side-by-side, side-by-side-half, ..." for error messages.
[[nodiscard]] std::string outputModeList(bool withQuadBuffer = true);
// How many eyes a mode shows (mono modes need only one rendered).
[[nodiscard]] bool showsBothEyes(OutputMode m);

}  // namespace dc::viewer
