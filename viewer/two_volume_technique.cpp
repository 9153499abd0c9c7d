#include "viewer/two_volume_technique.h"

#include "volume/base/format.h"
#include "volume/tumour_phantom.h"
#include "volume/volume_io.h"

namespace dc::viewer {
using namespace dc::volume;

Result<Volume> openSecondVolume(const std::string& source, const Volume& first) {
  auto v = source == kTumourSource ? makeTumourPet(first) : openVolume(source);
  if (!v) return v;
  if (auto ok = requireFiniteVoxel(*v, source); !ok) return std::unexpected(ok.error());
  return v;
}

TransferFunction secondVolumeRamp(const Volume& v) {
  const auto r = v.valueRange();
  const double lo = r[0], hi = r[1] > r[0] ? r[1] : r[0] + 1.0, w = hi - lo;
  return TransferFunction(
      {{lo, {0.5, 0.0, 0.0}}, {lo + 0.5 * w, {1.0, 0.3, 0.0}}, {hi, {1.0, 1.0, 0.3}}},
      {{lo, 0.0}, {lo + 0.35 * w, 0.0}, {lo + 0.6 * w, 0.3}, {hi, 0.8}});
}

Result<std::unique_ptr<TwoVolumeTechnique>> TwoVolumeTechnique::make(const RayCaster& caster,
                                                                     const TechniqueParams& p,
                                                                     const SecondVolume& second,
                                                                     const std::string& firstName) {
  const bool dual = p.technique == Technique::kDual;
  if (!dual && p.technique != Technique::kVisibility)
    return badUsage("the two-volume technique is dual or visibility");
  const bool needsSecond = dual || !p.visibility.geometric;
  if (needsSecond && !second.volume)
    return badUsage(dual ? "technique dual needs a second volume (the other modality)"
                         : "technique visibility needs a functional volume (or a geometric ROI)");
  if (!dual && p.visibility.scope != HistogramScope::kRoi)
    return badUsage(
        "technique visibility in a stereo scene uses the ROI-wide histogram (histogram roi): "
        "one modulation shared by every eye and frame");
  std::unique_ptr<TwoVolumeTechnique> t(new TwoVolumeTechnique());
  t->caster_ = &caster;
  t->p_ = p;
  t->secondName_ = second.name;
  if (needsSecond) {
    auto pair = VolumePair::make(caster.volume(), *second.volume, firstName, second.name);
    if (!pair) return std::unexpected(pair.error());
    t->pair_.emplace(*pair);
    t->secondTf_ = second.tf ? *second.tf : secondVolumeRamp(*second.volume);
  }
  if (dual) {
    // The context modality is the first volume unless focusIsFirst (seed 000 eq. 5).
    const TransferFunction& first = caster.transferFunction();
    const TransferFunction& context = p.focusIsFirst ? t->secondTf_ : first;
    const TransferFunction& focus = p.focusIsFirst ? first : t->secondTf_;
    t->dual_ = std::make_unique<FocusContext>(*t->pair_, context, focus, p.contextThreshold,
                                              p.focusIsFirst);
    return t;
  }
  auto vg =
      VisibilityGuided::make(caster, t->pair_ ? &*t->pair_ : nullptr, t->secondTf_, p.visibility);
  if (!vg) {
    Error e = vg.error();
    if (!p.visibility.geometric && e.message.starts_with("--window"))
      e.message += " (" + second.name + ")";
    return std::unexpected(e);
  }
  t->vg_.emplace(std::move(*vg));
  return t;
}

Result<void> TwoVolumeTechnique::install(EyeRenderer& renderer, const Camera& centreCamera,
                                         std::string& note, bool roiFollows) {
  if (dual_) {
    renderer.setTechnique([this, &renderer](const Camera& camera, SampleHooks& hooks) {
      // Each eye's region has its axis towards that eye (seed 000 Figure 1).
      const auto roi = DoubleConeRoi::forCamera(p_.roi, caster_->volume(), camera);
      hooks.classify = dual_->hooks(roi, true, renderer.settings()).classify;
      hooks.mayRaiseOpacity = true;
    });
    note = strf("dual: %s is the focus modality, ROI %s %g,%g,%g (r0 %g a0 %g), %s",
                p_.focusIsFirst ? "the first volume" : secondName_.c_str(),
                roiFollows ? "following the cursor from" : "fixed at", p_.roi.centre.x,
                p_.roi.centre.y, p_.roi.centre.z, p_.roi.r0, p_.roi.a0,
                pair_->grid() == PairGrid::kSame ? "one grid" : "resampled grid");
    return {};
  }
  auto r = vg_->render(centreCamera, renderer.settings());
  if (!r) return std::unexpected(r.error());
  factors_ = r->roiFactors;
  if (factors_.empty()) factors_.assign(vg_->bins().count, 1.0f);  // the ROI is not in view
  renderer.setImageTechnique([this, &renderer](const Camera& camera, const Image& plain) {
    auto v = vg_->render(camera, renderer.settings(), plain, &factors_);
    if (!v) return Result<Image>(std::unexpected(v.error()));
    return Result<Image>(std::move(v->image));
  });
  note =
      "visibility: the opacity modulation is computed once for the sequence from the "
      "centre view at 0 deg and shared by every eye and frame (the context stays the same "
      "between the eyes and over the motion): " +
      r->summary(p_.visibility.visibility);
  return {};
}

}  // namespace dc::viewer
