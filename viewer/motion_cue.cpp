#include "viewer/motion_cue.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "volume/base/format.h"

namespace dc::viewer {

std::string_view toString(MotionKind k) {
  return toName(kMotionKindNames, k);
}

std::optional<MotionKind> parseMotionKind(std::string_view s) {
  return parseName(kMotionKindNames, s);
}

Result<void> validate(const MotionParams& m) {
  if (!(m.amplitudeDeg > 0 && m.amplitudeDeg <= 90)) {
    return badUsage(strf("rocking amplitude must lie in (0, 90] degrees (got %g)", m.amplitudeDeg));
  }
  if (!(m.periodS > 0) || !std::isfinite(m.periodS)) {
    return badUsage(strf("motion period must be a positive number of seconds (got %g)", m.periodS));
  }
  if (m.frames < 2 || m.frames > 1000) {
    return badUsage(strf("frames per period must lie in [2, 1000] (got %d)", m.frames));
  }
  return {};
}

double rockingAngleDeg(double tS, double amplitudeDeg, double periodS) {
  return amplitudeDeg * std::sin(2 * std::numbers::pi * tS / periodS);
}

double rockingVelocityDegPerS(double tS, double amplitudeDeg, double periodS) {
  const double w = 2 * std::numbers::pi / periodS;
  return amplitudeDeg * w * std::cos(w * tS);
}

double motionAngleDeg(const MotionParams& m, double tS, double interactiveDeg) {
  switch (m.kind) {
    case MotionKind::kRocking:
      return rockingAngleDeg(tS, m.amplitudeDeg, m.periodS);
    case MotionKind::kContinuous:
      return std::fmod(360.0 * tS / m.periodS, 360.0);
    case MotionKind::kInteractive:
      break;
  }
  return interactiveDeg;
}

std::vector<double> sequenceAngles(const MotionParams& m) {
  std::vector<double> out;
  if (m.kind == MotionKind::kInteractive) return out;
  for (int k = 0; k < m.frames; ++k) out.push_back(motionAngleDeg(m, k * m.periodS / m.frames));
  return out;
}

std::vector<int> firstOfEqualAngles(const std::vector<double>& anglesDeg) {
  std::vector<int> out(anglesDeg.size());
  for (std::size_t i = 0; i < anglesDeg.size(); ++i) {
    out[i] = static_cast<int>(i);
    for (std::size_t j = 0; j < i; ++j) {
      if (std::abs(anglesDeg[j] - anglesDeg[i]) <= 1e-9) {
        out[i] = static_cast<int>(j);
        break;
      }
    }
  }
  return out;
}

int frameAt(const MotionParams& m, double tS) {
  const double phase = std::fmod(tS / m.periodS, 1.0);
  const int k = static_cast<int>(std::floor((phase < 0 ? phase + 1 : phase) * m.frames));
  return std::clamp(k, 0, m.frames - 1);
}

}  // namespace dc::viewer
