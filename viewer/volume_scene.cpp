#include "viewer/volume_scene.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "viewer/probe_follower.h"
#include "viewer/stereo_compose.h"

namespace dc::viewer {
using namespace dc::volume;

VolumeScene::VolumeScene(const Volume& v, TransferFunction tf, const VolumeSceneParams& p)
    : volume_(v), p_(p), roiCentre_(p.technique.roi.centre) {
  viewport_ = eyeViewport(p.display, p.mode, p.eyeWidthPx, p.eyeHeightPx);
  placement_.centre = p.technique.technique == Technique::kProbe ? p.technique.probe.centre
                                                                 : p.technique.roi.centre;
  placement_.shape = {p.technique.probe.size, p.technique.probe.rotationDeg};
  if (p.technique.technique == Technique::kRegion)
    technique_ =
        std::make_unique<FocusContext>(v, tf, raisedOpacity(tf), p.technique.contextThreshold);
  if (p.technique.technique == Technique::kProbe) {
    probe_ = std::make_unique<FocalProbe>(v, p.technique.probe);
    p_.render.shading = true;  // the probe's styles are shaded (seed 001 eq. 5, 14)
  }
  caster_ = std::make_unique<RayCaster>(v, std::move(tf), p.render.threads);
  renderer_ = std::make_unique<EyeRenderer>(*caster_, p_.render);
  if (technique_) {
    // Each camera (eye) gets the region with its axis towards that eye (seed 000 Figure 1).
    renderer_->setTechnique([this](const Camera& camera, SampleHooks& hooks) {
      RoiParams r = p_.technique.roi;
      r.centre = roiCentre_;  // the cursor's position when the region follows it
      const auto roi = DoubleConeRoi::forCamera(r, volume_, camera);
      hooks.classify = technique_->hooks(roi, true, renderer_->settings()).classify;
      hooks.mayRaiseOpacity = true;
    });
  }
  if (probe_) {
    // Each camera (eye, depth pass, cursor layer) clips in front of the probe as it sees it.
    renderer_->setTechnique([this](const Camera& camera, SampleHooks& hooks) {
      const SampleHooks probe = probe_->hooks(camera, renderer_->settings());
      hooks.samples = probe.samples;
      hooks.shade = probe.shade;
      hooks.probe = probe.probe;
    });
  }
}

Result<std::unique_ptr<VolumeScene>> VolumeScene::create(const Volume& volume, TransferFunction tf,
                                                         const VolumeSceneParams& p) {
  if (volume.empty()) return badInput("volume scene", "the volume is empty");
  if (auto ok = checkTechnique(p.technique); !ok) return std::unexpected(ok.error());
  if (needsSequence(p.cue)) {
    if (auto ok = validate(p.motion); !ok) return std::unexpected(ok.error());
  }
  std::unique_ptr<VolumeScene> scene(new VolumeScene(volume, std::move(tf), p));
  if (auto ok = scene->fixEyeSeparation(); !ok) return std::unexpected(ok.error());
  auto rig = scene->rigAt(0);
  if (!rig) return std::unexpected(rig.error());
  if (p.technique.technique == Technique::kDual ||
      p.technique.technique == Technique::kVisibility) {
    if (p.render.mode != CompositeMode::kDvr)
      return badUsage("technique " + std::string(toString(p.technique.technique)) +
                      " renders with dvr compositing only");
    auto t = TwoVolumeTechnique::make(*scene->caster_, p.technique, p.second, p.second.firstName);
    if (!t) return std::unexpected(t.error());
    scene->twoVolume_ = std::move(*t);
    VolumeScene* s = scene.get();
    const bool dualFollows =
        s->twoVolume_->dual() && p.regionFollowsCursor && p.model != CameraModel::kOnAxis;
    if (auto ok = s->twoVolume_->install(*s->renderer_, rig->eyeCamera(Eye::kCentre),
                                         s->techniqueNote_, dualFollows);
        !ok)
      return std::unexpected(ok.error());
    if (dualFollows) {
      // Dual's ROI follows the cursor as the region does (seed 000 eq. 5 with its centre
      // moved): the cursor layer and synchronous updates classify with it where it is.
      s->renderer_->setTechnique([s](const Camera& camera, SampleHooks& hooks) {
        RoiParams r = s->p_.technique.roi;
        r.centre = s->roiCentre_;
        const auto roi = DoubleConeRoi::forCamera(r, s->volume_, camera);
        hooks.classify = s->twoVolume_->dual()->hooks(roi, true, s->renderer_->settings()).classify;
        hooks.mayRaiseOpacity = true;
      });
    }
  }
  return scene;
}

Result<void> VolumeScene::fixEyeSeparation() {
  budgetSeparationMm_.reset();
  budgetFallback_ = false;
  if (p_.eyeSeparationMm) return {};
  std::vector<double> angles{0.0};
  if (needsSequence(p_.cue)) {
    angles = sequenceAngles(p_.motion);
    if (angles.empty()) {  // interactive rotation: any angle may be shown
      for (int deg = 0; deg < 360; ++deg) angles.push_back(deg);
    }
  }
  // Each angle's own (rigAt derives it while budgetSeparationMm_ is unset), the least kept.
  std::optional<double> least;
  bool fallback = false;
  for (double a : angles) {
    auto rig = rigAt(a);
    if (!rig) return std::unexpected(rig.error());
    if (!least || rig->eyeSeparationMm() < *least) {
      least = rig->eyeSeparationMm();
      fallback = rig->usedFallbackSeparation();
    }
  }
  budgetSeparationMm_ = least;
  budgetFallback_ = fallback;
  return {};
}

void VolumeScene::setCue(Cue c) {
  p_.cue = c;
  // On failure fixEyeSeparation leaves none fixed: each angle's own, as rigAt finds it.
  (void)fixEyeSeparation();
}

void VolumeScene::turn(double azimuthDeg, double elevationDeg) {
  p_.azimuthDeg = std::remainder(p_.azimuthDeg + azimuthDeg, 360.0);
  p_.elevationDeg = std::clamp(p_.elevationDeg + elevationDeg, -85.0, 85.0);
  (void)fixEyeSeparation();
}

std::optional<double> VolumeScene::eyeSeparationMm() const {
  if (!needsSecondEye(p_.cue)) return std::nullopt;
  if (p_.eyeSeparationMm) return p_.eyeSeparationMm;
  return budgetSeparationMm_;
}

Result<StereoRig> VolumeScene::rigAt(double spinDeg) const {
  StereoRigParams r;
  r.viewport = viewport_;
  r.viewingDistanceMm = p_.display.viewingDistanceMm;
  r.model = p_.model;
  r.eyeSeparationMm = p_.eyeSeparationMm ? p_.eyeSeparationMm : budgetSeparationMm_;
  r.separationIsFallback = !p_.eyeSeparationMm && budgetFallback_;
  r.budgetDeg = p_.budgetDeg;
  r.sceneBoundsWorld = volume_.worldBounds();
  r.displayFromWorld = fitSceneToDisplay(r.sceneBoundsWorld, viewport_, p_.azimuthDeg,
                                         p_.elevationDeg, spinDeg, p_.fill, 0.0, p_.viewFromWorld);
  return StereoRig::create(r);
}

OutputMode VolumeScene::effectiveMode() const {
  return needsSecondEye(p_.cue) ? p_.mode : OutputMode::kMonoLeft;
}

const FocusContext* VolumeScene::regionTechnique() const {
  if (technique_) return technique_.get();
  return twoVolume_ ? twoVolume_->dual() : nullptr;
}

bool VolumeScene::follows() const {
  return ((regionTechnique() && p_.regionFollowsCursor) || (probe_ && p_.probeFollowsCursor)) &&
         p_.model != CameraModel::kOnAxis;
}

std::vector<Eye> VolumeScene::shownEyes() const {
  const OutputMode mode = effectiveMode();
  if (!needsSecondEye(p_.cue)) return {Eye::kCentre};
  if (mode == OutputMode::kMonoLeft) return {Eye::kLeft};
  if (mode == OutputMode::kMonoRight) return {Eye::kRight};
  return {Eye::kLeft, Eye::kRight};
}

Result<SceneFrame> VolumeScene::renderFollowedFrame(double spinDeg, int slot) const {
  auto rig = rigAt(spinDeg);
  if (!rig) return std::unexpected(rig.error());
  SceneFrame f;
  f.spinDeg = spinDeg;
  f.slot = slot;
  for (Eye eye : shownEyes()) {
    auto im = follow_->prepare(slot++, rig->renderCamera(eye));
    if (!im) return std::unexpected(im.error());
    (eye == Eye::kRight ? f.right : f.left) = std::move(*im);
  }
  return f;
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

Result<std::vector<SceneFrame>> VolumeScene::precompute(
    double* milliseconds, const std::function<void(SceneFrame&)>& eachFrame) const {
  const auto start = std::chrono::steady_clock::now();
  std::vector<double> angles{0.0};
  if (needsSequence(p_.cue) && p_.motion.kind != MotionKind::kInteractive) {
    angles = sequenceAngles(p_.motion);
  }
  std::vector<SceneFrame> frames;
  frames.reserve(angles.size());
  live_.reset();
  follow_.reset();
  regionNote_.clear();
  if (regionTechnique() && p_.regionFollowsCursor && !follows())
    regionNote_ =
        "[view] the region stays at --roi with on-axis cameras (it follows the cursor "
        "with off-axis and toe-in cameras)";
  const int eyes = static_cast<int>(shownEyes().size());
  if (probe_ && p_.probeFollowsCursor && !follows())
    regionNote_ =
        "[view] the probe stays at --probe-centre with on-axis cameras (it follows the cursor "
        "with off-axis and toe-in cameras)";
  if (follows() && probe_) {
    const ProbeTechnique t{caster_.get(), probe_.get(), renderer_->settings()};
    auto made = makeProbeFollower(t, static_cast<int>(angles.size()) * eyes, regionNote_);
    if (!made) return std::unexpected(made.error());
    follow_ = std::move(*made);
  } else if (follows()) {
    auto rig = rigAt(angles[0]);
    if (!rig) return std::unexpected(rig.error());
    const RegionTechnique t{caster_.get(), regionTechnique(), renderer_->settings(),
                            p_.technique.roi, &volume_};
    auto made = makeRegionFollower(t, static_cast<int>(angles.size()) * eyes,
                                   rig->renderCamera(shownEyes()[0]), p_.regionPartialStorage,
                                   p_.regionBudgetMiB, regionNote_);
    if (!made) return std::unexpected(made.error());
    follow_ = std::move(*made);
  }
  const std::vector<int> first = firstOfEqualAngles(angles);
  for (std::size_t i = 0; i < angles.size(); ++i) {
    // An angle the period visited before gives the same images; a followed region keeps base
    // components per frame slot, so there every frame is rendered into its own slot.
    if (!follow_ && first[i] != static_cast<int>(i)) {
      SceneFrame copy = frames[first[i]];
      frames.push_back(std::move(copy));
      if (eachFrame) eachFrame(frames.back());
      continue;
    }
    auto f = follow_ ? renderFollowedFrame(angles[i], static_cast<int>(frames.size()) * eyes)
                     : renderFrame(angles[i]);
    if (!f) return std::unexpected(f.error());
    if (auto ok = composeFrame(*f); !ok) return std::unexpected(ok.error());
    frames.push_back(std::move(*f));
    if (eachFrame) eachFrame(frames.back());
  }
  if (follow_ && p_.live) {
    if (auto ok = makeLive(angles); !ok) return std::unexpected(ok.error());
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
  if (live_) {
    // The sprites where the eye's shown update has them, over the layers made with it: the
    // display casts no ray, and no layer belongs to another region position than the image.
    const LiveUpdate* u = shownUpdate(eye);
    if (!u) return {};
    for (std::size_t i = 0; i < u->where.sprites.size() && i < u->layers.size(); ++i) {
      const CursorStyle& style = i + 1 == u->where.sprites.size() ? p_.cursorStyle : p_.markerStyle;
      drawCursorOver(u->layers[i], cam, pan, u->where.sprites[i], style, ppm, d, image);
    }
    return {};
  }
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
  if (auto ok = takeLive(frame, cursor); !ok) return ok;
  if (auto ok = updateRegion(frame, *rig, cursor, left, right); !ok) return ok;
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

Result<void> VolumeScene::composeFrame(SceneFrame& f) const {
  const OutputMode mode = effectiveMode();
  if (mode == OutputMode::kQuadBuffer) return {};
  if (auto ok = composeStereoInto(f.left, f.right, mode, f.composed); !ok) return ok;
  f.composedMode = mode;
  return {};
}

glm::ivec4 VolumeScene::spriteRegion(const StereoRig& rig, const Cursor3D& cursor) const {
  glm::ivec4 u(viewport_.widthPx, viewport_.heightPx, 0, 0);
  const double ppm = viewport_.pixelsPerMm(), d = p_.display.viewingDistanceMm;
  const std::vector<Eye> eyes = needsSecondEye(p_.cue) ? std::vector<Eye>{Eye::kLeft, Eye::kRight}
                                                       : std::vector<Eye>{Eye::kCentre};
  for (Eye eye : eyes) {
    const Camera cam = rig.eyeCamera(eye);
    const int pan = rig.panPixels(eye);
    auto add = [&](const glm::dvec3& w, const CursorStyle& st) {
      const glm::ivec4 r =
          cursorWindow(cam, pan, w, st, ppm, d, viewport_.widthPx, viewport_.heightPx);
      if (r.x >= r.z || r.y >= r.w) return;
      u = glm::ivec4(std::min(u.x, r.x), std::min(u.y, r.y), std::max(u.z, r.z),
                     std::max(u.w, r.w));
    };
    if (live_) {
      if (const LiveUpdate* shown = shownUpdate(eye)) {
        const auto& at = shown->where.sprites;
        for (std::size_t i = 0; i < at.size(); ++i)
          add(at[i], i + 1 == at.size() ? p_.cursorStyle : p_.markerStyle);
      }
      continue;
    }
    for (const auto& m : cursor.markers()) add(m, p_.markerStyle);
    add(cursor.world(), p_.cursorStyle);
  }
  return u;
}

void applyPatches(const std::vector<ImagePatch>& patches, Image& composed) {
  for (const auto& p : patches) {
    const std::size_t c = composed.channels, n = static_cast<std::size_t>(p.image.width) * c;
    for (int y = 0; y < p.image.height; ++y) {
      const float* s = &p.image.pixels[static_cast<std::size_t>(y) * n];
      std::copy(
          s, s + n,
          &composed
               .pixels[((static_cast<std::size_t>(p.origin.y) + y) * composed.width + p.origin.x) *
                       c]);
    }
  }
}

Result<void> VolumeScene::present(const SceneFrame& frame, const Cursor3D* cursor, Image& out,
                                  std::int64_t* cursorRays) const {
  const OutputMode mode = effectiveMode();
  if (cursorRays) *cursorRays = 0;
  if (frame.composedMode == mode) {
    out = frame.composed;
  } else if (auto ok = composeStereoInto(frame.left, frame.right, mode, out); !ok) {
    return ok;
  }
  if (!cursor) return {};
  std::vector<ImagePatch> patches;
  if (frame.composedMode == mode) {
    if (auto ok = presentPatches(frame, *cursor, patches, cursorRays); !ok) return ok;
  } else {
    SceneFrame f{frame.spinDeg, frame.left, frame.right, out, mode, frame.slot};
    if (auto ok = presentPatches(f, *cursor, patches, cursorRays); !ok) return ok;
  }
  applyPatches(patches, out);
  return {};
}

Result<void> VolumeScene::presentPatches(const SceneFrame& frame, const Cursor3D& cursor,
                                         std::vector<ImagePatch>& patches,
                                         std::int64_t* cursorRays) const {
  patches.clear();
  if (cursorRays) *cursorRays = 0;
  const OutputMode mode = effectiveMode();
  if (frame.composedMode != mode) return badInput("volume scene", "the frame is not composed");
  auto rig = rigAt(frame.spinDeg);
  if (!rig) return std::unexpected(rig.error());
  if (auto ok = takeLive(frame, cursor); !ok) return ok;
  glm::ivec4 region = spriteRegion(*rig, cursor);
  const glm::ivec4 roi = regionFootprint(*rig, cursor);
  if (roi.x < roi.z && roi.y < roi.w)
    region = glm::ivec4(std::min(region.x, roi.x), std::min(region.y, roi.y),
                        std::max(region.z, roi.z), std::max(region.w, roi.w));
  if (region.x >= region.z || region.y >= region.w) return {};
  // The half side-by-side filter reads up to 5 columns beyond what changed.
  const glm::ivec4 valid(std::max(0, region.x - 6), region.y,
                         std::min(viewport_.widthPx, region.z + 6), region.w);
  // Only that part of the work buffers is refreshed, drawn into and recomposed.
  auto refresh = [&](const Image& src, Image& work) {
    if (src.pixels.empty()) {
      work = Image();
      return;
    }
    if (work.width != src.width || work.height != src.height || work.channels != src.channels) {
      work = Image(src.width, src.height, src.channels);
    }
    const std::size_t c = src.channels, n = static_cast<std::size_t>(valid.z - valid.x) * c;
    for (int y = valid.y; y < valid.w; ++y) {
      const std::size_t at = (static_cast<std::size_t>(y) * src.width + valid.x) * c;
      std::copy(&src.pixels[at], &src.pixels[at] + n, &work.pixels[at]);
    }
  };
  refresh(frame.left, workLeft_);
  refresh(frame.right, workRight_);
  if (auto ok = updateRegion(frame, *rig, cursor, workLeft_, workRight_); !ok) return ok;
  std::int64_t rays = 0;
  if (!needsSecondEye(p_.cue)) {
    if (auto ok = drawCursors(*rig, Eye::kCentre, cursor, workLeft_, rays); !ok) return ok;
  } else {
    if (!workLeft_.pixels.empty()) {
      if (auto ok = drawCursors(*rig, Eye::kLeft, cursor, workLeft_, rays); !ok) return ok;
    }
    if (!workRight_.pixels.empty()) {
      if (auto ok = drawCursors(*rig, Eye::kRight, cursor, workRight_, rays); !ok) return ok;
    }
  }
  if (cursorRays) *cursorRays = rays;
  const Image& c = frame.composed;
  if (workComposed_.width != c.width || workComposed_.height != c.height ||
      workComposed_.channels != c.channels) {
    workComposed_ = Image(c.width, c.height, c.channels);
  }
  if (auto ok = composeStereoRegion(workLeft_, workRight_, mode, region, workComposed_); !ok) {
    return ok;
  }
  for (const glm::ivec4& r : composedRects(mode, viewport_.widthPx, viewport_.heightPx, region)) {
    ImagePatch p{{r.x, r.y}, Image(r.z - r.x, r.w - r.y, c.channels)};
    const std::size_t ch = c.channels, n = static_cast<std::size_t>(p.image.width) * ch;
    for (int y = r.y; y < r.w; ++y) {
      const float* s = &workComposed_.pixels[(static_cast<std::size_t>(y) * c.width + r.x) * ch];
      std::copy(s, s + n, &p.image.pixels[static_cast<std::size_t>(y - r.y) * n]);
    }
    patches.push_back(std::move(p));
  }
  return {};
}

glm::ivec4 VolumeScene::regionFootprint(const StereoRig& rig, const Cursor3D& cursor) const {
  PixelRect u;
  if (!follow_) return {0, 0, 0, 0};
  if (live_) {
    for (const auto& shown : liveShown_)
      if (shown) u = unite(u, shown->rect);
  } else {
    for (Eye eye : shownEyes())
      u = unite(u, follow_->footprint(rig.renderCamera(eye), focusCentre(cursor)));
  }
  return {u.x0, u.y0, u.x1, u.y1};
}

Result<void> VolumeScene::updateRegion(const SceneFrame& frame, const StereoRig& rig,
                                       const Cursor3D& cursor, Image& left, Image& right) const {
  if (!follow_) return {};
  // The cursor's front layer is classified with the region where the image shows it (live:
  // the worker made it with the update).
  if (!live_) focusTechniqueAt(cursor);
  if (frame.slot < 0) return makeError(ErrorCode::kInternal, "the frame has no region slots");
  const std::vector<Eye> eyes = shownEyes();
  if (!live_) follow_->reshape(placement_.shape);
  for (std::size_t e = 0; e < eyes.size(); ++e) {
    Image& im = eyes[e] == Eye::kRight ? right : left;
    if (im.pixels.empty()) return makeError(ErrorCode::kInternal, "a shown eye has no image");
    if (live_) {
      // The newest finished update of this eye (the plain frame before the first).
      const auto& u = e < liveShown_.size() ? liveShown_[e] : nullptr;
      if (!u || u->pixels.width != u->rect.width()) continue;
      const std::size_t n = static_cast<std::size_t>(u->rect.width()) * 4;
      for (int y = u->rect.y0; y < u->rect.y1; ++y)
        std::copy_n(&u->pixels.pixels[static_cast<std::size_t>(y - u->rect.y0) * n], n,
                    &im.pixels[(static_cast<std::size_t>(y) * im.width + u->rect.x0) * 4]);
      continue;
    }
    auto r = follow_->update(frame.slot + static_cast<int>(e), rig.renderCamera(eyes[e]),
                             focusCentre(cursor), im);
    if (!r) return std::unexpected(r.error());
  }
  return {};
}

}  // namespace dc::viewer

namespace dc::viewer {
using namespace dc::volume;

glm::dvec3 VolumeScene::focusCentre(const Cursor3D& cursor) const {
  if (placement_.followsCursor) return cursor.world();
  const auto box = volume_.worldBounds();
  return box[0] + placement_.centre * (box[1] - box[0]);
}

void VolumeScene::focusTechniqueAt(const Cursor3D& cursor) const {
  const auto box = volume_.worldBounds();
  const glm::dvec3 unit =
      (focusCentre(cursor) - box[0]) / glm::max(box[1] - box[0], glm::dvec3(1e-30));
  roiCentre_ = unit;
  if (!probe_) return;
  ProbeParams p = probe_->params();
  p.centre = unit;
  p.size = placement_.shape.size;
  p.rotationDeg = placement_.shape.rotationDeg;
  if (!(p == probe_->params())) probe_ = std::make_unique<FocalProbe>(*probe_, p);
}

Result<void> VolumeScene::makeLive(const std::vector<double>& angles) const {
  const std::vector<Eye> eyes = shownEyes();
  std::vector<Camera> cameras;
  for (double a : angles) {
    auto rig = rigAt(a);
    if (!rig) return std::unexpected(rig.error());
    for (Eye eye : eyes) cameras.push_back(rig->renderCamera(eye));
  }
  // The loop shows frame frameAt(motion, t): a period's frames per period.
  const double fps = angles.size() > 1 ? static_cast<double>(angles.size()) / p_.motion.periodS : 0;
  std::vector<int> pans;
  for (double a : angles) {
    auto rig = rigAt(a);
    if (!rig) return std::unexpected(rig.error());
    for (Eye eye : eyes) pans.push_back(rig->panPixels(eye));
  }
  // The worker's own copies: the display may change the scene's parameters meanwhile.
  LayerSource layers = [region = follow_.get(), pans = std::move(pans),
                        cursorStyle = p_.cursorStyle, markerStyle = p_.markerStyle,
                        ppm = viewport_.pixelsPerMm(), d = p_.display.viewingDistanceMm](
                           int slot, const Camera& camera,
                           const FocusPose& pose) -> Result<std::vector<FrontLayer>> {
    const FrontLayerSource front = [&](const Camera& c, glm::ivec2 origin, glm::ivec2 size,
                                       double depthLimit) {
      return region->frontLayer(c, pose.centreWorld, origin, size, depthLimit);
    };
    std::vector<FrontLayer> out;
    for (std::size_t i = 0; i < pose.sprites.size(); ++i) {
      const CursorStyle& style = i + 1 == pose.sprites.size() ? cursorStyle : markerStyle;
      auto layer = cursorFrontLayer(front, camera, pans.at(slot), pose.sprites[i], style, ppm, d,
                                    camera.width, camera.height);
      if (!layer) return std::unexpected(layer.error());
      out.push_back(std::move(*layer));
    }
    return out;
  };
  live_ = std::make_unique<LiveRegion>(*follow_, std::move(cameras), static_cast<int>(eyes.size()),
                                       fps, *p_.live, std::move(layers));
  regionNote_.append(1, '\n').append(live_->describe());
  return {};
}

Result<void> VolumeScene::takeLive(const SceneFrame& frame, const Cursor3D& cursor) const {
  liveShown_.clear();
  if (!live_) return {};
  if (frame.slot < 0) return makeError(ErrorCode::kInternal, "the frame has no region slots");
  const int eyes = static_cast<int>(shownEyes().size());
  if (auto failed = live_->failure()) return std::unexpected(*failed);
  FocusPose pose{focusCentre(cursor), placement_.shape, cursor.markers()};
  pose.sprites.push_back(cursor.world());
  live_->request(pose, frame.slot / eyes);
  for (int e = 0; e < eyes; ++e) {
    auto u = live_->latest(frame.slot + e);
    if (u) live_->noteShown(*u);
    liveShown_.push_back(std::move(u));
  }
  return {};
}

const LiveUpdate* VolumeScene::shownUpdate(Eye eye) const {
  const std::vector<Eye> eyes = shownEyes();
  for (std::size_t e = 0; e < eyes.size() && e < liveShown_.size(); ++e)
    if (eyes[e] == eye) return liveShown_[e].get();
  return nullptr;
}

Result<bool> VolumeScene::awaitShown(const SceneFrame& frame, const Cursor3D& cursor,
                                     double timeoutS) const {
  if (!live_) return true;
  if (auto ok = takeLive(frame, cursor); !ok) return std::unexpected(ok.error());
  return live_->waitShown(frame.slot / static_cast<int>(shownEyes().size()), timeoutS);
}

Result<bool> VolumeScene::settle(double timeoutS) const {
  if (!live_) return true;
  return live_->waitExact(timeoutS);
}

}  // namespace dc::viewer
