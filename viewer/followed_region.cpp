#include "viewer/followed_region.h"

#include <algorithm>
#include <chrono>
#include <optional>

#include "viewer/window_render.h"
#include "volume/base/format.h"
#include "volume/two_stage.h"

namespace dc::viewer {
using namespace dc::volume;
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// The rect of `from` copied into `to` (both the camera's size).
void copyRect(const Image& from, const PixelRect& r, Image& to) {
  const std::size_t c = from.channels, n = static_cast<std::size_t>(r.width()) * c;
  for (int y = r.y0; y < r.y1; ++y) {
    const std::size_t at = (static_cast<std::size_t>(y) * from.width + r.x0) * c;
    std::copy(&from.pixels[at], &from.pixels[at] + n, &to.pixels[at]);
  }
}

// One slot's last update: the point, its footprint and the image over it.
struct LastUpdate {
  std::optional<glm::dvec3> centre;
  PixelRect rect;
  Image image;  // the camera's size, meaningful over rect only
};

class RegionBase : public FollowedRegion {
 public:
  RegionBase(const RegionTechnique& t, int slots) : t_(t), last_(slots) {}

  PixelRect footprint(const Camera& camera, const glm::dvec3& centreWorld) const override {
    return roiAt(camera, centreWorld).footprint(camera);
  }

  Result<PixelRect> update(int slot, const Camera& camera, const glm::dvec3& centreWorld,
                           Image& out) override {
    if (slot < 0 || slot >= static_cast<int>(last_.size()))
      return makeError(ErrorCode::kInternal, strf("region slot %d of %zu", slot, last_.size()));
    LastUpdate& l = last_[slot];
    if (l.centre == centreWorld && l.image.width == out.width && l.image.height == out.height) {
      copyRect(l.image, l.rect, out);
      return l.rect;
    }
    const auto started = Clock::now();
    auto rect = redraw(slot, camera, roiAt(camera, centreWorld), out);
    if (!rect) return rect;
    if (l.image.width != out.width || l.image.height != out.height)
      l.image = Image(out.width, out.height, out.channels);
    copyRect(out, *rect, l.image);
    l.centre = centreWorld;
    l.rect = *rect;
    ++updates_;
    updateMs_ += msSince(started);
    return rect;
  }

  // One pass with the region over the footprint at reduced resolution (both techniques: the
  // two-stage base holds every ray, a coarse pass needs only a few).
  Result<PixelRect> updateCoarse(int, const Camera& camera, const glm::dvec3& centreWorld,
                                 int stride, Image& out) override {
    const DoubleConeRoi roi = roiAt(camera, centreWorld);
    const PixelRect r = roi.inert() ? PixelRect{} : roi.footprint(camera);
    const SampleHooks h = t_.technique->hooks(roi, true, t_.settings);
    auto rays = renderWindow(*t_.caster, camera, r, stride, t_.settings, h, out);
    if (!rays) return std::unexpected(rays.error());
    return r;
  }

  // The region's classification, as the scene's eye renderer applies it (viewer/volume_scene.cpp).
  Result<FrontLayer> frontLayer(const Camera& camera, const glm::dvec3& centreWorld,
                                glm::ivec2 origin, glm::ivec2 size,
                                double depthLimit) const override {
    SampleHooks h;
    h.classify = t_.technique->hooks(roiAt(camera, centreWorld), true, t_.settings).classify;
    h.mayRaiseOpacity = true;
    return castFrontLayer(*t_.caster, t_.settings, h, camera, origin, size, depthLimit);
  }

 protected:
  // The region at a world point, its axis towards this camera's eye.
  DoubleConeRoi roiAt(const Camera& camera, const glm::dvec3& centreWorld) const {
    const auto box = t_.volume->worldBounds();
    RoiParams p = t_.roi;
    p.centre = (centreWorld - box[0]) / glm::max(box[1] - box[0], glm::dvec3(1e-30));
    return DoubleConeRoi::forCamera(p, *t_.volume, camera);
  }
  virtual Result<PixelRect> redraw(int slot, const Camera& camera, const DoubleConeRoi& roi,
                                   Image& out) = 0;
  void forget(int slot) { last_.at(slot) = {}; }

  RegionTechnique t_;
  std::vector<LastUpdate> last_;
};

// Seed 000 §3 per slot: the base pass once, the supplemental pass over the footprint per move.
class TwoStageRegion final : public RegionBase {
 public:
  TwoStageRegion(const RegionTechnique& t, int slots, int n, double budgetMiB)
      : RegionBase(t, slots),
        renderer_(*t.caster, *t.technique, t.settings),
        n_(n),
        budgetMiB_(budgetMiB),
        bases_(slots) {}

  Result<Image> prepare(int slot, const Camera& camera) override {
    auto b = renderer_.base(camera, n_, static_cast<float>(t_.roi.l));
    if (!b) return std::unexpected(b.error());
    bases_.at(slot) = std::move(*b);
    forget(slot);
    return renderer_.baseImage(bases_[slot]);
  }
  std::size_t bytes() const override {
    std::size_t n = 0;
    for (const BaseComponents& b : bases_) n += b.bytes();
    return n;
  }
  std::string describe() const override {
    return strf(
        "two-stage updates over the region's screen footprint, partial storage n = %d, "
        "base components %.1f MiB for %zu eye frames (budget %.0f MiB)",
        n_, static_cast<double>(bytes()) / (1024.0 * 1024.0), bases_.size(), budgetMiB_);
  }

 private:
  Result<PixelRect> redraw(int slot, const Camera& camera, const DoubleConeRoi& roi,
                           Image& out) override {
    return renderer_.supplementalInto(bases_.at(slot), camera, roi, out);
  }

  TwoStageRenderer renderer_;
  int n_;
  double budgetMiB_;
  std::vector<BaseComponents> bases_;
};

// No storage: each move re-renders the footprint's rays in one pass with the region.
class SinglePassRegion final : public RegionBase {
 public:
  SinglePassRegion(const RegionTechnique& t, int slots, std::string why)
      : RegionBase(t, slots), why_(std::move(why)) {}

  Result<Image> prepare(int slot, const Camera& camera) override {
    forget(slot);
    const float l = static_cast<float>(t_.roi.l);
    const SampleHooks h =
        t_.technique->hooks(DoubleConeRoi({}, {0, 0, 1}, 0, 0, l, l), false, t_.settings);
    return t_.caster->render(camera, t_.settings, h);
  }
  std::size_t bytes() const override { return 0; }
  std::string describe() const override {
    return "single-pass updates over the region's screen footprint (" + why_ + ")";
  }

 private:
  Result<PixelRect> redraw(int, const Camera& camera, const DoubleConeRoi& roi,
                           Image& out) override {
    const PixelRect r = roi.inert() ? PixelRect{} : roi.footprint(camera);
    if (r.empty()) return r;
    const SampleHooks h = t_.technique->hooks(roi, true, t_.settings);
    auto im = t_.caster->render(cropCamera(camera, {r.x0, r.y0}, {r.width(), r.height()}),
                                t_.settings, h);
    if (!im) return std::unexpected(im.error());
    const std::size_t c = out.channels, n = static_cast<std::size_t>(r.width()) * c;
    for (int y = 0; y < r.height(); ++y)
      std::copy(&im->pixels[static_cast<std::size_t>(y) * n],
                &im->pixels[static_cast<std::size_t>(y) * n] + n,
                &out.pixels[(static_cast<std::size_t>(y + r.y0) * out.width + r.x0) * c]);
    return r;
  }

  std::string why_;
};

}  // namespace

Result<std::unique_ptr<FollowedRegion>> makeRegionFollower(const RegionTechnique& t, int slots,
                                                           const Camera& typical,
                                                           int partialStorage, double budgetMiB,
                                                           std::string& note) {
  if (!t.caster || !t.technique || !t.volume || slots < 1)
    return makeError(ErrorCode::kInternal, "region follower without a technique or slots");
  if (partialStorage < 0)
    return badUsage(strf("--partial-storage %d: must be at least 0", partialStorage));
  const TwoStageRenderer probe(*t.caster, *t.technique, t.settings);
  auto counts = probe.sampleCounts(typical);
  if (!counts) return std::unexpected(counts.error());
  // Base components of one slot at factor n: C_L, T_L and C_T per stored position, the
  // sample count and the offset per pixel.
  const auto slotMiB = [&](int n) {
    std::int64_t positions = 0;
    for (const std::int32_t c : *counts) positions += storedPositions(c, n);
    const double bytes =
        2.0 * static_cast<double>(positions) * sizeof(glm::vec4) +
        static_cast<double>(counts->size()) * (sizeof(std::int32_t) + sizeof(std::int64_t));
    return bytes / (1024.0 * 1024.0);
  };
  std::vector<int> candidates(std::begin(kRegionFactors), std::end(kRegionFactors));
  if (partialStorage > 0) candidates = {partialStorage};
  for (int n : candidates) {
    const double total = slots * slotMiB(n);
    if (total <= budgetMiB) {
      note = strf(
          "[view] region follows the cursor: two-stage, n = %d, %.1f MiB per eye frame "
          "x %d = %.0f MiB of base components (budget %.0f MiB)",
          n, slotMiB(n), slots, total, budgetMiB);
      return std::make_unique<TwoStageRegion>(t, slots, n, budgetMiB);
    }
  }
  const int n = candidates.back();
  const std::string why = strf(
      "base components at n = %d would take %.1f MiB per eye frame x %d = %.0f MiB, above "
      "the budget of %.0f MiB",
      n, slotMiB(n), slots, slots * slotMiB(n), budgetMiB);
  note = "[view] region follows the cursor: single-pass updates of its footprint (" + why + ")";
  return std::make_unique<SinglePassRegion>(t, slots, why);
}

}  // namespace dc::viewer
