#include "viewer/xray_scene.h"

#include <algorithm>
#include <cmath>

#include "viewer/stereo_compose.h"
#include "volume/base/format.h"

namespace dc::viewer {
using namespace dc::volume;
using namespace dc::xray;

namespace {

// A radiograph as RGB through the display window lo..hi, so that the sprites keep their
// colour (a one-channel image becomes grey).
Image rgbWindowed(const Image& grey, double lo, double hi) {
  Image out(grey.width, grey.height, 3);
  const double scale = 1.0 / (hi - lo);
  for (int y = 0; y < grey.height; ++y)
    for (int x = 0; x < grey.width; ++x)
      for (int c = 0; c < 3; ++c) {
        const double v = (grey.at(x, y, std::min(c, grey.channels - 1)) - lo) * scale;
        out.at(x, y, c) = std::isfinite(v) ? static_cast<float>(std::clamp(v, 0.0, 1.0)) : 0.0f;
      }
  return out;
}

Result<void> checkParams(const XraySceneParams& p) {
  if (needsSequence(p.cue) && (p.rockFrames < 1 || p.rockFrames > 720))
    return badUsage(strf("rocking frames must be in 1..720, not %d", p.rockFrames));
  if (needsSequence(p.cue) && !(p.rockPeriodS >= 0.05 && p.rockPeriodS <= 3600))
    return badUsage(strf("the rocking period must be in 0.05..3600 s, not %g", p.rockPeriodS));
  if (p.displayWindow && !(std::isfinite(p.displayWindow->x) && std::isfinite(p.displayWindow->y) &&
                           p.displayWindow->x < p.displayWindow->y))
    return badUsage(strf("the display window must be finite with low < high, not %g..%g",
                         p.displayWindow->x, p.displayWindow->y));
  if (!(p.cursorRadiusPx > 0 && p.cursorRadiusPx < 1000))
    return badUsage(strf("cursor radius must be in (0, 1000) px, not %g", p.cursorRadiusPx));
  return {};
}

}  // namespace

Result<StereoPlan> planPairForVolume(const Volume& volume, const ScannerGeometry& g,
                                     const DrrOptions& drr, double thetaLeftDeg,
                                     const ParallaxBudget& budget) {
  const glm::dmat4 toScanner = scannerFromWorld(volume, g, drr);
  const auto [lo, hi] = volume.worldBounds();
  BoundingRegion box{glm::dvec3(INFINITY), glm::dvec3(-INFINITY)};
  for (int k = 0; k < 8; ++k) {
    const glm::dvec3 corner(k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z);
    const glm::dvec3 s(toScanner * glm::dvec4(corner, 1.0));
    box.loMm = glm::min(box.loMm, s);
    box.hiMm = glm::max(box.hiMm, s);
  }
  return planStereoPair(g, thetaLeftDeg, box, budget, +1);
}

std::vector<double> rockingOffsets(double amplitudeDeg, int frames) {
  std::vector<double> out;
  if (frames <= 1) return {0.0};
  for (int i = 0; i < frames; ++i)
    out.push_back(-amplitudeDeg + 2.0 * amplitudeDeg * i / (frames - 1));
  return out;
}

std::optional<glm::dvec2> spriteCentre(const Image& drawn, const Image& plain) {
  double sw = 0, su = 0, sv = 0;
  for (int y = 0; y < drawn.height; ++y)
    for (int x = 0; x < drawn.width; ++x) {
      // Red and blue only: for a colour whose red and blue bracket the grey (the cursor's and
      // the markers'), |Δr| + |Δb| is the coverage times |red − blue| whatever the grey.
      const int b = std::min(2, drawn.channels - 1), pb = std::min(2, plain.channels - 1);
      const double a = std::abs(drawn.at(x, y, 0) - plain.at(x, y, 0)) +
                       std::abs(drawn.at(x, y, b) - plain.at(x, y, pb));
      if (a <= 1e-4) continue;
      sw += a;
      su += a * (x + 0.5);
      sv += a * (y + 0.5);
    }
  if (sw <= 0) return std::nullopt;
  return glm::dvec2(su / sw, sv / sw);
}

void drawXrayCursor(Image& image, const glm::dvec2& pixel, double radiusPx,
                    const glm::vec3& colour) {
  const int x0 = std::max(0, static_cast<int>(std::floor(pixel.x - radiusPx - 2)));
  const int x1 = std::min(image.width, static_cast<int>(std::ceil(pixel.x + radiusPx + 2)));
  const int y0 = std::max(0, static_cast<int>(std::floor(pixel.y - radiusPx - 2)));
  const int y1 = std::min(image.height, static_cast<int>(std::ceil(pixel.y + radiusPx + 2)));
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      const double dx = x + 0.5 - pixel.x, dy = y + 0.5 - pixel.y;
      const double d = std::hypot(dx, dy);
      const double ring = std::clamp(1.0 - std::abs(d - radiusPx), 0.0, 1.0);
      const double cross = d <= 0.6 * radiusPx
                               ? std::clamp(1.0 - std::min(std::abs(dx), std::abs(dy)), 0.0, 1.0)
                               : 0.0;
      const float a = static_cast<float>(std::max(ring, cross));
      if (a <= 0) continue;
      for (int c = 0; c < 3; ++c)
        image.at(x, y, c) = image.at(x, y, c) * (1.0f - a) + colour[c] * a;
    }
  }
}

Result<std::unique_ptr<XrayScene>> XrayScene::fromVolume(const Volume& volume,
                                                         const ScannerGeometry& g,
                                                         const XraySceneParams& p) {
  if (auto ok = checkParams(p); !ok) return std::unexpected(ok.error());
  if (needsSecondEye(p.cue) && p.thetaLeftDeg == p.thetaRightDeg)
    return badUsage(
        strf("the two images of a stereo pair share one gantry angle (%g°)", p.thetaLeftDeg));
  auto drr = DrrRenderer::create(volume, g, p.drr);
  if (!drr) return std::unexpected(drr.error());
  std::unique_ptr<XrayScene> s(new XrayScene(g, p));
  s->scannerFromWorld_ = xray::scannerFromWorld(volume, g, p.drr);
  s->worldFromScanner_ = glm::inverse(s->scannerFromWorld_);
  auto radiograph = [&](double theta) {
    ++s->drrRenders_;
    return radiographFromLineIntegral(drr->render(theta), p.radiograph);
  };
  const bool twoEyes = needsSecondEye(p.cue);
  const double mid = 0.5 * (p.thetaLeftDeg + p.thetaRightDeg);
  const std::vector<double> offsets = needsSequence(p.cue)
                                          ? rockingOffsets(p.rockAmplitudeDeg, p.rockFrames)
                                          : std::vector<double>{0.0};
  for (double off : offsets) {
    XrayFrame f;
    f.offsetDeg = off;
    f.thetaLeftDeg = (twoEyes ? p.thetaLeftDeg : mid) + off;
    f.thetaRightDeg = twoEyes ? p.thetaRightDeg + off : f.thetaLeftDeg;
    f.left = radiograph(f.thetaLeftDeg);
    if (twoEyes) f.right = radiograph(f.thetaRightDeg);
    s->frames_.push_back(std::move(f));
  }
  s->finishFrames();
  if (auto ok = s->drawHighlight(); !ok) return std::unexpected(ok.error());
  return s;
}

Result<std::unique_ptr<XrayScene>> XrayScene::fromImages(std::vector<Image> images,
                                                         const std::vector<double>& anglesDeg,
                                                         const ScannerGeometry& g,
                                                         const XraySceneParams& p,
                                                         int framesApart) {
  if (auto ok = checkParams(p); !ok) return std::unexpected(ok.error());
  if (images.empty() || images.size() != anglesDeg.size())
    return badUsage(
        strf("the X-ray scene needs one gantry angle per image (%zu images, %zu "
             "angles)",
             images.size(), anglesDeg.size()));
  for (const Image& im : images)
    if (im.width != g.widthPx || im.height != g.heightPx || im.channels < 1)
      return badInput("images", strf("a %d × %d image does not match the %d × %d geometry",
                                     im.width, im.height, g.widthPx, g.heightPx));
  std::unique_ptr<XrayScene> s(new XrayScene(g, p));
  const int n = static_cast<int>(images.size());
  auto add = [&](int l, int r) {
    XrayFrame f;
    f.thetaLeftDeg = anglesDeg[l];
    f.thetaRightDeg = anglesDeg[r];
    f.offsetDeg = anglesDeg[l] - anglesDeg[0];
    f.left = images[l];
    if (r != l) f.right = images[r];
    s->frames_.push_back(std::move(f));
  };
  if (p.cue == Cue::kStereo) {
    if (n != 2) return badUsage(strf("a stereo X-ray scene needs 2 images, not %d", n));
    add(0, 1);
  } else if (p.cue == Cue::kMotion) {
    for (int i = 0; i < n; ++i) add(i, i);
  } else {
    if (framesApart < 1 || framesApart >= n)
      return badUsage(strf("frames apart must be in 1..%d, not %d", n - 1, framesApart));
    for (int i = 0; i + framesApart < n; ++i) add(i, i + framesApart);
  }
  for (const XrayFrame& f : s->frames_)
    if (needsSecondEye(p.cue) && f.thetaLeftDeg == f.thetaRightDeg)
      return badInput("images", "the two images of a stereo pair share one gantry angle");
  s->finishFrames();
  if (auto ok = s->drawHighlight(); !ok) return std::unexpected(ok.error());
  return s;
}

void XrayScene::finishFrames() {
  if (p_.displayWindow) {
    window_ = *p_.displayWindow;
  } else {
    std::vector<const Image*> images;
    for (const XrayFrame& f : frames_)
      for (const Image* im : {&f.left, &f.right})
        if (!im->pixels.empty()) images.push_back(im);
    const RadiographWindow w = defaultRadiographWindow(images, p_.radiograph);
    window_ = {w.lo, w.hi};
    degenerateWindow_ = w.degenerate;
  }
  for (XrayFrame& f : frames_) {
    f.left = rgbWindowed(f.left, window_.x, window_.y);
    if (!f.right.pixels.empty()) f.right = rgbWindowed(f.right, window_.x, window_.y);
  }
}

Result<void> XrayScene::drawHighlight() {
  if (!p_.highlight) return {};
  const XrayHighlight& h = *p_.highlight;
  for (XrayFrame& f : frames_) {
    auto centre =
        projectToPair(geometry_, f.thetaLeftDeg, f.thetaRightDeg, scannerFromWorld(h.centreWorld));
    if (!centre) return std::unexpected(centre.error());
    // The sphere's outline in each eye: across the fan it is magnified by the fan (seed 004
    // eq. 24), along the scan not (eq. 25); the extremes of its six axis points bound both.
    std::array<glm::dvec2, 2> radii{glm::dvec2(0.5), glm::dvec2(0.5)};
    for (int a = 0; a < 3; ++a) {
      for (double sign : {-1.0, 1.0}) {
        glm::dvec3 q = h.centreWorld;
        q[a] += sign * h.radiusWorld;
        auto pr = projectToPair(geometry_, f.thetaLeftDeg, f.thetaRightDeg, scannerFromWorld(q));
        if (!pr) return std::unexpected(pr.error());
        for (int e = 0; e < 2; ++e)
          radii[e] = glm::max(radii[e], glm::abs(pr->views[e].pixel - centre->views[e].pixel));
      }
    }
    tintEllipse(f.left, centre->views[0].pixel, radii[0], h.colour);
    if (!f.right.pixels.empty()) tintEllipse(f.right, centre->views[1].pixel, radii[1], h.colour);
  }
  return {};
}

void tintEllipse(Image& image, const glm::dvec2& centre, const glm::dvec2& radiiPx,
                 const glm::vec3& colour) {
  if (image.channels < 3 || !(radiiPx.x > 0 && radiiPx.y > 0)) return;
  const int x0 = std::max(0, static_cast<int>(std::floor(centre.x - radiiPx.x)));
  const int x1 = std::min(image.width - 1, static_cast<int>(std::ceil(centre.x + radiiPx.x)));
  const int y0 = std::max(0, static_cast<int>(std::floor(centre.y - radiiPx.y)));
  const int y1 = std::min(image.height - 1, static_cast<int>(std::ceil(centre.y + radiiPx.y)));
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const glm::dvec2 d = (glm::dvec2(x + 0.5, y + 0.5) - centre) / radiiPx;
      if (glm::dot(d, d) > 1.0) continue;
      float* px = &image.pixels[(static_cast<std::size_t>(y) * image.width + x) * image.channels];
      const float grey = std::clamp((px[0] + px[1] + px[2]) / 3.0f, 0.0f, 1.0f);
      for (int c = 0; c < 3; ++c) px[c] = colour[c] * (0.4f + 0.6f * grey);
    }
  }
}

int XrayScene::frameAt(double tS) const {
  const int n = frameCount();
  if (n <= 1) return 0;
  MotionParams m;
  m.periodS = p_.rockPeriodS;
  m.frames = 2 * n - 2;
  const int k = viewer::frameAt(m, tS);
  return k < n ? k : 2 * n - 2 - k;
}

OutputMode XrayScene::effectiveMode() const {
  return needsSecondEye(p_.cue) ? p_.mode : OutputMode::kMonoLeft;
}

glm::dvec3 XrayScene::scannerFromWorld(const glm::dvec3& world) const {
  return glm::dvec3(scannerFromWorld_ * glm::dvec4(world, 1.0));
}

glm::dvec3 XrayScene::worldFromScanner(const glm::dvec3& scanner) const {
  return glm::dvec3(worldFromScanner_ * glm::dvec4(scanner, 1.0));
}

Result<PairProjection> XrayScene::project(int frameIndex, const glm::dvec3& world) const {
  const XrayFrame& f = frames_.at(frameIndex);
  return projectToPair(geometry_, f.thetaLeftDeg, f.thetaRightDeg, scannerFromWorld(world));
}

Result<void> XrayScene::drawSprites(const XrayFrame& f, const Cursor3D& cursor, Image& left,
                                    Image& right) const {
  auto drawAt = [&](const glm::dvec3& world, const glm::vec3& colour) -> Result<void> {
    auto pr = projectToPair(geometry_, f.thetaLeftDeg, f.thetaRightDeg, scannerFromWorld(world));
    if (!pr) return std::unexpected(pr.error());
    drawXrayCursor(left, pr->views[0].pixel, p_.cursorRadiusPx, colour);
    if (!right.pixels.empty()) drawXrayCursor(right, pr->views[1].pixel, p_.cursorRadiusPx, colour);
    return {};
  };
  for (const glm::dvec3& m : cursor.markers())
    if (auto ok = drawAt(m, p_.markerColour); !ok) return ok;
  return drawAt(cursor.world(), p_.cursorColour);
}

Result<void> XrayScene::presentEyes(int frameIndex, const Cursor3D* cursor, Image& left,
                                    Image& right) const {
  if (frameIndex < 0 || frameIndex >= frameCount())
    return badUsage(strf("X-ray frame %d is not in 0..%d", frameIndex, frameCount() - 1));
  const XrayFrame& f = frames_[frameIndex];
  left = f.left;
  right = f.right;
  if (cursor) return drawSprites(f, *cursor, left, right);
  return {};
}

Result<void> XrayScene::present(int frameIndex, const Cursor3D* cursor, Image& out) const {
  if (auto ok = presentEyes(frameIndex, cursor, workLeft_, workRight_); !ok) return ok;
  return composeStereoInto(workLeft_, workRight_, effectiveMode(), out);
}

Result<std::vector<Image>> XrayScene::composedFrames() const {
  if (effectiveMode() == OutputMode::kQuadBuffer)
    return badUsage(
        "quad-buffer shows each eye in its own buffer (presentEyes): nothing to compose");
  std::vector<Image> out(frames_.size());
  for (std::size_t i = 0; i < frames_.size(); ++i)
    if (auto ok = composeStereoInto(frames_[i].left, frames_[i].right, effectiveMode(), out[i]);
        !ok)
      return std::unexpected(ok.error());
  return out;
}

Result<glm::ivec4> XrayScene::spriteRegion(const XrayFrame& f, const Cursor3D& cursor) const {
  glm::dvec2 lo(INFINITY), hi(-INFINITY);
  auto add = [&](const glm::dvec3& world) -> Result<void> {
    auto pr = projectToPair(geometry_, f.thetaLeftDeg, f.thetaRightDeg, scannerFromWorld(world));
    if (!pr) return std::unexpected(pr.error());
    for (int e = 0; e < (f.right.pixels.empty() ? 1 : 2); ++e) {
      lo = glm::min(lo, pr->views[e].pixel);
      hi = glm::max(hi, pr->views[e].pixel);
    }
    return {};
  };
  for (const glm::dvec3& m : cursor.markers())
    if (auto ok = add(m); !ok) return std::unexpected(ok.error());
  if (auto ok = add(cursor.world()); !ok) return std::unexpected(ok.error());
  // drawXrayCursor's window (radius + 2) plus one pixel of rounding.
  const double pad = p_.cursorRadiusPx + 3.0;
  const int w = f.left.width, h = f.left.height;
  auto clampTo = [](double x, int n) {
    return static_cast<int>(std::clamp(x, 0.0, static_cast<double>(n)));
  };
  return glm::ivec4(clampTo(std::floor(lo.x - pad), w), clampTo(std::floor(lo.y - pad), h),
                    clampTo(std::ceil(hi.x + pad), w), clampTo(std::ceil(hi.y + pad), h));
}

Result<void> XrayScene::presentPatches(int frameIndex, const Cursor3D& cursor,
                                       std::vector<ImagePatch>& patches) const {
  patches.clear();
  if (auto ok = presentEyes(frameIndex, &cursor, workLeft_, workRight_); !ok) return ok;
  const OutputMode mode = effectiveMode();
  if (composedCache_.size() != frames_.size() || composedCacheMode_ != mode) {
    auto all = composedFrames();
    if (!all) return std::unexpected(all.error());
    composedCache_ = std::move(*all);
    composedCacheMode_ = mode;
  }
  const XrayFrame& f = frames_[frameIndex];
  auto rect = spriteRegion(f, cursor);
  if (!rect) return std::unexpected(rect.error());
  if (rect->x >= rect->z || rect->y >= rect->w) return {};  // off the images
  workComposed_ = composedCache_[frameIndex];
  if (auto ok = composeStereoRegion(workLeft_, workRight_, mode, *rect, workComposed_); !ok)
    return ok;
  for (const glm::ivec4& r : composedRects(mode, f.left.width, f.left.height, *rect)) {
    if (r.x >= r.z || r.y >= r.w) continue;
    ImagePatch p{{r.x, r.y}, Image(r.z - r.x, r.w - r.y, workComposed_.channels)};
    for (int y = r.y; y < r.w; ++y)
      for (int x = r.x; x < r.z; ++x)
        for (int c = 0; c < workComposed_.channels; ++c)
          p.image.at(x - r.x, y - r.y, c) = workComposed_.at(x, y, c);
    patches.push_back(std::move(p));
  }
  return {};
}

Result<void> XrayScene::moveCursorToPixel(int frameIndex, const glm::dvec2& pixel, Cursor3D& cursor,
                                          bool rightEye) const {
  const XrayFrame& f0 = frames_.at(frameIndex);
  XrayFrame f;  // only the angle of the eye moved in matters
  f.thetaLeftDeg = rightEye && !f0.right.pixels.empty() ? f0.thetaRightDeg : f0.thetaLeftDeg;
  auto now = projectPoint(geometry_, f.thetaLeftDeg, scannerFromWorld(cursor.world()));
  if (!now) return std::unexpected(now.error());
  // Keep P'_z (the depth along the rotated z axis) and move onto the new pixel's fan ray.
  const FanRay ray = backProject(geometry_, f.thetaLeftDeg, pixel);
  const glm::dvec3 o =
      rotatedFromScannerPx(geometry_, f.thetaLeftDeg, geometry_.pixelFromMm(ray.originMm));
  const glm::dvec3 e = rotatedFromScannerPx(geometry_, f.thetaLeftDeg,
                                            geometry_.pixelFromMm(ray.originMm + ray.directionMm));
  if (!(std::abs(e.z - o.z) > 1e-12))
    return badUsage("the pixel's ray is parallel to the detector");
  const double t = (now->depthPx - o.z) / (e.z - o.z);
  cursor.setWorld(worldFromScanner(ray.originMm + t * ray.directionMm));
  return {};
}

Result<void> XrayScene::moveCursorDepth(int frameIndex, double mm, Cursor3D& cursor) const {
  const XrayFrame& f = frames_.at(frameIndex);
  auto now = projectPoint(geometry_, f.thetaLeftDeg, scannerFromWorld(cursor.world()));
  if (!now) return std::unexpected(now.error());
  const FanRay ray = backProject(geometry_, f.thetaLeftDeg, now->pixel);
  const glm::dvec3 moved = scannerFromWorld(cursor.world()) + mm * ray.directionMm;
  if (auto ok = projectPoint(geometry_, f.thetaLeftDeg, moved); !ok)
    return std::unexpected(ok.error());
  cursor.setWorld(worldFromScanner(moved));
  return {};
}

}  // namespace dc::viewer
