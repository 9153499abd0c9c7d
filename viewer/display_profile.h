// The physical display a stereo pair is shown on: what turns screen parallax in pixels into
// millimetres and degrees of visual angle (seed 004 §4.2, eq. 19–21 need d and the screen).
// A protocol's display block (study/data's DisplayProfile) becomes one in study/run.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "viewer/output_mode.h"
#include "volume/base/result.h"

namespace dc::viewer {

struct DisplayProfile {
  std::string name;
  double screenWidthMm = 0;  // the visible image area
  double screenHeightMm = 0;
  int widthPx = 0;  // native resolution
  int heightPx = 0;
  double viewingDistanceMm = 0;  // eye to screen (through the mirrors for a stereoscope)
  double interpupillaryMm = 63;
  OutputMode defaultMode = OutputMode::kAnaglyphDubois;

  [[nodiscard]] double mmPerPixelX() const { return screenWidthMm / widthPx; }
  [[nodiscard]] double mmPerPixelY() const { return screenHeightMm / heightPx; }
  bool operator==(const DisplayProfile&) const = default;
};

// One eye's image as rendered (pixels) and as seen on the screen (millimetres).
struct EyeViewport {
  int widthPx = 0;
  int heightPx = 0;
  double widthMm = 0;
  double heightMm = 0;
  [[nodiscard]] double pixelsPerMm() const { return widthPx / widthMm; }
};

// The eye image size for a mode: full side-by-side and top-bottom split the screen, the
// other modes give each eye the whole screen (side-by-side-half renders full width and the
// TV stretches the squeezed half back). eyeWidthPx/eyeHeightPx > 0 override the pixel size;
// the millimetres follow from the profile's pixel pitch.
[[nodiscard]] EyeViewport eyeViewport(const DisplayProfile& p, OutputMode mode, int eyeWidthPx = 0,
                                      int eyeHeightPx = 0);

// JSON: {"name", "screen_mm": [w, h], "resolution_px": [w, h], "viewing_distance_mm",
// "interpupillary_mm" (optional, 63), "output_mode" (optional)}; unknown keys are refused.
// Ranges: screen_mm and viewing_distance_mm in [1, 1e5] mm, resolution_px whole numbers in
// [1, 65536], interpupillary_mm in (0, 100]. Errors name `file`.
[[nodiscard]] Result<DisplayProfile> displayProfileFromJson(std::string_view text,
                                                            std::string_view file = {});
[[nodiscard]] Result<DisplayProfile> loadDisplayProfile(const std::string& path);
[[nodiscard]] std::string toJson(const DisplayProfile& p);

// "desktop" (24-inch monitor, anaglyph), "3dtv" (55-inch TV, half side-by-side),
// "stereoscope" (mirror stereoscope on one 24-inch monitor, full side-by-side).
[[nodiscard]] Result<DisplayProfile> builtinDisplayProfile(std::string_view name);
[[nodiscard]] std::vector<std::string> builtinDisplayProfileNames();
// A built-in name, else a JSON file.
[[nodiscard]] Result<DisplayProfile> resolveDisplayProfile(const std::string& nameOrPath);

}  // namespace dc::viewer
