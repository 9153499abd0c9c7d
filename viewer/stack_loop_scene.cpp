#include "viewer/stack_loop_scene.h"

#include <algorithm>
#include <utility>

#include "viewer/stereo_compose.h"
#include "volume/pixel_window.h"

namespace dc::viewer {
using namespace dc::volume;

namespace {

// Columns [x0, x0 + width) of an image: the on-axis eye cut out of its widened render.
Image cropColumns(const Image& image, int x0, int width) {
  Image out(width, image.height, image.channels);
  const std::size_t c = image.channels, n = static_cast<std::size_t>(width) * c;
  for (int y = 0; y < image.height; ++y) {
    const float* s = &image.pixels[(static_cast<std::size_t>(y) * image.width + x0) * c];
    std::copy(s, s + n, &out.pixels[static_cast<std::size_t>(y) * n]);
  }
  return out;
}

}  // namespace

LiveStackScene::LiveStackScene(const VolumeScene& scene, gl::TextureStackRenderer stack)
    : scene_(scene), stack_(std::move(stack)) {}

Result<std::unique_ptr<LiveStackScene>> LiveStackScene::create(const VolumeScene& scene,
                                                               const Volume& volume,
                                                               const TransferFunction& tf) {
  if (scene.params().technique.technique != Technique::kPlain)
    return badUsage("the texture stack draws plain volumes only (no " +
                    std::string(toString(scene.params().technique.technique)) + " technique)");
  auto stack = gl::TextureStackRenderer::create(volume, tf);
  if (!stack) return std::unexpected(stack.error());
  return std::unique_ptr<LiveStackScene>(new LiveStackScene(scene, std::move(*stack)));
}

Result<FrontLayer> LiveStackScene::frontLayer(const Camera& camera, glm::ivec2 origin,
                                              glm::ivec2 size, double depthLimit) {
  const glm::ivec2 lo = glm::clamp(origin, glm::ivec2(0), glm::ivec2(camera.width, camera.height));
  const glm::ivec2 hi =
      glm::clamp(origin + size, glm::ivec2(0), glm::ivec2(camera.width, camera.height));
  FrontLayer layer{lo, hi - lo, depthLimit, {}, 0};
  if (layer.size.x <= 0 || layer.size.y <= 0) return layer;
  layer.accum.assign(static_cast<std::size_t>(layer.size.x) * layer.size.y, glm::vec4(0.0f));
  const glm::dmat4& proj = camera.clipFromCamera;
  const double nearDist = camera.isOrthographic() ? 0.0 : proj[3][2] / (proj[2][2] - 1.0);
  if (!camera.isOrthographic() && depthLimit <= nearDist) return layer;
  // The window's camera ends at the cursor's depth: the far plane clips every slice fragment
  // behind it, so DVR, additive, MIP and MinIP all accumulate only what lies in front.
  RenderSettings s = scene_.renderer().settings();
  s.background = glm::dvec4(0.0);
  auto image = stack_.render(cropCamera(camera, layer.origin, layer.size, depthLimit), s);
  if (!image) return std::unexpected(image.error());
  for (std::size_t i = 0; i < layer.accum.size(); ++i) {
    const float* p = &image->pixels[i * image->channels];
    const float a = image->channels == 4 ? p[3] : 1.0f;
    layer.accum[i] = glm::vec4(p[0] * a, p[1] * a, p[2] * a, a);  // straight to premultiplied
  }
  return layer;
}

Result<void> LiveStackScene::renderEye(const StereoRig& rig, Eye eye, const Cursor3D* cursor,
                                       Image& out) {
  const Camera cam = rig.renderCamera(eye);
  auto image = stack_.render(cam, scene_.renderer().settings());
  if (!image) return std::unexpected(image.error());
  const int width = rig.params().viewport.widthPx;
  out = cam.width != width ? cropColumns(*image, rig.renderMarginPixels(eye), width)
                           : std::move(*image);
  if (!cursor) return {};
  const VolumeSceneParams& p = scene_.params();
  const Camera eyeCam = rig.eyeCamera(eye);
  const int pan = rig.panPixels(eye);
  const double ppm = scene_.viewport().pixelsPerMm(), d = p.display.viewingDistanceMm;
  const FrontLayerSource front = [this](const Camera& c, glm::ivec2 origin, glm::ivec2 size,
                                        double depthLimit) {
    return frontLayer(c, origin, size, depthLimit);
  };
  for (const glm::dvec3& m : cursor->markers()) {
    auto n = drawCursor(front, eyeCam, pan, m, p.markerStyle, ppm, d, out);
    if (!n) return std::unexpected(n.error());
  }
  auto n = drawCursor(front, eyeCam, pan, cursor->world(), p.cursorStyle, ppm, d, out);
  if (!n) return std::unexpected(n.error());
  return {};
}

Result<void> LiveStackScene::renderEyes(double spinDeg, const Cursor3D* cursor, Image& left,
                                        Image& right) {
  auto rig = scene_.rigAt(spinDeg);
  if (!rig) return std::unexpected(rig.error());
  left = Image();
  right = Image();
  if (!needsSecondEye(scene_.params().cue)) return renderEye(*rig, Eye::kCentre, cursor, left);
  const OutputMode mode = scene_.effectiveMode();
  if (mode != OutputMode::kMonoRight) {
    if (auto ok = renderEye(*rig, Eye::kLeft, cursor, left); !ok) return ok;
  }
  if (mode != OutputMode::kMonoLeft) {
    if (auto ok = renderEye(*rig, Eye::kRight, cursor, right); !ok) return ok;
  }
  return {};
}

Result<void> LiveStackScene::renderComposed(double spinDeg, const Cursor3D* cursor, Image& out) {
  if (auto ok = renderEyes(spinDeg, cursor, left_, right_); !ok) return ok;
  return composeStereoInto(left_, right_, scene_.effectiveMode(), out);
}

namespace {

class StackLoopScene final : public LoopScene {
 public:
  StackLoopScene(VolumeScene& s, std::unique_ptr<LiveStackScene> live, std::FILE* log)
      : s_(s), live_(std::move(live)), log_(log) {}

  Result<void> prepare(GlPresenter& presenter) override {
    // One frame on the GPU for the presenter to draw over; the live frames replace it whole.
    Image first;
    if (s_.effectiveMode() != OutputMode::kQuadBuffer) {
      if (auto ok = live_->renderComposed(angle_, nullptr, first); !ok) return ok;
      if (auto ok = presenter.cacheFrames({&first}); !ok) return ok;
    }
    std::fprintf(log_, "[view] mode %s, cue %s: texture stack, each eye drawn live every frame\n",
                 std::string(toString(s_.params().mode)).c_str(),
                 std::string(toString(s_.params().cue)).c_str());
    return {};
  }
  int frameAt(double tS) const override {
    angle_ = needsSequence(s_.params().cue) ? motionAngleDeg(s_.params().motion, tS) : 0.0;
    return 0;
  }
  OutputMode mode() const override { return s_.params().mode; }
  OutputMode shownMode() const override { return s_.effectiveMode(); }
  Cue cue() const override { return s_.params().cue; }
  std::optional<double> eyeSeparationMm() const override { return s_.eyeSeparationMm(); }
  glm::ivec2 eyeSize() const override { return {s_.viewport().widthPx, s_.viewport().heightPx}; }
  void setMode(OutputMode m) override { s_.setMode(m); }
  // Live: the next frame is drawn with the turned view, nothing is made again.
  bool turn(double azimuthDeg, double elevationDeg) override {
    s_.turn(azimuthDeg, elevationDeg);
    return false;
  }
  bool canTurn() const override { return true; }
  Result<void> setCue(Cue c) override {
    s_.setCue(c);
    return {};
  }
  Result<void> pointAt(int, const EyePixel& hit, Cursor3D& c) override {
    auto rig = s_.rigAt(angle_);
    if (!rig) return std::unexpected(rig.error());
    const bool centre = hit.bothEyes || !needsSecondEye(s_.params().cue);
    c.moveToPixel(*rig, centre ? Eye::kCentre : hit.eye, hit.pixel);
    return {};
  }
  Result<void> moveDepth(int, double mm, Cursor3D& c) override {
    auto rig = s_.rigAt(angle_);
    if (!rig) return std::unexpected(rig.error());
    c.moveDepth(*rig, mm);
    return {};
  }
  // The whole live frame as one patch over the cached one.
  Result<void> patches(int, const Cursor3D& c, std::vector<ImagePatch>& out) override {
    Image image = out.size() == 1 ? std::move(out[0].image) : Image();
    out.clear();
    if (auto ok = live_->renderComposed(angle_, &c, image); !ok) return ok;
    out.push_back({{0, 0}, std::move(image)});
    return {};
  }
  Result<void> eyes(int, const Cursor3D& c, Image& l, Image& r) override {
    return live_->renderEyes(angle_, &c, l, r);
  }
  MarkerReport marker(int, const glm::dvec3& w) const override {
    MarkerReport m;
    m.world = w;
    return m;
  }

 private:
  VolumeScene& s_;
  std::unique_ptr<LiveStackScene> live_;
  std::FILE* log_;
  mutable double angle_ = 0;  // the rocking angle of the moment frameAt was last asked for
};

}  // namespace

std::unique_ptr<LoopScene> makeStackLoopScene(VolumeScene& scene,
                                              std::unique_ptr<LiveStackScene> live,
                                              std::FILE* log) {
  return std::make_unique<StackLoopScene>(scene, std::move(live), log);
}

}  // namespace dc::viewer
