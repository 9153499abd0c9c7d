// Seed 000's focus+context classification on the CPU ray caster's hooks: region-enhanced DVR
// (eq. 2: one volume, a context and a focus transfer function blended by the ROI weight) and
// dual-modality DVR (eq. 5: the context modality through one, the focus modality through the
// other), with ω' = l + (h − l)·ω (eq. 6) and the context threshold s_t (DESIGN.md's reading
// of eq. 8). The weighted opacity is corrected for the step afterwards: 1 − (1 − α_mix)^(Δs/Δs₀).
#pragma once

#include <optional>
#include <string_view>

#include <glm/glm.hpp>

#include "volume/base/enum_names.h"
#include "volume/base/result.h"
#include "volume/focal_probe.h"
#include "volume/raycaster.h"
#include "volume/render_settings.h"
#include "volume/roi_weight.h"
#include "volume/tf_table.h"
#include "volume/transfer_function.h"
#include "volume/visibility_guided.h"
#include "volume/volume_pair.h"

namespace dc::volume {

// The volume renderer's technique: plain, seed 000's region and dual, seed 001's probe and
// seed 003's visibility.
enum class Technique { kPlain, kRegion, kDual, kProbe, kVisibility };
inline constexpr EnumNames<Technique, 5> kTechniqueNames{{
    {Technique::kPlain, "plain"},
    {Technique::kRegion, "region"},
    {Technique::kDual, "dual"},
    {Technique::kProbe, "probe"},
    {Technique::kVisibility, "visibility"},
}};
[[nodiscard]] std::string_view toString(Technique t);
[[nodiscard]] std::optional<Technique> parseTechnique(std::string_view s);

struct TechniqueParams {
  Technique technique = Technique::kPlain;
  RoiParams roi;
  double contextThreshold = 0.0;  // s_t: weighted context opacities below it count as 0
  bool focusIsFirst = false;      // dual: swap the modalities (the first volume is the focus)
  int partialStorage = 4;         // n of the two-stage renderer (seed 000 §3)
  ProbeParams probe;              // seed 001's focal probe (volume/focal_probe.h)
  VisibilityParams visibility;    // seed 003 (volume/visibility_guided.h)
  bool operator==(const TechniqueParams&) const = default;
};
// Ranges of every parameter (bad ones named as their command-line options).
[[nodiscard]] Result<void> checkTechnique(const TechniqueParams& p);

// Region enhancement's default focus function: the context one with opacities ×factor
// (clamped to 1), so the region shows more of the same structures.
[[nodiscard]] TransferFunction raisedOpacity(const TransferFunction& context, double factor = 4.0);

class FocusContext {
 public:
  // Region enhancement: both transfer functions classify the one volume's values.
  FocusContext(const Volume& volume, const TransferFunction& context, const TransferFunction& focus,
               double contextThreshold);
  // Dual modality: the context modality is pair.first() unless focusIsFirst. The pair (and
  // its volumes) must outlive this.
  FocusContext(const VolumePair& pair, const TransferFunction& context,
               const TransferFunction& focus, double contextThreshold, bool focusIsFirst);

  // Δs/Δs₀ for the marched volume at these settings (Δs₀: the context function's spacing).
  [[nodiscard]] float stepRatio(const RenderSettings& settings) const;
  // One sample's premultiplied RGBA at weight ω' (eq. 2/5), corrected for a segment of
  // stepRatio reference spacings.
  [[nodiscard]] glm::vec4 classify(const SampleContext& c, float omegaPrime, float stepRatio) const;
  // Hooks of a render on a RayCaster over the marched volume: with the region, or (withRegion
  // false) the base of seed 000 §3, ω = 0 everywhere and so ω' = l.
  [[nodiscard]] SampleHooks hooks(const DoubleConeRoi& roi, bool withRegion,
                                  const RenderSettings& settings) const;
  [[nodiscard]] const Volume& marched() const { return *marched_; }

 private:
  const Volume* marched_;
  const VolumePair* pair_ = nullptr;
  bool contextIsFirst_ = true;
  TfTable context_, focus_;  // indexed by physical value; focus_ at the context's Δs₀
  double contextSpacing_;
  float threshold_;
};

}  // namespace dc::volume
