#include "study/run/technique_options.h"

#include <algorithm>
#include <chrono>
#include <optional>

#include "study/run/option_checks.h"
#include "viewer/two_volume_technique.h"
#include "volume/base/format.h"
#include "volume/raycaster.h"
#include "volume/two_stage.h"
#include "volume/volume_io.h"
#include "volume/volume_pair.h"

namespace dc::study::cli {
using namespace dc::volume;

void addTechniqueOptions(CLI::App* sub, TechniqueOptions& o) {
  sub->add_option("--technique", o.technique,
                  "volume technique: " + nameList(kTechniqueNames, "|") + " (seeds 000, 001, 003)")
      ->capture_default_str();
  sub->add_option("--roi", o.roi, "region centre X,Y,Z in the volume's unit cube")
      ->delimiter(',')
      ->expected(3)
      ->check(realIn(-1e6, 1e6));
  sub->add_option("--r0", o.r0, "region radius, fraction of the largest edge")
      ->check(realIn(0, 1e6))
      ->capture_default_str();
  sub->add_option("--a0", o.a0, "region axial half-length, fraction of the largest edge")
      ->check(realIn(0, 1e6))
      ->capture_default_str();
  sub->add_option("--l", o.l, "lowest weight w' (outside the region)")
      ->check(realIn(0, 1))
      ->capture_default_str();
  sub->add_option("--h", o.h, "highest weight w' (at the region's centre)")
      ->check(realIn(0, 1))
      ->capture_default_str();
  sub->add_option("--context-threshold", o.contextThreshold,
                  "s_t: weighted context opacities below it are dropped")
      ->check(realIn(0, 1))
      ->capture_default_str();
  sub->add_option("--partial-storage", o.partialStorage,
                  "two-stage rendering with partial storage factor n (0: one pass)")
      ->check(integerIn(0, 1000000))
      ->capture_default_str();
  sub->add_option("--second,--functional", o.second,
                  "dual: the second modality; visibility: the functional volume (co-registered; "
                  "phantom:tumour for a synthetic PET tumour on SOURCE's grid)");
  sub->add_option("--focus-tf", o.focusTf,
                  "region: the focus transfer function (auto: --tf "
                  "with opacities raised)")
      ->capture_default_str();
  sub->add_option("--second-tf", o.secondTf,
                  "dual, visibility: the second volume's transfer function (auto: a hot ramp)")
      ->capture_default_str();
  sub->add_flag("--swap", o.swap, "dual: the first volume is the focus modality");
  addProbeOptions(sub, o.probe);
}

Result<TechniqueParams> techniqueParams(const TechniqueOptions& o) {
  TechniqueParams p;
  const auto t = parseTechnique(o.technique);
  if (!t)
    return badUsage("--technique must be " + nameList(kTechniqueNames, ", ", " or ") + ", not \"" +
                    o.technique + "\"");
  p.technique = *t;
  if (o.roi.size() != 3) return badUsage("--roi needs three numbers X,Y,Z");
  p.roi.centre = {o.roi[0], o.roi[1], o.roi[2]};
  p.roi.r0 = o.r0;
  p.roi.a0 = o.a0;
  p.roi.l = o.l;
  p.roi.h = o.h;
  p.contextThreshold = o.contextThreshold;
  p.focusIsFirst = o.swap;
  p.partialStorage = std::max(1, o.partialStorage);
  if (p.technique != Technique::kProbe && o.probe.anyGiven())
    return badUsage("--probe-*, --p, --q, --rho and --beta are used only with --technique probe");
  if (p.technique == Technique::kProbe) {
    auto probe = probeParams(o.probe);
    if (!probe) return std::unexpected(probe.error());
    p.probe = *probe;
  }
  if (auto v = visibilityParams(o.visibility, p.technique, o.second, o.roi); !v)
    return std::unexpected(v.error());
  else
    p.visibility = *v;
  if (auto ok = checkTechnique(p); !ok) return std::unexpected(ok.error());
  if (p.technique == Technique::kVisibility) {
    if (o.swap || o.focusTf != "auto" || o.partialStorage != 0)
      return badUsage(
          "--swap, --focus-tf and --partial-storage are not used with --technique "
          "visibility");
    return p;
  }
  if (p.technique != Technique::kDual && !o.second.empty())
    return badUsage("--second is used only with --technique dual");
  if (p.technique == Technique::kDual && o.second.empty())
    return badUsage("--technique dual needs --second SOURCE (the second modality)");
  if (p.technique != Technique::kDual && (o.swap || o.secondTf != "auto"))
    return badUsage("--swap and --second-tf are used only with --technique dual");
  if (p.technique != Technique::kRegion && o.focusTf != "auto")
    return badUsage("--focus-tf is used only with --technique region");
  return p;
}

Result<TechniqueParams> sceneTechnique(const TechniqueOptions& o, bool followsCursor,
                                       bool twoVolumes) {
  auto p = techniqueParams(o);
  if (!p) return p;
  if (twoVolumes && p->technique == Technique::kDual && o.partialStorage != 0 && !followsCursor)
    return badUsage("--partial-storage: the dual scene renders its fixed --roi in one pass");
  if (twoVolumes && (p->technique == Technique::kDual || p->technique == Technique::kVisibility))
    return p;
  if (p->technique == Technique::kDual || p->technique == Technique::kVisibility)
    return badUsage("--technique " + std::string(toString(p->technique)) +
                    " renders mono views only (depthcue render without --stereo)");
  if (o.partialStorage != 0 && !followsCursor)
    return badUsage("--partial-storage: stereo scenes render the region in one pass");
  if (o.focusTf != "auto")
    return badUsage("--focus-tf: stereo scenes raise --tf's opacities for the focus");
  return p;
}

namespace {
Result<TechniqueImage> renderProbe(const ProbeParams& p, const Volume& volume,
                                   const RenderView& view, int threads) {
  RenderSettings s = view.settings;
  if (s.mode != CompositeMode::kDvr)
    return badUsage("--technique probe renders with --mode dvr only");
  s.shading = true;  // the focus and context styles are shaded (seed 001 eq. 5, 14)
  const RayCaster caster(volume, view.tf, threads);
  const FocalProbe probe(volume, p);
  RenderStats st;
  auto im = caster.render(view.camera, s, probe.hooks(view.camera, s), &st);
  if (!im) return std::unexpected(im.error());
  const glm::ivec4 f = probe.screenFootprint(view.camera);
  return TechniqueImage{
      std::move(*im),
      strf("probe p %g q %g rho %g beta %g in %.1f ms (%lld samples), footprint %dx%d px", p.p, p.q,
           p.rho, p.beta, st.milliseconds, static_cast<long long>(st.samples), f.z - f.x,
           f.w - f.y)};
}
}  // namespace

TransferFunction hotRamp(const Volume& v) {
  return viewer::secondVolumeRamp(v);
}

Result<TechniqueImage> renderTechnique(const TechniqueOptions& o, const TechniqueParams& p,
                                       const Volume& first, const std::string& source,
                                       const RenderView& view, int threads) {
  if (p.technique == Technique::kProbe) return renderProbe(p.probe, first, view, threads);
  if (p.technique == Technique::kVisibility) {
    auto v = renderVisibility(p.visibility, o.second, o.secondTf, first, source, view, threads);
    if (!v) return std::unexpected(v.error());
    return TechniqueImage{std::move(v->image), std::move(v->summary)};
  }
  std::optional<Volume> second;
  std::optional<VolumePair> pair;
  std::optional<FocusContext> fc;
  if (p.technique == Technique::kRegion) {
    TransferFunction focus = raisedOpacity(view.tf);
    if (o.focusTf != "auto") {
      auto tf = chooseTransferFunction(o.focusTf, source, first);
      if (!tf) return std::unexpected(tf.error());
      focus = std::move(*tf);
    }
    fc.emplace(first, view.tf, focus, p.contextThreshold);
  } else {
    auto v = openVolume(o.second);
    if (!v) return std::unexpected(v.error());
    if (auto ok = requireFiniteVoxel(*v, o.second); !ok) return std::unexpected(ok.error());
    second.emplace(std::move(*v));
    auto made = VolumePair::make(first, *second, source, o.second);
    if (!made) return std::unexpected(made.error());
    pair.emplace(*made);
    TransferFunction secondTf = hotRamp(*second);
    if (o.secondTf != "auto") {
      auto tf = chooseTransferFunction(o.secondTf, o.second, *second);
      if (!tf) return std::unexpected(tf.error());
      secondTf = std::move(*tf);
    }
    // The context modality is the first volume unless --swap.
    const TransferFunction& context = p.focusIsFirst ? secondTf : view.tf;
    const TransferFunction& focus = p.focusIsFirst ? view.tf : secondTf;
    fc.emplace(*pair, context, focus, p.contextThreshold, p.focusIsFirst);
  }
  RenderSettings s = view.settings;
  if (s.mode != CompositeMode::kDvr)
    return badUsage("--technique region and dual render with --mode dvr only");
  const RayCaster caster(first, view.tf, threads);
  const auto roi = DoubleConeRoi::forCamera(p.roi, first, view.camera);
  const std::string what =
      strf("%s r0 %g a0 %g [l, h] = [%g, %g]%s", std::string(toString(p.technique)).c_str(),
           p.roi.r0, p.roi.a0, p.roi.l, p.roi.h,
           pair ? (pair->grid() == PairGrid::kSame ? ", one grid" : ", resampled grid") : "");
  if (o.partialStorage == 0) {
    RenderStats st;
    SampleHooks h = fc->hooks(roi, true, s);
    auto im = caster.render(view.camera, s, h, &st);
    if (!im) return std::unexpected(im.error());
    return TechniqueImage{std::move(*im),
                          strf("%s in %.1f ms (%lld samples)", what.c_str(), st.milliseconds,
                               static_cast<long long>(st.samples))};
  }
  const TwoStageRenderer r(caster, *fc, s);
  RenderStats bst;
  auto base = r.base(view.camera, p.partialStorage, static_cast<float>(p.roi.l), &bst);
  if (!base) return std::unexpected(base.error());
  SupplementalStats st;
  auto im = r.supplemental(*base, view.camera, roi, &st);
  if (!im) return std::unexpected(im.error());
  return TechniqueImage{
      std::move(*im),
      strf("%s, two-stage n %d: base %.1f ms (%.1f MiB), update %.1f ms (%.2f%% of the samples)",
           what.c_str(), p.partialStorage, bst.milliseconds, base->bytes() / 1048576.0,
           st.milliseconds, 100.0 * st.samples / std::max<std::int64_t>(1, st.totalSamples))};
}

}  // namespace dc::study::cli
