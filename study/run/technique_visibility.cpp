#include "study/run/technique_visibility.h"

#include "study/run/option_checks.h"
#include "study/run/technique_options.h"
#include "volume/base/format.h"
#include "volume/raycaster.h"
#include "volume/tumour_phantom.h"
#include "volume/visibility_guided.h"
#include "volume/volume_io.h"
#include "volume/volume_pair.h"

namespace dc::study::cli {
using namespace dc::volume;

namespace {
constexpr const char* kTumourSource = "phantom:tumour";
}  // namespace

// `depthcue view` has its own --window (the X-ray display window; visibility's with
// --technique visibility).
void addVisibilityOptions(CLI::App* sub, VisibilityOptions& o, bool withWindow) {
  if (withWindow)
    sub->add_option("--window", o.window,
                    "visibility: the ROI where the functional value lies in LO..HI (box), or "
                    "falls off over RAMP beyond it (trapezoid): LO,HI[,RAMP]")
        ->delimiter(',')
        ->expected(2, 3)
        ->check(realIn(-1e30, 1e30));
  sub->add_option("--roi-radii", o.roiRadii,
                  "visibility: a geometric ellipsoid ROI at --roi instead, radii RX,RY,RZ in the "
                  "unit cube")
      ->delimiter(',')
      ->expected(3)
      ->check(realIn(0, 10, Ends::kOpenLow));
  sub->add_option("--visibility", o.visibility,
                  "visibility: the requested mean ROI visibility, 0..1 (default 0.8)")
      ->check(realIn(0, 1));
  sub->add_option("--iterations", o.iterations,
                  "visibility: at most this many opacity modulations, 0..10 (default 3)")
      ->check(integerIn(0, 10));
  sub->add_option("--exponent", o.exponent, "visibility: e of A' = A(1 - VH)^e, 0..100 (default 1)")
      ->check(realIn(0, 100));
  sub->add_option("--bins", o.bins, "visibility: histogram bins, 8 or 16 (default 16)")
      ->check(integerIn(8, 16));
  sub->add_option("--histogram", o.histogram,
                  "visibility: " + nameList(kHistogramScopeNames, "|") +
                      ", one histogram for the ROI or one per ray (default roi)");
  sub->add_option("--discard-below", o.discardBelow,
                  "visibility: ROI parts whose final visibility stays below this are discarded "
                  "(default 0.05)")
      ->check(realIn(0, 1));
}

Result<VisibilityParams> visibilityParams(const VisibilityOptions& o, Technique technique,
                                          const std::string& functional,
                                          const std::vector<double>& roiCentre) {
  VisibilityParams p;
  const bool any = !o.window.empty() || !o.roiRadii.empty() || o.visibility || o.exponent ||
                   o.discardBelow || o.iterations || o.bins || o.histogram;
  if (technique != Technique::kVisibility) {
    if (any)
      return badUsage(
          "--window, --roi-radii, --visibility, --iterations, --exponent, --bins, "
          "--histogram and --discard-below are used only with --technique visibility");
    return p;
  }
  if (!o.roiRadii.empty()) {
    if (!functional.empty() || !o.window.empty())
      return badUsage("--roi-radii (a geometric ROI) takes no --functional or --window");
    p.geometric = true;
    p.radii = {o.roiRadii[0], o.roiRadii[1], o.roiRadii[2]};
    if (roiCentre.size() == 3) p.centre = {roiCentre[0], roiCentre[1], roiCentre[2]};
  } else {
    if (functional.empty())
      return badUsage(
          "--technique visibility needs --functional SOURCE with --window LO,HI[,RAMP] "
          "(or a geometric ROI: --roi-radii RX,RY,RZ)");
    if (o.window.size() < 2)
      return badUsage("--technique visibility with --functional needs --window LO,HI[,RAMP]");
    p.window = {o.window[0], o.window[1], o.window.size() > 2 ? o.window[2] : 0.0};
  }
  if (o.visibility) p.visibility = *o.visibility;
  if (o.iterations) p.iterations = *o.iterations;
  if (o.exponent) p.exponent = *o.exponent;
  if (o.bins) p.bins = *o.bins;
  if (o.discardBelow) p.discardBelow = *o.discardBelow;
  if (o.histogram) {
    const auto scope = parseName(kHistogramScopeNames, *o.histogram);
    if (!scope)
      return badUsage("--histogram must be " + nameList(kHistogramScopeNames, " or ") + ", not \"" +
                      *o.histogram + "\"");
    p.scope = *scope;
  }
  if (auto ok = checkVisibility(p); !ok) return std::unexpected(ok.error());
  return p;
}

Result<VisibilityImage> renderVisibility(const VisibilityParams& p, const std::string& functional,
                                         const std::string& functionalTf, const Volume& first,
                                         const std::string& source, const RenderView& view,
                                         int threads) {
  if (view.settings.mode != CompositeMode::kDvr)
    return badUsage("--technique visibility renders with --mode dvr only");
  std::optional<Volume> second;
  std::optional<VolumePair> pair;
  TransferFunction secondTf;
  if (!p.geometric) {
    auto v = functional == kTumourSource ? makeTumourPet(first) : openVolume(functional);
    if (!v) return std::unexpected(v.error());
    if (auto ok = requireFiniteVoxel(*v, functional); !ok) return std::unexpected(ok.error());
    second.emplace(std::move(*v));
    auto made = VolumePair::make(first, *second, source, functional);
    if (!made) return std::unexpected(made.error());
    pair.emplace(*made);
    secondTf = hotRamp(*second);
    if (functionalTf != "auto") {
      auto tf = chooseTransferFunction(functionalTf, functional, *second);
      if (!tf) return std::unexpected(tf.error());
      secondTf = std::move(*tf);
    }
  }
  const RayCaster caster(first, view.tf, threads);
  auto vg = VisibilityGuided::make(caster, pair ? &*pair : nullptr, secondTf, p);
  if (!vg) {
    Error e = vg.error();
    if (e.code == ErrorCode::kBadUsage && !p.geometric && e.message.starts_with("--window"))
      e.message += " (" + functional + ")";
    return std::unexpected(e);
  }
  RenderStats plainStats;
  auto plain = caster.render(view.camera, view.settings, {}, &plainStats);
  if (!plain) return std::unexpected(plain.error());
  auto r = vg->render(view.camera, view.settings, *plain);
  if (!r) return std::unexpected(r.error());
  double ms = plainStats.milliseconds;
  for (const auto& it : r->iterations) ms += it.milliseconds;
  const std::string roi =
      p.geometric
          ? strf("ellipsoid ROI radii %g,%g,%g", p.radii.x, p.radii.y, p.radii.z)
          : strf("ROI %s in [%g, %g]%s: %d part%s, %lld voxels", functional.c_str(), p.window.lo,
                 p.window.hi, p.window.ramp > 0.0 ? strf(" ramp %g", p.window.ramp).c_str() : "",
                 vg->mask().parts(), vg->mask().parts() == 1 ? "" : "s",
                 static_cast<long long>(vg->mask().voxelCount()));
  return VisibilityImage{
      std::move(r->image),
      strf("visibility (%s, %s histogram, e %g, %d bins over %g..%g): %s; %.1f ms (plain %.1f "
           "ms)%s",
           roi.c_str(), std::string(toName(kHistogramScopeNames, p.scope)).c_str(), p.exponent,
           p.bins, r->bins.lo, r->bins.hi, r->summary(p.visibility).c_str(), ms,
           plainStats.milliseconds,
           pair ? (pair->grid() == PairGrid::kSame ? ", one grid" : ", resampled grid") : "")};
}

}  // namespace dc::study::cli
