// Seed 003's visibility-guided rendering on the CPU ray caster's hooks. Only the rays of the
// ROI's screen footprint are marched again; the plain image is reused for the rest:
//   1. footprint pass: on the footprint's rays, the first sample in the ROI (index k_roi) and
//      the visibility histogram (§IV, T_i·α_i binned by intensity) of the samples before it;
//      these rays stop at k_roi, so the pass is short;
//   2. iteration j = 1..N: the footprint's ROI rays rendered whole with A' = A·(1 − VH)^e on the
//      samples in front of k_roi (eq. 5, cumulative over iterations, §IV-C), which also gathers
//      the histogram and the ROI visibility T(k_roi) for the next iteration; it stops when the
//      ROI's mean visibility reaches the requested level (§IV-D).
// The ROI's samples show the functional volume through its own transfer function (weighted by
// g); ROI parts whose final visibility stays below a threshold are discarded: their rays keep
// the plain image, and the result lists them.
#pragma once

#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "volume/base/enum_names.h"
#include "volume/base/result.h"
#include "volume/camera.h"
#include "volume/image.h"
#include "volume/raycaster.h"
#include "volume/render_settings.h"
#include "volume/transfer_function.h"
#include "volume/visibility_histogram.h"
#include "volume/volume_pair.h"

namespace dc::volume {

// ROI-wide: one histogram over all the ROI's rays (§IV-A); per ray: one per ray (§IV-B).
enum class HistogramScope { kRoi, kRay };
inline constexpr EnumNames<HistogramScope, 2> kHistogramScopeNames{{
    {HistogramScope::kRoi, "roi"},
    {HistogramScope::kRay, "ray"},
}};

struct VisibilityParams {
  FunctionalWindow window;           // the ROI from the functional volume, when there is one
  bool geometric = false;            // an ellipsoid ROI instead (data without a functional volume)
  glm::dvec3 centre{0.5, 0.5, 0.5};  // geometric: unit-cube centre and radii
  glm::dvec3 radii{0.1, 0.1, 0.1};
  double visibility = 0.8;  // the requested mean ROI visibility
  int iterations = 3;       // at most
  double exponent = 1.0;    // e of eq. 5
  int bins = 16;            // 8 or 16 (§VI)
  HistogramScope scope = HistogramScope::kRoi;
  double discardBelow = 0.05;  // parts whose final visibility stays below it are discarded
  bool operator==(const VisibilityParams&) const = default;
};
// Ranges, with the bad value named by its command-line option.
[[nodiscard]] Result<void> checkVisibility(const VisibilityParams& p);

struct VisibilityIteration {
  double visibility = 0;    // the ROI's mean T(k_roi) after this iteration (0: plain)
  double contextKept = 1;   // mean over the ROI's rays of (1 − T)/(1 − T_plain): occlusion left
  double milliseconds = 0;  // this pass's wall clock
  double cpuMilliseconds = 0;  // its worker threads' CPU time
  std::int64_t samples = 0;
};

struct RoiPart {
  int label = 0;
  std::int64_t voxels = 0;
  std::int64_t rays = 0;  // ROI rays whose first ROI sample lies in this part
  double visibility = 0;  // final mean visibility
  bool discarded = false;
};

struct VisibilityResult {
  Image image;
  std::int64_t footprintPixels = 0, roiRays = 0;
  std::vector<VisibilityIteration> iterations;  // [0]: plain; then one per iteration run
  std::vector<RoiPart> parts;
  bool reached = false;              // the requested visibility was reached
  double finalVisibility = 0;        // mean over the kept parts' rays
  std::vector<float> histogram;      // the last ROI-wide normalised histogram (bins)
  std::vector<float> roiFactors;     // ROI-wide scope: the cumulative (1 − VH)^e per bin
  std::vector<float> visibilityMap;  // per pixel: final T(k_roi), −1 where no ROI ray
  HistogramBins bins;
  [[nodiscard]] int iterationsRun() const { return static_cast<int>(iterations.size()) - 1; }
  // One line: iterations, visibility per iteration, context kept, discarded parts.
  [[nodiscard]] std::string summary(double requested) const;
};

class VisibilityGuided {
 public:
  // caster: the anatomical volume (pair->first() when there is a pair) with its transfer
  // function; functionalTf colours the ROI's samples (unused without a pair). Refused: an
  // empty ROI (named by --window or --roi-radii), a geometric ROI with a pair or a functional
  // one without. Everything given must outlive this.
  [[nodiscard]] static Result<VisibilityGuided> make(const RayCaster& caster,
                                                     const VolumePair* pair,
                                                     const TransferFunction& functionalTf,
                                                     const VisibilityParams& p);

  // The technique's image for one camera (DVR only), reusing `plain` (the caster's render at
  // these settings without hooks) outside the ROI's rays.
  // fixedFactors (ROI-wide scope, bins entries): no iteration; the samples in front of the ROI
  // are modulated by these cumulative (1 − VH)^e factors (another view's roiFactors) in one
  // pass, so several views share one modulated transfer function.
  [[nodiscard]] Result<VisibilityResult> render(
      const Camera& camera, const RenderSettings& s, const Image& plain,
      const std::vector<float>* fixedFactors = nullptr) const;
  // The same, rendering the plain image first.
  [[nodiscard]] Result<VisibilityResult> render(const Camera& camera,
                                                const RenderSettings& s) const;

  [[nodiscard]] const RoiMask& mask() const { return mask_; }
  [[nodiscard]] const HistogramBins& bins() const { return bins_; }

 private:
  VisibilityGuided(const RayCaster& caster, const VolumePair* pair, const TransferFunction& ftf,
                   const VisibilityParams& p, RoiMask mask);
  struct Rays;
  [[nodiscard]] float membership(const glm::vec3& voxel, const glm::vec3& world) const;
  [[nodiscard]] SampleHooks footprintHooks(Rays& rays) const;
  [[nodiscard]] SampleHooks iterationHooks(Rays& rays, const RenderSettings& s) const;

  const RayCaster* caster_;
  const VolumePair* pair_;
  TransferFunction functionalTf_;
  VisibilityParams p_;
  RoiMask mask_;
  HistogramBins bins_;
  glm::mat4 voxelFromWorld_;
};

}  // namespace dc::volume
