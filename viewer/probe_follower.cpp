#include "viewer/probe_follower.h"

#include <algorithm>
#include <chrono>
#include <optional>
#include <vector>

#include "viewer/window_render.h"
#include "volume/base/format.h"

namespace dc::viewer {
using namespace dc::volume;
namespace {

PixelRect toRect(const glm::ivec4& r) {
  const PixelRect p{r.x, r.y, r.z, r.w};
  return p.empty() ? PixelRect{} : p;
}

class ProbeFollower final : public FollowedRegion {
 public:
  ProbeFollower(const ProbeTechnique& t, int slots)
      : caster_(*t.caster),
        settings_(t.settings),
        proto_(std::in_place, *t.probe, t.probe->params()),
        last_(static_cast<std::size_t>(slots)) {}

  Result<Image> prepare(int slot, const Camera& camera) override {
    if (auto ok = checkSlot(slot); !ok) return std::unexpected(ok.error());
    last_[slot] = {};
    return caster_.render(camera, settings_);  // plain shaded DVR: the probe's context
  }

  PixelRect footprint(const Camera& camera, const glm::dvec3& centreWorld) const override {
    return toRect(probeAt(centreWorld).screenFootprint(camera));
  }

  Result<PixelRect> update(int slot, const Camera& camera, const glm::dvec3& centreWorld,
                           Image& out) override {
    if (auto ok = checkSlot(slot); !ok) return std::unexpected(ok.error());
    Last& l = last_[slot];
    if (l.centre == centreWorld && l.image.width == out.width && l.image.height == out.height) {
      copyWindow(l.image, l.rect, out);
      return l.rect;
    }
    const auto started = std::chrono::steady_clock::now();
    auto rect = draw(camera, centreWorld, 1, out);
    if (!rect) return rect;
    if (l.image.width != out.width || l.image.height != out.height)
      l.image = Image(out.width, out.height, out.channels);
    copyWindow(out, *rect, l.image);
    l.centre = centreWorld;
    l.rect = *rect;
    ++updates_;
    updateMs_ +=
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started)
            .count();
    return rect;
  }

  Result<PixelRect> updateCoarse(int slot, const Camera& camera, const glm::dvec3& centreWorld,
                                 int stride, Image& out) override {
    if (auto ok = checkSlot(slot); !ok) return std::unexpected(ok.error());
    return draw(camera, centreWorld, stride, out);
  }

  // The probe's clipping and styles, as the scene's eye renderer applies them.
  Result<FrontLayer> frontLayer(const Camera& camera, const glm::dvec3& centreWorld,
                                glm::ivec2 origin, glm::ivec2 size,
                                double depthLimit) const override {
    const FocalProbe probe = probeAt(centreWorld);
    const SampleHooks all = probe.hooks(camera, settings_);
    SampleHooks h;
    h.samples = all.samples;
    h.shade = all.shade;
    return castFrontLayer(caster_, settings_, h, camera, origin, size, depthLimit);
  }

  void reshape(const FocusShape& shape) override {
    ProbeParams p = proto_->params();
    if (p.size == shape.size && p.rotationDeg == shape.rotationDeg) return;
    p.size = shape.size;
    p.rotationDeg = shape.rotationDeg;
    const FocalProbe next(*proto_, p);  // made before the old one goes
    proto_.emplace(next, p);
    for (Last& l : last_) l = {};
  }

  std::size_t bytes() const override { return 0; }
  std::string describe() const override {
    return "the probe re-rendered over its screen footprint (the plain shaded frame elsewhere)";
  }

 private:
  struct Last {
    std::optional<glm::dvec3> centre;
    PixelRect rect;
    Image image;  // the camera's size, meaningful over rect only
  };

  Result<void> checkSlot(int slot) const {
    if (slot < 0 || slot >= static_cast<int>(last_.size()))
      return makeError(ErrorCode::kInternal, strf("probe slot %d of %zu", slot, last_.size()));
    return {};
  }
  // The probe with its centre at a world point (its size and rotation as last reshaped).
  FocalProbe probeAt(const glm::dvec3& centreWorld) const {
    const auto box = caster_.volume().worldBounds();
    ProbeParams p = proto_->params();
    p.centre = (centreWorld - box[0]) / glm::max(box[1] - box[0], glm::dvec3(1e-30));
    return FocalProbe(*proto_, p);
  }
  Result<PixelRect> draw(const Camera& camera, const glm::dvec3& centreWorld, int stride,
                         Image& out) const {
    const FocalProbe probe = probeAt(centreWorld);
    const PixelRect r = toRect(probe.screenFootprint(camera));
    auto rays =
        renderWindow(caster_, camera, r, stride, settings_, probe.hooks(camera, settings_), out);
    if (!rays) return std::unexpected(rays.error());
    return r;
  }

  const RayCaster& caster_;
  RenderSettings settings_;
  std::optional<FocalProbe> proto_;  // optional: FocalProbe holds a reference, so re-made in place
  std::vector<Last> last_;
};

}  // namespace

Result<std::unique_ptr<FollowedRegion>> makeProbeFollower(const ProbeTechnique& t, int slots,
                                                          std::string& note) {
  if (!t.caster || !t.probe || slots < 1)
    return makeError(ErrorCode::kInternal, "probe follower without a probe or slots");
  if (!t.settings.shading) return makeError(ErrorCode::kInternal, "the probe needs shading on");
  note =
      "[view] probe follows the cursor: each move re-renders its screen footprint over the "
      "precomputed plain shaded frames";
  return std::make_unique<ProbeFollower>(t, slots);
}

}  // namespace dc::viewer
