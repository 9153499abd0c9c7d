// The keys that place the volume scene's region (seed 000) or focal probe (seed 001) when the
// 3D cursor does not drive it. F toggles between following the cursor and placing by keys
// (detaching leaves it where it is); placed, J/L move it along −x/+x, K/I along −y/+y and
// U/O along −z/+z of the volume's box by 2 % of the box; the probe also turns 15° about the
// world's x, y or z axis with X, Y, Z (Shift+X/Y/Z back) and shrinks or grows by 10 % with
// − and = (or the wheel, which otherwise moves the cursor in depth).
#pragma once

#include <glm/glm.hpp>

#include "viewer/followed_region.h"
#include "viewer/gl/render_context.h"

namespace dc::viewer {

inline constexpr double kFocusStep = 0.02;                          // of the box, per key press
inline constexpr double kFocusTurnDeg = 15.0;                       // per key press
inline constexpr double kFocusGrow = 1.1;                           // per key press or wheel notch
inline constexpr double kFocusSizeMin = 0.01, kFocusSizeMax = 2.0;  // half-axes, of the edge

// Where the region or probe is placed when it does not follow the cursor.
struct FocusPlacement {
  bool followsCursor = true;
  glm::dvec3 centre{0.5, 0.5, 0.5};  // unit cube of the volume's box, kept inside it
  FocusShape shape;                  // the probe's; a region ignores it
};

// Applies one key press; true when it changed the placement (hasShape: the probe's keys apply).
// `cursorUnit` is where the cursor is (unit cube): detaching places the focus there.
bool applyFocusKey(Key key, KeyMods mods, bool hasShape, const glm::dvec3& cursorUnit,
                   FocusPlacement& p);
// One wheel step: scales a placed probe; false (the wheel moves the cursor) otherwise.
bool applyFocusScroll(double dy, bool hasShape, FocusPlacement& p);

}  // namespace dc::viewer
