#include "viewer/focus_keys.h"

#include <algorithm>
#include <cmath>

namespace dc::viewer {
namespace {

void grow(double factor, FocusShape& s) {
  for (int a = 0; a < 3; ++a)
    s.size[a] = std::clamp(s.size[a] * factor, kFocusSizeMin, kFocusSizeMax);
}

// Into (−180, 180], so that repeated turns stay within the probe's range.
double wrapDeg(double deg) {
  double d = std::fmod(deg, 360.0);
  if (d > 180.0) d -= 360.0;
  if (d <= -180.0) d += 360.0;
  return d;
}

}  // namespace

bool applyFocusKey(Key key, KeyMods mods, bool hasShape, const glm::dvec3& cursorUnit,
                   FocusPlacement& p) {
  if (key == Key::kF) {
    if (p.followsCursor) p.centre = glm::clamp(cursorUnit, glm::dvec3(0.0), glm::dvec3(1.0));
    p.followsCursor = !p.followsCursor;
    return true;
  }
  if (p.followsCursor) return false;
  glm::dvec3 move(0.0);
  switch (key) {
    case Key::kJ:
      move.x = -kFocusStep;
      break;
    case Key::kL:
      move.x = kFocusStep;
      break;
    case Key::kK:
      move.y = -kFocusStep;
      break;
    case Key::kI:
      move.y = kFocusStep;
      break;
    case Key::kU:
      move.z = -kFocusStep;
      break;
    case Key::kO:
      move.z = kFocusStep;
      break;
    default:
      break;
  }
  if (move != glm::dvec3(0.0)) {
    p.centre = glm::clamp(p.centre + move, glm::dvec3(0.0), glm::dvec3(1.0));
    return true;
  }
  if (!hasShape) return false;
  const double turn = mods.shift ? -kFocusTurnDeg : kFocusTurnDeg;
  switch (key) {
    case Key::kX:
      p.shape.rotationDeg.x = wrapDeg(p.shape.rotationDeg.x + turn);
      return true;
    case Key::kY:
      p.shape.rotationDeg.y = wrapDeg(p.shape.rotationDeg.y + turn);
      return true;
    case Key::kZ:
      p.shape.rotationDeg.z = wrapDeg(p.shape.rotationDeg.z + turn);
      return true;
    case Key::kMinus:
      grow(1.0 / kFocusGrow, p.shape);
      return true;
    case Key::kEqual:
      grow(kFocusGrow, p.shape);
      return true;
    default:
      return false;
  }
}

bool applyFocusScroll(double dy, bool hasShape, FocusPlacement& p) {
  if (p.followsCursor || !hasShape || !(std::abs(dy) > 0.0) || !std::isfinite(dy)) return false;
  grow(std::pow(kFocusGrow, std::clamp(dy, -20.0, 20.0)), p.shape);
  return true;
}

}  // namespace dc::viewer
