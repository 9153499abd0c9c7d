#include "volume/focus_context.h"

#include <algorithm>
#include <cmath>

#include "volume/base/format.h"

namespace dc::volume {
namespace {

TfTable physicalTable(const TransferFunction& tf, const Volume& v, double ratio) {
  const auto [lo, hi] = v.valueRange();
  return TfTable(tf, ValueScaling{}, lo, hi > lo ? hi : lo + 1.0, ratio);
}

// 1 − (1 − α)^w on premultiplied RGBA (the ray caster's segment scaling).
glm::vec4 scaleSegment(const glm::vec4& rgba, float w) {
  if (w == 1.0f || rgba.a <= 0.0f) return rgba;
  if (rgba.a >= 1.0f) return w > 0.0f ? rgba : glm::vec4(0.0f);
  const float a = -std::expm1(w * std::log1p(-rgba.a));
  return rgba * (a / rgba.a);
}

double minSpacing(const Volume& v) {
  const glm::dvec3 s = v.spacing();
  return std::min({s.x, s.y, s.z});
}

}  // namespace

std::string_view toString(Technique t) {
  return toName(kTechniqueNames, t);
}
std::optional<Technique> parseTechnique(std::string_view s) {
  return parseName(kTechniqueNames, s);
}

TransferFunction raisedOpacity(const TransferFunction& context, double factor) {
  std::vector<OpacityPoint> raised = context.opacityPoints();
  for (auto& q : raised) q.alpha = std::clamp(factor * q.alpha, 0.0, 1.0);
  return TransferFunction(context.colourPoints(), raised, context.referenceSpacing());
}

Result<void> checkTechnique(const TechniqueParams& p) {
  if (auto ok = checkRoi(p.roi); !ok) return ok;
  if (auto ok = checkProbe(p.probe); !ok) return ok;
  if (!(p.contextThreshold >= 0.0 && p.contextThreshold <= 1.0))
    return badUsage(strf("--context-threshold %g: must lie in [0, 1]", p.contextThreshold));
  if (p.partialStorage < 1 || p.partialStorage > 1000000)
    return badUsage(strf("--partial-storage %d: must lie in [1, 1000000]", p.partialStorage));
  if (p.technique == Technique::kVisibility) return checkVisibility(p.visibility);
  return {};
}

FocusContext::FocusContext(const Volume& volume, const TransferFunction& context,
                           const TransferFunction& focus, double contextThreshold)
    : marched_(&volume),
      context_(physicalTable(context, volume, 1.0)),
      focus_(physicalTable(focus, volume, context.referenceSpacing() / focus.referenceSpacing())),
      contextSpacing_(context.referenceSpacing()),
      threshold_(static_cast<float>(contextThreshold)) {}

FocusContext::FocusContext(const VolumePair& pair, const TransferFunction& context,
                           const TransferFunction& focus, double contextThreshold,
                           bool focusIsFirst)
    : marched_(&pair.first()),
      pair_(&pair),
      contextIsFirst_(!focusIsFirst),
      context_(physicalTable(context, focusIsFirst ? pair.second() : pair.first(), 1.0)),
      focus_(physicalTable(focus, focusIsFirst ? pair.first() : pair.second(),
                           context.referenceSpacing() / focus.referenceSpacing())),
      contextSpacing_(context.referenceSpacing()),
      threshold_(static_cast<float>(contextThreshold)) {}

float FocusContext::stepRatio(const RenderSettings& settings) const {
  return static_cast<float>(settings.sampleStep * minSpacing(*marched_) / contextSpacing_);
}

glm::vec4 FocusContext::classify(const SampleContext& c, float omegaPrime, float ratio) const {
  float vContext = c.value, vFocus = c.value;
  if (pair_) {
    const float other = pair_->secondValue(c.voxel, c.world);
    (contextIsFirst_ ? vFocus : vContext) = other;
  }
  // seed 000 eq. 5 (eq. 2 with one volume): (1 − ω')·α·c + ω'·β·d.
  glm::vec4 context(0.0f), focus(0.0f);
  if (std::isfinite(vContext)) context = context_.reference(context_.indexOfStored(vContext));
  if (std::isfinite(vFocus)) focus = focus_.corrected(focus_.indexOfStored(vFocus));
  context *= 1.0f - omegaPrime;
  if (context.a < threshold_) context = glm::vec4(0.0f);  // s_t (DESIGN.md, eq. 8)
  return scaleSegment(context + omegaPrime * focus, ratio * c.stepFraction);
}

SampleHooks FocusContext::hooks(const DoubleConeRoi& roi, bool withRegion,
                                const RenderSettings& settings) const {
  SampleHooks h;
  h.mayRaiseOpacity = true;  // the focus function sees what the context one hides
  const float ratio = stepRatio(settings);
  if (withRegion && !roi.inert()) {
    h.classify = [this, roi, ratio](const SampleContext& c, glm::vec4& rgba) {
      rgba = classify(c, roi.omegaPrime(roi.omega(c.world)), ratio);
    };
  } else {
    const float w = roi.low();
    h.classify = [this, w, ratio](const SampleContext& c, glm::vec4& rgba) {
      rgba = classify(c, w, ratio);
    };
  }
  return h;
}

}  // namespace dc::volume
