#include "viewer/loop_scene.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>

#include "volume/base/format.h"

namespace dc::viewer {
using namespace dc::volume;
using namespace dc::xray;
namespace {

using Clock = std::chrono::steady_clock;

// An image as 8-bit channels (values clamped to [0, 1]): a quarter of the float image's bytes.
struct PackedImage {
  int width = 0, height = 0, channels = 0;
  std::vector<std::uint8_t> bytes;
};

PackedImage pack(Image& image) {
  PackedImage p{image.width, image.height, image.channels, {}};
  p.bytes.resize(image.pixels.size());
  for (std::size_t i = 0; i < image.pixels.size(); ++i)
    p.bytes[i] = static_cast<std::uint8_t>(std::clamp(image.pixels[i], 0.0f, 1.0f) * 255.0f + 0.5f);
  image = Image();
  return p;
}

Image unpack(PackedImage& p) {
  Image out;
  out.width = p.width;
  out.height = p.height;
  out.channels = p.channels;
  out.pixels.resize(p.bytes.size());
  for (std::size_t i = 0; i < p.bytes.size(); ++i) out.pixels[i] = p.bytes[i] * (1.0f / 255.0f);
  p = PackedImage();
  return out;
}

std::size_t bytesOf(const Image& i) {
  return i.pixels.size() * sizeof(float);
}

class VolumeLoopScene final : public LoopScene {
 public:
  VolumeLoopScene(VolumeScene& s, std::FILE* log) : s_(s), log_(log) {}

  Result<void> prepare(GlPresenter& presenter) override {
    double ms = 0;
    auto frames = s_.precompute(&ms);
    if (!frames) return std::unexpected(frames.error());
    frames_ = std::move(*frames);
    packed_.clear();
    if (auto ok = upload(presenter); !ok) return ok;
    std::fprintf(log_, "[view] mode %s, cue %s: %zu frame(s) precomputed in %.0f ms\n",
                 std::string(toString(s_.params().mode)).c_str(),
                 std::string(toString(s_.params().cue)).c_str(), frames_.size(), ms);
    if (!s_.regionNote().empty()) std::fprintf(log_, "%s\n", s_.regionNote().c_str());
    return {};
  }
  Result<void> upload(GlPresenter& presenter) override {
    resume();
    std::vector<const Image*> composed;
    for (const auto& f : frames_) {
      if (f.composedMode) composed.push_back(&f.composed);
    }
    if (composed.size() == frames_.size()) {
      if (auto ok = presenter.cacheFrames(composed); !ok) return ok;
    }
    return {};
  }
  void suspend() override {
    if (!packed_.empty()) return;
    for (SceneFrame& f : frames_)
      packed_.push_back({pack(f.left), pack(f.right), pack(f.composed)});
  }
  void resume() override {
    if (packed_.empty()) return;
    for (std::size_t i = 0; i < frames_.size(); ++i) {
      frames_[i].left = unpack(packed_[i][0]);
      frames_[i].right = unpack(packed_[i][1]);
      frames_[i].composed = unpack(packed_[i][2]);
    }
    packed_.clear();
  }
  std::size_t frameBytes() const override {
    std::size_t n = 0;
    for (const SceneFrame& f : frames_)
      n += bytesOf(f.left) + bytesOf(f.right) + bytesOf(f.composed);
    for (const auto& p : packed_)
      for (const PackedImage& i : p) n += i.bytes.size();
    return n;
  }
  int frameAt(double tS) const override {
    const int n = static_cast<int>(frames_.size());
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
    auto rig = s_.rigAt(frames_[frame].spinDeg);
    if (!rig) return std::unexpected(rig.error());
    const bool centre = hit.bothEyes || !needsSecondEye(s_.params().cue);
    c.moveToPixel(*rig, centre ? Eye::kCentre : hit.eye, hit.pixel);
    return {};
  }
  Result<void> moveDepth(int frame, double mm, Cursor3D& c) override {
    auto rig = s_.rigAt(frames_[frame].spinDeg);
    if (!rig) return std::unexpected(rig.error());
    c.moveDepth(*rig, mm);
    return {};
  }
  Result<void> patches(int frame, const Cursor3D& c, std::vector<ImagePatch>& out) override {
    return s_.presentPatches(frames_[frame], c, out);
  }
  Result<void> eyes(int frame, const Cursor3D& c, Image& l, Image& r) override {
    return s_.presentEyes(frames_[frame], c, l, r);
  }
  MarkerReport marker(int, const glm::dvec3& w) const override {
    MarkerReport m;
    m.world = w;
    return m;
  }

 private:
  VolumeScene& s_;
  std::FILE* log_;
  std::vector<SceneFrame> frames_;
  std::vector<std::array<PackedImage, 3>> packed_;  // left, right, composed while suspended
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
