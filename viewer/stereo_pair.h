// Rendering a stereo pair for a rig, exactly (two renders) or by sharing work between the
// eyes: the left eye is rendered with a depth per pixel and warped to the right along the
// rows by the disparity of that depth (seed 004 §4.4.1: "uses the image generated for one
// eye and warps it to the view of the other, followed by patching"); holes are patched from
// the farther neighbour in the row. The shared pair approximates; its error is measured by
// `depthcue bench stereo`. Toe-in has vertical parallax, so it is always rendered exactly.
#pragma once

#include <optional>
#include <string_view>

#include "viewer/eye_renderer.h"
#include "viewer/stereo_camera.h"
#include "volume/base/enum_names.h"
#include "volume/base/result.h"
#include "volume/image.h"

namespace dc::viewer {

enum class PairStrategy { kExact, kShared };
inline constexpr EnumNames<PairStrategy, 2> kPairStrategyNames{{
    {PairStrategy::kExact, "exact"},
    {PairStrategy::kShared, "shared"},
}};
[[nodiscard]] std::string_view toString(PairStrategy s);
[[nodiscard]] std::optional<PairStrategy> parsePairStrategy(std::string_view s);

struct StereoPair {
  volume::Image left, right;  // final eye images, on-axis pan applied
  std::int64_t patchedPixels = 0;
  double milliseconds = 0;
};

// One eye's final image (the on-axis pan applied).
[[nodiscard]] Result<volume::Image> renderEye(const EyeRenderer& renderer, const StereoRig& rig,
                                              Eye eye);
// The shared strategy takes its depths at 1/depthScale resolution (see renderWithDepth).
inline constexpr int kSharedDepthScale = 4;
[[nodiscard]] Result<StereoPair> renderStereoPair(const EyeRenderer& renderer, const StereoRig& rig,
                                                  PairStrategy strategy,
                                                  int depthScale = kSharedDepthScale);

// The warp on its own: the right eye's camera image (before any pan) from the left eye's
// camera image and depths. Counts the pixels it had to patch.
[[nodiscard]] volume::Image warpLeftToRight(const EyeImage& left, const StereoRig& rig,
                                            std::int64_t* patched = nullptr);

}  // namespace dc::viewer
