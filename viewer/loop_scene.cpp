#include "viewer/loop_scene.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>

#include "viewer/packed_frames.h"
#include "volume/base/format.h"

namespace dc::viewer {
using namespace dc::volume;
using namespace dc::xray;
namespace {

using Clock = std::chrono::steady_clock;

std::size_t bytesOf(const Image& i) {
  return i.pixels.size() * sizeof(float);
}

class VolumeLoopScene final : public LoopScene {
 public:
  VolumeLoopScene(VolumeScene& s, std::FILE* log) : s_(s), log_(log) {}

  Result<void> prepare(GlPresenter& presenter) override {
    double ms = 0;
    // Packed as they are made: the float frames are never all held at once.
    frames_ = PackedFrames();
    auto frames = s_.precompute(&ms, [&](SceneFrame& f) { frames_.add(f); });
    if (!frames) return std::unexpected(frames.error());
    if (auto ok = upload(presenter); !ok) return ok;
    std::fprintf(log_,
                 "[view] mode %s, cue %s: %d frame(s) precomputed in %.0f ms, held as 8-bit: "
                 "%.1f MiB (%d distinct; as float %.1f MiB), quantisation <= %.4f%s\n",
                 std::string(toString(s_.params().mode)).c_str(),
                 std::string(toString(s_.params().cue)).c_str(), frames_.size(), ms,
                 frames_.bytes() / 1048576.0, frames_.distinct(), frames_.floatBytes() / 1048576.0,
                 frames_.maxError(),
                 frames_.clamped() > 0
                     ? strf("; %lld values outside [0, 1] clamped, as the display does",
                            static_cast<long long>(frames_.clamped()))
                           .c_str()
                     : "");
    if (!s_.regionNote().empty()) std::fprintf(log_, "%s\n", s_.regionNote().c_str());
    return {};
  }
  Result<void> upload(GlPresenter& presenter) override {
    bool composed = !frames_.empty();
    for (int i = 0; i < frames_.size(); ++i) composed = composed && frames_.composed(i);
    if (composed) {
      auto ok = presenter.cacheFrames(frames_.composedFrames());
      frames_.releaseExpanded();
      if (!ok) return ok;
    }
    return {};
  }
  // The ray caster's frames are precomputed: a turn makes them again.
  bool turn(double azimuthDeg, double elevationDeg) override {
    s_.turn(azimuthDeg, elevationDeg);
    return true;
  }
  bool canTurn() const override { return true; }
  // The frames stay 8-bit while shown: only the presented one is expanded.
  void suspend() override { frames_.releaseExpanded(); }
  std::size_t frameBytes() const override { return frames_.bytes(); }
  int frameAt(double tS) const override {
    const int n = frames_.size();
    return n > 1 ? viewer::frameAt(s_.params().motion, tS) % n : 0;
  }
  OutputMode mode() const override { return s_.params().mode; }
  OutputMode shownMode() const override { return s_.effectiveMode(); }
  Cue cue() const override { return s_.params().cue; }
  std::optional<double> eyeSeparationMm() const override { return s_.eyeSeparationMm(); }
  glm::ivec2 eyeSize() const override { return {s_.viewport().widthPx, s_.viewport().heightPx}; }
  void setMode(OutputMode m) override { s_.setMode(m); }
  Result<void> setCue(Cue c) override {
    s_.setCue(c);
    return {};
  }
  Result<void> pointAt(int frame, const EyePixel& hit, Cursor3D& c) override {
    auto rig = s_.rigAt(frames_.spinDeg(frame));
    if (!rig) return std::unexpected(rig.error());
    const bool centre = hit.bothEyes || !needsSecondEye(s_.params().cue);
    c.moveToPixel(*rig, centre ? Eye::kCentre : hit.eye, hit.pixel);
    return {};
  }
  Result<void> moveDepth(int frame, double mm, Cursor3D& c) override {
    auto rig = s_.rigAt(frames_.spinDeg(frame));
    if (!rig) return std::unexpected(rig.error());
    c.moveDepth(*rig, mm);
    return {};
  }
  Result<void> patches(int frame, const Cursor3D& c, std::vector<ImagePatch>& out) override {
    return s_.presentPatches(frames_.frame(frame), c, out);
  }
  Result<void> eyes(int frame, const Cursor3D& c, Image& l, Image& r) override {
    return s_.presentEyes(frames_.frame(frame), c, l, r);
  }
  MarkerReport marker(int, const glm::dvec3& w) const override {
    MarkerReport m;
    m.world = w;
    return m;
  }
  bool focusKey(Key key, KeyMods mods, const Cursor3D& c) override {
    if (!s_.hasFocus()) return false;
    FocusPlacement p = s_.placement();
    const auto box = s_.boundsWorld();
    const glm::dvec3 unit = (c.world() - box[0]) / glm::max(box[1] - box[0], glm::dvec3(1e-30));
    if (!applyFocusKey(key, mods, s_.focusHasShape(), unit, p)) return false;
    s_.setPlacement(p);
    logPlacement(key == Key::kF);
    return true;
  }
  bool focusScroll(double dy) override {
    if (!s_.hasFocus()) return false;
    FocusPlacement p = s_.placement();
    if (!applyFocusScroll(dy, s_.focusHasShape(), p)) return false;
    s_.setPlacement(p);
    logPlacement(false);
    return true;
  }
  Result<void> settle(double timeoutS) override {
    auto ok = s_.settle(timeoutS);
    if (!ok) return std::unexpected(ok.error());
    if (!*ok) std::fprintf(log_, "[view] live updates not exact after %.0f s\n", timeoutS);
    return {};
  }
  Result<void> awaitFocus(int frame, const Cursor3D& c, double timeoutS) override {
    auto ok = s_.awaitShown(frames_.frame(frame), c, timeoutS);
    if (!ok) return std::unexpected(ok.error());
    if (!*ok) std::fprintf(log_, "[view] no live update of the cursor after %.0f s\n", timeoutS);
    return {};
  }
  std::string focusHelp() const override {
    if (!s_.hasFocus()) return "";
    return s_.focusHasShape()
               ? "F: probe follows cursor / keys; J/L K/I U/O move, X/Y/Z turn (Shift back), "
                 "-/= or wheel size"
               : "F: region follows cursor / keys; J/L K/I U/O move";
  }

 private:
  void logPlacement(bool toggled) const {
    const FocusPlacement& p = s_.placement();
    const char* what = s_.focusHasShape() ? "probe" : "region";
    if (p.followsCursor) {
      std::fprintf(log_, "[view] %s follows the cursor\n", what);
    } else if (s_.focusHasShape()) {
      std::fprintf(log_,
                   "[view] probe %s at %.3f,%.3f,%.3f, size %.3f,%.3f,%.3f, rotation %g,%g,%g\n",
                   toggled ? "placed by keys" : "moved", p.centre.x, p.centre.y, p.centre.z,
                   p.shape.size.x, p.shape.size.y, p.shape.size.z, p.shape.rotationDeg.x,
                   p.shape.rotationDeg.y, p.shape.rotationDeg.z);
    } else {
      std::fprintf(log_, "[view] region %s at %.3f,%.3f,%.3f\n",
                   toggled ? "placed by keys" : "moved", p.centre.x, p.centre.y, p.centre.z);
    }
  }

  VolumeScene& s_;
  std::FILE* log_;
  PackedFrames frames_;
};

class XrayLoopScene final : public LoopScene {
 public:
  XrayLoopScene(std::unique_ptr<XrayScene> s, XraySceneMaker remake, std::FILE* log)
      : s_(std::move(s)), remake_(std::move(remake)), log_(log) {}

  Result<void> prepare(GlPresenter& presenter) override {
    const auto t0 = Clock::now();
    if (auto ok = upload(presenter); !ok) return ok;
    const XrayFrame& f = s_->frame(0);
    std::fprintf(log_,
                 "[view] X-ray, mode %s, cue %s: %d frame(s), gantry %.2f° / %.2f°, window "
                 "%.4g..%.4g, composed in %.0f ms\n",
                 std::string(toString(s_->effectiveMode())).c_str(),
                 std::string(toString(s_->params().cue)).c_str(), s_->frameCount(), f.thetaLeftDeg,
                 f.thetaRightDeg, s_->displayWindow().x, s_->displayWindow().y,
                 std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    return {};
  }
  Result<void> upload(GlPresenter& presenter) override {
    if (s_->effectiveMode() == OutputMode::kQuadBuffer) return {};
    auto composed = s_->composedFrames();
    if (!composed) return std::unexpected(composed.error());
    std::vector<const Image*> ptrs;
    for (const Image& f : *composed) ptrs.push_back(&f);
    return presenter.cacheFrames(ptrs);
  }
  std::size_t frameBytes() const override {
    std::size_t n = 0;
    for (int i = 0; i < s_->frameCount(); ++i)
      n += bytesOf(s_->frame(i).left) + bytesOf(s_->frame(i).right);
    return n;
  }
  int frameAt(double tS) const override { return s_->frameAt(tS); }
  OutputMode mode() const override { return s_->params().mode; }
  OutputMode shownMode() const override { return s_->effectiveMode(); }
  Cue cue() const override { return s_->params().cue; }
  glm::ivec2 eyeSize() const override { return {s_->eyeWidth(), s_->eyeHeight()}; }
  void setMode(OutputMode m) override { s_->setMode(m); }
  Result<void> setCue(Cue c) override {
    if (!remake_) return {};
    auto s = remake_(c);
    if (!s) return std::unexpected(s.error());
    (*s)->setMode(s_->params().mode);
    s_ = std::move(*s);
    return {};
  }
  Result<void> pointAt(int frame, const EyePixel& hit, Cursor3D& c) override {
    const bool right = !hit.bothEyes && hit.eye == Eye::kRight;
    return s_->moveCursorToPixel(frame, hit.pixel, c, right);
  }
  Result<void> moveDepth(int frame, double mm, Cursor3D& c) override {
    return s_->moveCursorDepth(frame, mm, c);
  }
  Result<void> patches(int frame, const Cursor3D& c, std::vector<ImagePatch>& out) override {
    return s_->presentPatches(frame, c, out);
  }
  Result<void> eyes(int frame, const Cursor3D& c, Image& l, Image& r) override {
    return s_->presentEyes(frame, &c, l, r);
  }
  MarkerReport marker(int frame, const glm::dvec3& w) const override {
    MarkerReport m;
    m.world = w;
    m.scannerMm = s_->scannerFromWorld(w);
    if (auto pr = s_->project(frame, w)) {
      const XrayFrame& f = s_->frame(frame);
      m.left = MarkerReport::View{f.thetaLeftDeg, pr->views[0].pixel};
      if (!f.right.pixels.empty())
        m.right = MarkerReport::View{f.thetaRightDeg, pr->views[1].pixel};
    }
    return m;
  }

 private:
  std::unique_ptr<XrayScene> s_;
  XraySceneMaker remake_;
  std::FILE* log_;
};

}  // namespace

std::string markerJson(const MarkerReport& m) {
  const glm::dvec3& w = m.world;
  // The X-ray scene's positions to the micrometre, the volume scene's to 0.1 mm, as always.
  if (!m.scannerMm) return strf("\"world\": [%.4f, %.4f, %.4f]", w.x, w.y, w.z);
  const glm::dvec3& s = *m.scannerMm;
  std::string out = strf("\"world\": [%.6f, %.6f, %.6f], \"scanner_mm\": [%.6f, %.6f, %.6f]", w.x,
                         w.y, w.z, s.x, s.y, s.z);
  if (m.left)
    out += strf(", \"left\": {\"theta_deg\": %.4f, \"pixel\": [%.4f, %.4f]}", m.left->thetaDeg,
                m.left->pixel.x, m.left->pixel.y);
  if (m.right)
    out += strf(", \"right\": {\"theta_deg\": %.4f, \"pixel\": [%.4f, %.4f]}", m.right->thetaDeg,
                m.right->pixel.x, m.right->pixel.y);
  return out;
}

Result<void> pointCursorAt(LoopScene& scene, const GlPresenter& presenter, int frame,
                           const glm::dvec2& window, Cursor3D& cursor) {
  const glm::ivec2 eye = scene.eyeSize();
  const OutputMode mode = scene.shownMode();
  const glm::dvec2 px = presenter.imageFromWindow(window, composedSize(mode, eye.x, eye.y));
  auto hit = eyePixelFromComposed(mode, eye.x, eye.y, px);
  if (!hit) return {};
  return scene.pointAt(frame, *hit, cursor);
}

Result<void> drawFrame(LoopScene& scene, GlPresenter& presenter, RenderContext& ctx, int frame,
                       const Cursor3D& cursor, FrameScratch& scratch) {
  if (scene.shownMode() == OutputMode::kQuadBuffer && ctx.hasQuadBuffer()) {
    if (auto ok = scene.eyes(frame, cursor, scratch.left, scratch.right); !ok) return ok;
    return presenter.drawQuadBuffer(scratch.left, scratch.right, ctx.width(), ctx.height());
  }
  // The frame is on the GPU already: only the cursor's window goes up.
  if (auto ok = scene.patches(frame, cursor, scratch.patches); !ok) return ok;
  return presenter.drawCached(frame, scratch.patches, ctx.width(), ctx.height());
}

std::unique_ptr<LoopScene> makeVolumeLoopScene(VolumeScene& scene, std::FILE* log) {
  return std::make_unique<VolumeLoopScene>(scene, log);
}

std::unique_ptr<LoopScene> makeXrayLoopScene(std::unique_ptr<XrayScene> scene,
                                             XraySceneMaker remake, std::FILE* log) {
  return std::make_unique<XrayLoopScene>(std::move(scene), std::move(remake), log);
}

}  // namespace dc::viewer
