// The motion cue (kinetic depth effect, seed 004 ch. 3 and §5.2.6): the scene rocks about the
// screen's vertical axis with angle(t) = A·sin(2πt/T), so its angular velocity follows a
// cosine (fastest through the centre, at rest at the turning points), turns continuously,
// or follows the user. On CPU-only machines the frames of one period are rendered once and
// cycled at the display rate. A condition gets only what it needs: motion-only renders one
// (centre) eye, stereo-only one pair and no sequence.
#pragma once

#include <optional>
#include <string_view>
#include <vector>

#include "volume/base/conditions.h"
#include "volume/base/enum_names.h"
#include "volume/base/result.h"

namespace dc::viewer {

// The cue conditions (dc::Cue, with needsSecondEye and needsSequence) are the study's factor.
enum class MotionKind { kRocking, kContinuous, kInteractive };
inline constexpr EnumNames<MotionKind, 3> kMotionKindNames{{
    {MotionKind::kRocking, "rocking"},
    {MotionKind::kContinuous, "continuous"},
    {MotionKind::kInteractive, "interactive"},
}};
[[nodiscard]] std::string_view toString(MotionKind k);
[[nodiscard]] std::optional<MotionKind> parseMotionKind(std::string_view s);

struct MotionParams {
  MotionKind kind = MotionKind::kRocking;
  double amplitudeDeg = 10;  // A
  double periodS = 2;        // T (rocking) or one revolution (continuous)
  int frames = 60;           // frames per period precomputed
  bool operator==(const MotionParams&) const = default;
};
// Amplitude in (0, 90], period > 0, frames in [2, 1000].
[[nodiscard]] Result<void> validate(const MotionParams& m);

// angle(t) = A·sin(2πt/T) and its derivative A·(2π/T)·cos(2πt/T).
[[nodiscard]] double rockingAngleDeg(double tS, double amplitudeDeg, double periodS);
[[nodiscard]] double rockingVelocityDegPerS(double tS, double amplitudeDeg, double periodS);
// The angle of a motion at time t: rocking, 360·t/T for continuous, `interactiveDeg` for
// interactive rotation.
[[nodiscard]] double motionAngleDeg(const MotionParams& m, double tS, double interactiveDeg = 0);
// The angles of the precomputed frames: frame k at t = k·T/frames (empty for interactive).
[[nodiscard]] std::vector<double> sequenceAngles(const MotionParams& m);
// For each angle, the index of the first one equal to it (within 1e-9°): a rocking period
// visits every angle but the turning points twice (sin(π − x) = sin x), so a precompute
// renders each distinct angle once and copies it to the frames that repeat it.
[[nodiscard]] std::vector<int> firstOfEqualAngles(const std::vector<double>& anglesDeg);
// The frame shown at time t when cycling the sequence (nearest earlier frame, wrapping).
[[nodiscard]] int frameAt(const MotionParams& m, double tS);

}  // namespace dc::viewer
