// Seed 000 §3, two-stage rendering: a base pass without the region stores, at every n-th
// sample of each ray (and at its end), the leading colour and transmission (C_L, T_L: the
// premultiplied RGBA composited in front of the sample) and the trailing colour C_T (the
// sample and all behind it, composited alone). Moving the region then re-marches only the
// stretch it touches, widened to stored positions, and combines
// C = C_L + T_L·(C_R + T_R·C_T) (eq. 7). Rays are never stopped early, so the result equals a
// single-pass render of the same technique without early termination, to float rounding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "volume/base/result.h"
#include "volume/camera.h"
#include "volume/focus_context.h"
#include "volume/image.h"
#include "volume/pixel_window.h"
#include "volume/raycaster.h"
#include "volume/roi_weight.h"

namespace dc::volume {

// The base component of one camera (one frame of one eye).
struct BaseComponents {
  int width = 0, height = 0, n = 1;
  float low = 0;                     // the l it was made for: ω' = l without the region
  glm::dmat4 clipFromWorld{1.0};     // the camera it was made for
  std::vector<std::int32_t> count;   // samples per pixel's ray (0: misses the volume)
  std::vector<std::int64_t> offset;  // first stored position of each pixel, and the total
  std::vector<glm::vec4> leading;    // C_L with T_L = 1 − a, per stored position
  std::vector<glm::vec4> trailing;   // C_T per stored position
  [[nodiscard]] std::size_t bytes() const;
};

// Stored positions of a ray of `count` samples at partial storage n: 0, n, 2n, … and count.
[[nodiscard]] std::int64_t storedPositions(std::int64_t count, int n);

// Samples taken by one supplemental pass, against a single pass over the same rays.
struct SupplementalStats {
  std::int64_t samples = 0;       // the widened stretches (Table 1's numerator)
  std::int64_t roiSamples = 0;    // samples with ω > 0 (the stretches before widening)
  std::int64_t totalSamples = 0;  // every sample of every ray (Table 1's denominator)
  std::int64_t rays = 0;          // rays the region touches
  double milliseconds = 0;
};

class TwoStageRenderer {
 public:
  // caster marches technique.marched(); both must outlive this. settings: the technique's
  // render settings (early termination is ignored: rays run to the end).
  TwoStageRenderer(const RayCaster& caster, const FocusContext& technique,
                   const RenderSettings& settings);

  // Only counts the samples of each ray (cheap; no storage): for Table 1 and storage sizes.
  [[nodiscard]] Result<std::vector<std::int32_t>> sampleCounts(const Camera& camera) const;
  // The base pass at partial storage factor n ≥ 1, for regions whose ω' falls to `low` (l).
  [[nodiscard]] Result<BaseComponents> base(const Camera& camera, int n, float low,
                                            RenderStats* stats = nullptr) const;
  // The base alone (ω' = l everywhere) as the ray caster's image (straight RGBA over the
  // settings' background): what the supplemental pass leaves outside the region's footprint.
  [[nodiscard]] Image baseImage(const BaseComponents& base) const;
  // The supplemental pass for region `roi` (built for this camera) over `base`, as the ray
  // caster's image: the base image with the rays of the region's screen footprint
  // (DoubleConeRoi::footprint) re-marched over their supplemental stretch.
  [[nodiscard]] Result<Image> supplemental(const BaseComponents& base, const Camera& camera,
                                           const DoubleConeRoi& roi,
                                           SupplementalStats* stats = nullptr) const;
  // The same into `out` (camera-sized RGBA holding the base image outside the footprint, e.g.
  // a copy of baseImage): only the footprint's rays are cast and its pixels written; returns
  // the footprint (empty: nothing written). What a viewer moving the region calls per frame.
  [[nodiscard]] Result<PixelRect> supplementalInto(const BaseComponents& base, const Camera& camera,
                                                   const DoubleConeRoi& roi, Image& out,
                                                   SupplementalStats* stats = nullptr) const;
  // Table 1 without storing anything: the samples a supplemental pass at factor n would take.
  [[nodiscard]] Result<SupplementalStats> countSupplemental(const Camera& camera,
                                                            const DoubleConeRoi& roi, int n) const;
  // The same technique in one pass with the region (rays run to the end): the reference.
  [[nodiscard]] Result<Image> singlePass(const Camera& camera, const DoubleConeRoi& roi,
                                         RenderStats* stats = nullptr) const;

 private:
  // Casts the rays of `rect` (through a camera cropped to it, or with cropped false through
  // the whole camera) into out; false when a ray's sample count differs from the base's.
  [[nodiscard]] Result<bool> march(const BaseComponents& base, const Camera& camera,
                                   const DoubleConeRoi& roi, const PixelRect& rect, bool cropped,
                                   Image& out, SupplementalStats& stats) const;

  const RayCaster& caster_;
  const FocusContext& technique_;
  RenderSettings settings_;
};

// The widened stretch [first, last) of a ray of `count` samples whose region samples are
// [roiFirst, roiLast): first down and last up to stored positions.
[[nodiscard]] std::pair<int, int> widenToStored(int roiFirst, int roiLast, int count, int n);

}  // namespace dc::volume
