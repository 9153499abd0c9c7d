#include "volume/visibility_guided.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>

#include "volume/base/format.h"
#include "volume/pixel_window.h"
#include "volume/tf_table.h"

namespace dc::volume {
namespace {

bool finite3(const glm::dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

double minSpacing(const Volume& v) {
  const glm::dvec3 s = v.spacing();
  return std::min({s.x, s.y, s.z});
}

}  // namespace

Result<void> checkVisibility(const VisibilityParams& p) {
  if (!(p.visibility >= 0.0 && p.visibility <= 1.0))
    return badUsage(strf("--visibility %g: must lie in [0, 1]", p.visibility));
  if (p.iterations < 0 || p.iterations > 10)
    return badUsage(strf("--iterations %d: must lie in [0, 10]", p.iterations));
  if (!(p.exponent >= 0.0 && p.exponent <= 100.0))
    return badUsage(strf("--exponent %g: must lie in [0, 100]", p.exponent));
  if (p.bins != 8 && p.bins != 16) return badUsage(strf("--bins %d: must be 8 or 16", p.bins));
  if (!(p.discardBelow >= 0.0 && p.discardBelow <= 1.0))
    return badUsage(strf("--discard-below %g: must lie in [0, 1]", p.discardBelow));
  if (p.geometric) {
    if (!finite3(p.centre) || glm::any(glm::lessThan(p.centre, glm::dvec3(-1.0))) ||
        glm::any(glm::greaterThan(p.centre, glm::dvec3(2.0))))
      return badUsage("--roi: the centre must lie in [-1, 2] on each axis of the unit cube");
    if (!finite3(p.radii) || !(p.radii.x > 0.0 && p.radii.y > 0.0 && p.radii.z > 0.0) ||
        glm::any(glm::greaterThan(p.radii, glm::dvec3(10.0))))
      return badUsage("--roi-radii: each radius must lie in (0, 10] (unit-cube fractions)");
  } else {
    const FunctionalWindow& g = p.window;
    if (!std::isfinite(g.lo) || !std::isfinite(g.hi) || !(g.lo <= g.hi))
      return badUsage(strf("--window %g,%g: needs finite LO <= HI", g.lo, g.hi));
    if (!(g.ramp >= 0.0) || !std::isfinite(g.ramp))
      return badUsage(strf("--window: the ramp %g must be a finite number >= 0", g.ramp));
  }
  return {};
}

std::string VisibilityResult::summary(double requested) const {
  if (roiRays == 0)
    return strf("the ROI is not in view (%lld footprint pixels, no ray meets it)",
                static_cast<long long>(footprintPixels));
  std::string s = strf("ROI %lld rays, visibility %.3f plain", static_cast<long long>(roiRays),
                       iterations[0].visibility);
  for (std::size_t i = 1; i < iterations.size(); ++i)
    s += strf(", %.3f after %zu (context kept %.2f)", iterations[i].visibility, i,
              iterations[i].contextKept);
  s += reached
           ? strf("; requested %.3f reached", requested)
           : strf("; requested %.3f not reached after %d iterations", requested, iterationsRun());
  for (const RoiPart& part : parts)
    if (part.discarded)
      s += strf("; part %d (%lld voxels, %lld rays) discarded: visibility %.3f", part.label,
                static_cast<long long>(part.voxels), static_cast<long long>(part.rays),
                part.visibility);
  s += strf("; final visibility %.3f", finalVisibility);
  return s;
}

// Per footprint pixel ("slot"): the first ROI sample, its part, the visibility and histogram.
struct VisibilityGuided::Rays {
  int width = 0;
  std::vector<int> slotOf;  // pixel → slot, −1 outside the footprint
  std::vector<int> kRoi, label;
  std::vector<float> plainT, t;
  std::vector<float> hist;       // slots × bins
  std::vector<float> rayFactor;  // slots × bins (per-ray scope)
  std::vector<float> roiFactor;  // bins (ROI-wide scope)
  int bins = 16;
  [[nodiscard]] int slot(int px, int py) const {
    return slotOf[static_cast<std::size_t>(py) * width + px];
  }
};

VisibilityGuided::VisibilityGuided(const RayCaster& caster, const VolumePair* pair,
                                   const TransferFunction& ftf, const VisibilityParams& p,
                                   RoiMask mask)
    : caster_(&caster),
      pair_(pair),
      functionalTf_(ftf),
      p_(p),
      mask_(std::move(mask)),
      bins_(HistogramBins::ofInterest(caster.transferFunction(), caster.volume(), p.bins)),
      voxelFromWorld_(glm::inverse(caster.volume().worldFromVoxel())) {}

Result<VisibilityGuided> VisibilityGuided::make(const RayCaster& caster, const VolumePair* pair,
                                                const TransferFunction& functionalTf,
                                                const VisibilityParams& p) {
  if (auto ok = checkVisibility(p); !ok) return std::unexpected(ok.error());
  if (p.geometric == (pair != nullptr))
    return badUsage(p.geometric ? "a geometric ROI (--roi-radii) takes no functional volume"
                                : "the ROI needs a functional volume (--functional SOURCE)");
  if (pair && &pair->first() != &caster.volume())
    return badUsage("the ray caster must march the pair's first volume");
  RoiMask mask = pair ? RoiMask::fromFunctional(*pair, p.window)
                      : RoiMask::fromEllipsoid(caster.volume(), p.centre, p.radii);
  if (mask.empty()) {
    if (!pair) return badUsage("--roi-radii: the ellipsoid holds no voxel of the volume");
    const auto r = pair->second().valueRange();
    return badUsage(
        strf("--window %g,%g: selects no voxel of the functional volume (its values "
             "span %g..%g)",
             p.window.lo, p.window.hi, r[0], r[1]));
  }
  return VisibilityGuided(caster, pair, functionalTf, p, std::move(mask));
}

float VisibilityGuided::membership(const glm::vec3& voxel, const glm::vec3& world) const {
  if (p_.geometric) {
    const glm::dvec3 q =
        (caster_->volume().unitFromVoxel(glm::dvec3(voxel)) - p_.centre) / p_.radii;
    return glm::dot(q, q) <= 1.0 ? 1.0f : 0.0f;
  }
  return p_.window.weight(pair_->secondValue(voxel, world));
}

SampleHooks VisibilityGuided::footprintHooks(Rays& rays) const {
  SampleHooks h;
  h.samples = [this, &rays](const RaySamples& r) -> std::pair<int, int> {
    const int s = rays.slot(r.px, r.py);
    if (s < 0) return {0, 0};
    for (int k = 0; k < r.count; ++k) {
      const glm::vec3 world = r.world(k);
      const glm::vec3 voxel(voxelFromWorld_ * glm::vec4(world, 1.0f));
      if (!mask_.blockMayHold(voxel) || membership(voxel, world) < kRoiMembership) continue;
      rays.kRoi[s] = k;
      rays.label[s] = mask_.labelNear(voxel);
      return {0, k};  // only the samples in front of the ROI (§IV: T_pet of eq. 3)
    }
    return {0, 0};
  };
  // §IV eq. 4: VH[x] += T·α for the samples in front of the first ROI sample.
  h.classify = [this, &rays](const SampleContext& c, glm::vec4& rgba) {
    const int s = rays.slot(c.px, c.py);
    rays.hist[static_cast<std::size_t>(s) * rays.bins + bins_.binOf(c.value)] +=
        c.transmittance * rgba.a;
  };
  h.endRay = [&rays](int px, int py, int, const glm::vec4& result) {
    const int s = rays.slot(px, py);
    if (s >= 0 && rays.kRoi[s] >= 0) rays.plainT[s] = 1.0f - result.a;
  };
  return h;
}

SampleHooks VisibilityGuided::iterationHooks(Rays& rays, const RenderSettings& s) const {
  const double dt = s.sampleStep * minSpacing(caster_->volume());
  const auto ratio = static_cast<float>(dt / caster_->transferFunction().referenceSpacing());
  SampleHooks h;
  // The functional samples are coloured where the anatomy may be clear: no skipping then.
  h.mayRaiseOpacity = pair_ != nullptr;
  h.samples = [&rays](const RaySamples& r) -> std::pair<int, int> {
    const int slot = rays.slot(r.px, r.py);
    if (slot < 0 || rays.kRoi[slot] < 0) return {0, 0};
    return {0, r.count};
  };
  std::shared_ptr<TfTable> table;
  if (pair_) {
    const auto range = pair_->second().valueRange();
    table = std::make_shared<TfTable>(functionalTf_, ValueScaling{}, range[0],
                                      range[1] > range[0] ? range[1] : range[0] + 1.0,
                                      dt / functionalTf_.referenceSpacing());
  }
  h.classify = [this, &rays, ratio, table](const SampleContext& c, glm::vec4& rgba) {
    const int slot = rays.slot(c.px, c.py);
    if (c.index < rays.kRoi[slot]) {
      const int b = bins_.binOf(c.value);
      const std::size_t at = static_cast<std::size_t>(slot) * rays.bins + b;
      const float f = p_.scope == HistogramScope::kRoi ? rays.roiFactor[b] : rays.rayFactor[at];
      rgba = modulateOpacity(rgba, f, ratio * c.stepFraction);  // seed 003 eq. 5
      rays.hist[at] += c.transmittance * rgba.a;
      return;
    }
    if (rays.t[slot] < 0.0f) rays.t[slot] = c.transmittance;  // T(k_roi), eq. 3
    if (!table || !mask_.blockMayHold(c.voxel)) return;
    const float v = pair_->secondValue(c.voxel, c.world);
    const float m = p_.window.weight(v);
    if (!(m > 0.0f)) return;
    glm::vec4 f = table->corrected(table->indexOfStored(v));
    if (c.stepFraction != 1.0f && f.a > 0.0f) {
      const float a = -std::expm1(c.stepFraction * std::log1p(-std::min(f.a, 0.999999f)));
      f *= a / f.a;
    }
    rgba = rgba * (1.0f - m) + f * m;
  };
  h.endRay = [&rays](int px, int py, int, const glm::vec4& result) {
    const int slot = rays.slot(px, py);
    if (slot >= 0 && rays.kRoi[slot] >= 0 && rays.t[slot] < 0.0f) rays.t[slot] = 1.0f - result.a;
  };
  return h;
}

Result<VisibilityResult> VisibilityGuided::render(const Camera& camera,
                                                  const RenderSettings& s) const {
  auto plain = caster_->render(camera, s);
  if (!plain) return std::unexpected(plain.error());
  return render(camera, s, *plain);
}

Result<VisibilityResult> VisibilityGuided::render(const Camera& camera, const RenderSettings& s,
                                                  const Image& plain,
                                                  const std::vector<float>* fixedFactors) const {
  if (s.mode != CompositeMode::kDvr)
    return badUsage("--technique visibility renders with --mode dvr only");
  if (fixedFactors &&
      (p_.scope != HistogramScope::kRoi || static_cast<int>(fixedFactors->size()) != bins_.count))
    return badUsage(
        strf("fixed visibility factors need the ROI-wide histogram and %d bins", bins_.count));
  if (plain.width != camera.width || plain.height != camera.height || plain.channels != 4)
    return badUsage("the plain image does not match the camera");
  const Volume& vol = caster_->volume();
  VisibilityResult res;
  res.bins = bins_;
  Rays rays;
  rays.bins = bins_.count;
  const auto fp = mask_.footprint(vol, camera);
  // Only the footprint's bounding window is cast again (the same rays through the same pixel
  // centres): the plain image stands for every other pixel.
  glm::ivec2 lo(camera.width, camera.height), hi(0, 0);
  for (int y = 0; y < camera.height; ++y)
    for (int x = 0; x < camera.width; ++x)
      if (fp[static_cast<std::size_t>(y) * camera.width + x]) {
        lo = glm::min(lo, glm::ivec2(x, y));
        hi = glm::max(hi, glm::ivec2(x + 1, y + 1));
      }
  if (hi.x <= lo.x) lo = hi = glm::ivec2(0);
  const glm::ivec2 size = glm::max(hi - lo, glm::ivec2(1));
  const Camera window = cropCamera(camera, lo, size);
  rays.width = size.x;
  rays.slotOf.assign(static_cast<std::size_t>(size.x) * size.y, -1);
  int slots = 0;
  for (int y = lo.y; y < hi.y; ++y)
    for (int x = lo.x; x < hi.x; ++x)
      if (fp[static_cast<std::size_t>(y) * camera.width + x])
        rays.slotOf[static_cast<std::size_t>(y - lo.y) * size.x + (x - lo.x)] = slots++;
  res.footprintPixels = slots;
  rays.kRoi.assign(slots, -1);
  rays.label.assign(slots, 0);
  rays.plainT.assign(slots, 1.0f);
  rays.hist.assign(static_cast<std::size_t>(slots) * rays.bins, 0.0f);
  rays.rayFactor.assign(p_.scope == HistogramScope::kRay ? rays.hist.size() : 0, 1.0f);
  rays.roiFactor.assign(rays.bins, 1.0f);

  RenderStats st;
  if (slots > 0) {
    if (auto im = caster_->render(window, s, footprintHooks(rays), &st); !im)
      return std::unexpected(im.error());
  }
  std::vector<int> roi;  // the slots whose ray meets the ROI
  for (int i = 0; i < slots; ++i)
    if (rays.kRoi[i] >= 0) roi.push_back(i);
  res.roiRays = static_cast<std::int64_t>(roi.size());
  rays.t = rays.plainT;
  const auto meanT = [&] {
    double sum = 0;
    for (int i : roi) sum += rays.t[i];
    return roi.empty() ? 0.0 : sum / static_cast<double>(roi.size());
  };
  const auto contextKept = [&] {
    double sum = 0;
    int n = 0;
    for (int i : roi) {
      if (!(rays.plainT[i] < 1.0f - 1e-6f)) continue;  // nothing in front of the ROI
      sum += (1.0 - rays.t[i]) / (1.0 - rays.plainT[i]);
      ++n;
    }
    return n > 0 ? sum / n : 1.0;
  };
  res.iterations.push_back({meanT(), 1.0, st.milliseconds, st.cpuMilliseconds, st.samples});
  const std::size_t pixels = static_cast<std::size_t>(camera.width) * camera.height;
  if (roi.empty()) {
    res.image = plain;
    res.visibilityMap.assign(pixels, -1.0f);
    return res;
  }

  std::optional<Image> current;
  const auto pass = [&]() -> Result<void> {
    std::fill(rays.t.begin(), rays.t.end(), -1.0f);
    std::fill(rays.hist.begin(), rays.hist.end(), 0.0f);
    RenderStats ps;
    auto im = caster_->render(window, s, iterationHooks(rays, s), &ps);
    if (!im) return std::unexpected(im.error());
    current = std::move(*im);
    res.iterations.push_back(
        {meanT(), contextKept(), ps.milliseconds, ps.cpuMilliseconds, ps.samples});
    return {};
  };
  double v = res.iterations[0].visibility;
  if (fixedFactors) {
    rays.roiFactor = *fixedFactors;
    if (auto ok = pass(); !ok) return std::unexpected(ok.error());
    v = res.iterations.back().visibility;
    res.reached = v >= p_.visibility;
  }
  for (int j = 0; !fixedFactors; ++j) {
    res.reached = v >= p_.visibility;
    if (res.reached || j == p_.iterations) break;
    // eq. 5 with the histogram of the last pass, normalised to sum 1 (each bin's share of the
    // occlusion in front of the ROI) over the ROI's rays or per ray, and multiplied into the
    // factors of earlier iterations (§IV-C). All bins zero: nothing occludes, nothing changes.
    std::vector<double> roiVh(rays.bins, 0.0);
    double total = 0;
    for (int i : roi)
      for (int b = 0; b < rays.bins; ++b) {
        roiVh[b] += rays.hist[static_cast<std::size_t>(i) * rays.bins + b];
        total += rays.hist[static_cast<std::size_t>(i) * rays.bins + b];
      }
    res.histogram.assign(rays.bins, 0.0f);
    for (int b = 0; b < rays.bins; ++b) {
      roiVh[b] = total > 0.0 ? roiVh[b] / total : 0.0;
      res.histogram[b] = static_cast<float>(roiVh[b]);
      rays.roiFactor[b] *= modulationFactor(roiVh[b], p_.exponent);
    }
    if (p_.scope == HistogramScope::kRay)
      for (int i : roi) {
        float* hist = &rays.hist[static_cast<std::size_t>(i) * rays.bins];
        double sum = 0;
        for (int b = 0; b < rays.bins; ++b) sum += hist[b];
        if (!(sum > 0.0)) continue;
        for (int b = 0; b < rays.bins; ++b)
          rays.rayFactor[static_cast<std::size_t>(i) * rays.bins + b] *=
              modulationFactor(hist[b] / sum, p_.exponent);
      }
    if (auto ok = pass(); !ok) return std::unexpected(ok.error());
    v = res.iterations.back().visibility;
  }
  // Visible already without modulation: one pass still colours the functional samples (not an
  // iteration: the factors are all 1).
  if (!current && pair_) {
    if (auto ok = pass(); !ok) return std::unexpected(ok.error());
    res.iterations.pop_back();
  }

  // The parts' final visibility; those below the threshold are discarded (plain pixels).
  res.parts.resize(mask_.parts());
  std::vector<double> sumT(mask_.parts() + 1, 0.0);
  std::vector<std::int64_t> count(mask_.parts() + 1, 0);
  for (int i : roi) {
    sumT[rays.label[i]] += rays.t[i];
    ++count[rays.label[i]];
  }
  for (int l = 1; l <= mask_.parts(); ++l) {
    RoiPart& part = res.parts[l - 1];
    part.label = l;
    part.voxels = mask_.partVoxels(l);
    part.rays = count[l];
    part.visibility = count[l] > 0 ? sumT[l] / static_cast<double>(count[l]) : 0.0;
    part.discarded = count[l] > 0 && part.visibility < p_.discardBelow;
  }
  res.image = plain;
  res.roiFactors = rays.roiFactor;
  res.visibilityMap.assign(pixels, -1.0f);
  double kept = 0;
  std::int64_t keptRays = 0;
  for (std::size_t w = 0; w < rays.slotOf.size(); ++w) {
    const int i = rays.slotOf[w];
    if (i < 0 || rays.kRoi[i] < 0) continue;
    const std::size_t px =
        static_cast<std::size_t>(lo.y + static_cast<int>(w) / size.x) * camera.width + lo.x +
        static_cast<int>(w) % size.x;
    res.visibilityMap[px] = rays.t[i];
    const int l = rays.label[i];
    if (l > 0 && res.parts[l - 1].discarded) continue;
    kept += rays.t[i];
    ++keptRays;
    if (!current) continue;
    for (int c = 0; c < 4; ++c) res.image.pixels[px * 4 + c] = current->pixels[w * 4 + c];
  }
  res.finalVisibility = keptRays > 0 ? kept / static_cast<double>(keptRays) : 0.0;
  return res;
}

}  // namespace dc::volume
