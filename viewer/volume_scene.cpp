#include "viewer/volume_scene.h"

#include <chrono>

#include "viewer/stereo_compose.h"

namespace dc {

VolumeScene::VolumeScene(const Volume& v, TransferFunction tf, const VolumeSceneParams& p)
    : volume_(v), p_(p) {
  viewport_ = eyeViewport(p.display, p.mode, p.eyeWidthPx, p.eyeHeightPx);
  caster_ = std::make_unique<RayCaster>(v, std::move(tf), p.render.threads);
  renderer_ = std::make_unique<EyeRenderer>(*caster_, p.render);
}

Result<std::unique_ptr<VolumeScene>> VolumeScene::create(const Volume& volume, TransferFunction tf,
                                                         const VolumeSceneParams& p) {
  if (volume.empty()) return badInput("volume scene", "the volume is empty");
  if (needsSequence(p.cue)) {
    if (auto ok = validate(p.motion); !ok) return std::unexpected(ok.error());
  }
  std::unique_ptr<VolumeScene> scene(new VolumeScene(volume, std::move(tf), p));
  if (auto rig = scene->rigAt(0); !rig) return std::unexpected(rig.error());
  return scene;
}

Result<StereoRig> VolumeScene::rigAt(double spinDeg) const {
  StereoRigParams r;
  r.viewport = viewport_;
  r.viewingDistanceMm = p_.display.viewingDistanceMm;
  r.model = p_.model;
  r.eyeSeparationMm = p_.eyeSeparationMm;
  r.budgetDeg = p_.budgetDeg;
  r.sceneBoundsWorld = volume_.worldBounds();
  r.displayFromWorld = fitSceneToDisplay(r.sceneBoundsWorld, viewport_, p_.azimuthDeg,
                                         p_.elevationDeg, spinDeg, p_.fill);
  return StereoRig::create(r);
}

OutputMode VolumeScene::effectiveMode() const {
  return needsSecondEye(p_.cue) ? p_.mode : OutputMode::kMonoLeft;
}

Result<SceneFrame> VolumeScene::renderFrame(double spinDeg) const {
  auto rig = rigAt(spinDeg);
  if (!rig) return std::unexpected(rig.error());
  SceneFrame f;
  f.spinDeg = spinDeg;
  const OutputMode mode = effectiveMode();
  if (!needsSecondEye(p_.cue) || mode == OutputMode::kMonoLeft || mode == OutputMode::kMonoRight) {
    // One eye only: the centre for motion-only, else the eye the mono mode shows.
    const Eye eye = !needsSecondEye(p_.cue)
                        ? Eye::kCentre
                        : (mode == OutputMode::kMonoLeft ? Eye::kLeft : Eye::kRight);
    auto im = renderEye(*renderer_, *rig, eye);
    if (!im) return std::unexpected(im.error());
    (eye == Eye::kRight ? f.right : f.left) = std::move(*im);
    return f;
  }
  auto pair = renderStereoPair(*renderer_, *rig, p_.strategy);
  if (!pair) return std::unexpected(pair.error());
  f.left = std::move(pair->left);
  f.right = std::move(pair->right);
  return f;
}

Result<std::vector<SceneFrame>> VolumeScene::precompute(double* milliseconds) const {
  const auto start = std::chrono::steady_clock::now();
  std::vector<double> angles{0.0};
  if (needsSequence(p_.cue) && p_.motion.kind != MotionKind::kInteractive) {
    angles = sequenceAngles(p_.motion);
  }
  std::vector<SceneFrame> frames;
  frames.reserve(angles.size());
  for (double a : angles) {
    auto f = renderFrame(a);
    if (!f) return std::unexpected(f.error());
    frames.push_back(std::move(*f));
  }
  if (milliseconds) {
    *milliseconds =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  }
  return frames;
}

Result<void> VolumeScene::drawCursors(const StereoRig& rig, Eye eye, const Cursor3D& cursor,
                                      Image& image, std::int64_t& rays) const {
  const Camera cam = rig.eyeCamera(eye);
  const int pan = rig.panPixels(eye);
  const double ppm = viewport_.pixelsPerMm(), d = p_.display.viewingDistanceMm;
  for (const auto& m : cursor.markers()) {
    auto n = drawCursor(*renderer_, cam, pan, m, p_.markerStyle, ppm, d, image);
    if (!n) return std::unexpected(n.error());
    rays += *n;
  }
  auto n = drawCursor(*renderer_, cam, pan, cursor.world(), p_.cursorStyle, ppm, d, image);
  if (!n) return std::unexpected(n.error());
  rays += *n;
  return {};
}

Result<void> VolumeScene::presentEyes(const SceneFrame& frame, const Cursor3D& cursor, Image& left,
                                      Image& right, std::int64_t* cursorRays) const {
  auto rig = rigAt(frame.spinDeg);
  if (!rig) return std::unexpected(rig.error());
  std::int64_t rays = 0;
  left = frame.left;
  right = frame.right;
  if (!needsSecondEye(p_.cue)) {
    if (auto ok = drawCursors(*rig, Eye::kCentre, cursor, left, rays); !ok) return ok;
  } else {
    if (!left.pixels.empty()) {
      if (auto ok = drawCursors(*rig, Eye::kLeft, cursor, left, rays); !ok) return ok;
    }
    if (!right.pixels.empty()) {
      if (auto ok = drawCursors(*rig, Eye::kRight, cursor, right, rays); !ok) return ok;
    }
  }
  if (cursorRays) *cursorRays = rays;
  return {};
}

Result<void> VolumeScene::present(const SceneFrame& frame, const Cursor3D* cursor, Image& out,
                                  std::int64_t* cursorRays) const {
  const OutputMode mode = effectiveMode();
  if (!cursor) {
    if (cursorRays) *cursorRays = 0;
    return composeStereoInto(frame.left, frame.right, mode, out);
  }
  Image left, right;
  if (auto ok = presentEyes(frame, *cursor, left, right, cursorRays); !ok) return ok;
  return composeStereoInto(left, right, mode, out);
}

}  // namespace dc
