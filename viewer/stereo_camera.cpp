#include "viewer/stereo_camera.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/gtc/matrix_transform.hpp>

#include "volume/base/format.h"

namespace dc::viewer {
using namespace dc::volume;
namespace {

std::array<glm::dvec3, 8> corners(const std::array<glm::dvec3, 2>& b) {
  std::array<glm::dvec3, 8> out;
  for (int i = 0; i < 8; ++i) {
    out[i] = glm::dvec3(i & 1 ? b[1].x : b[0].x, i & 2 ? b[1].y : b[0].y, i & 4 ? b[1].z : b[0].z);
  }
  return out;
}

}  // namespace

std::string_view toString(CameraModel m) {
  return toName(kCameraModelNames, m);
}

std::optional<CameraModel> parseCameraModel(std::string_view s) {
  return parseName(kCameraModelNames, s);
}

std::string ParallaxReport::summary() const {
  std::string s =
      strf("parallax: crossed %.2f mm (%.3f deg, %.1f px), uncrossed %.2f mm (%.3f deg, %.1f px)",
           crossedMm, crossedDeg, crossedPx, uncrossedMm, uncrossedDeg, uncrossedPx);
  if (maxVerticalMm > 0) s += strf(", vertical up to %.3f mm", maxVerticalMm);
  s += strf("; budget %.2f deg", budgetDeg);
  if (overBudget) s += " -- warning: over the parallax budget";
  return s;
}

Result<StereoRig> StereoRig::create(const StereoRigParams& p) {
  const auto& v = p.viewport;
  if (v.widthPx < 1 || v.heightPx < 1 || !(v.widthMm > 0) || !(v.heightMm > 0)) {
    return badInput("stereo camera", "the eye viewport must have a positive size");
  }
  const double d = p.viewingDistanceMm;
  if (!(d > 0) || !std::isfinite(d)) {
    return badInput("stereo camera", "the viewing distance must be a positive number");
  }
  StereoRig rig;
  rig.p_ = p;
  rig.zNear_ = std::numeric_limits<double>::infinity();
  rig.zFar_ = -rig.zNear_;
  for (const auto& c : corners(p.sceneBoundsWorld)) {
    const double z = rig.displayFromWorld(c).z;
    rig.zNear_ = std::min(rig.zNear_, z);
    rig.zFar_ = std::max(rig.zFar_, z);
  }
  if (rig.zNear_ <= -d) {
    return badInput("stereo camera",
                    strf("the scene reaches the viewer's eyes (nearest point %.4g mm in front "
                         "of a screen %.4g mm away)",
                         -rig.zNear_, d));
  }
  if (p.eyeSeparationMm) {
    rig.t_ = *p.eyeSeparationMm;
    rig.fallback_ = p.separationIsFallback;
    if (!(rig.t_ >= 0) || !std::isfinite(rig.t_)) {
      return badUsage(strf("eye separation must be a number >= 0 (got %g)", rig.t_));
    }
  } else {
    auto t = eyeSeparationForBudget(rig.zNear_, rig.zFar_, d, p.budgetDeg);
    if (!t) return std::unexpected(t.error());
    rig.t_ = t->mm;
    rig.fallback_ = t->fallback;
  }
  if (p.model == CameraModel::kToeIn) {
    auto phi = toeInAngle(rig.t_, d, p.convergenceZMm);
    if (!phi) return std::unexpected(phi.error());
    rig.phi_ = *phi;
  }
  if (p.model == CameraModel::kOnAxis) {
    const int pan = std::abs(rig.panPixels(Eye::kRight));
    if (static_cast<double>(v.widthPx) + 2.0 * pan > kMaxRenderWidthPx) {
      return badUsage(strf(
          "on-axis camera: the pan of %d px (t/2 = %.4g mm) needs a %.0f px wide render per eye, "
          "over %d; use --camera off-axis or a smaller eye separation",
          pan, rig.t_ / 2, static_cast<double>(v.widthPx) + 2.0 * pan, kMaxRenderWidthPx));
    }
  }
  rig.near_ = std::max(1e-3 * d, 0.5 * (d + rig.zNear_));
  rig.far_ = std::max(rig.near_ * 2, 2 * (d + rig.zFar_) + 1);
  return rig;
}

glm::dvec3 StereoRig::displayFromWorld(const glm::dvec3& w) const {
  return glm::dvec3(p_.displayFromWorld * glm::dvec4(w, 1.0));
}

glm::dmat4 StereoRig::cameraFromDisplay(Eye eye) const {
  const double alpha = eyeSign(eye), d = p_.viewingDistanceMm;
  if (p_.model != CameraModel::kToeIn || eye == Eye::kCentre) {
    // Eye at (α·t/2, 0, −d) looking along +z; camera space looks down −z.
    return glm::scale(glm::dmat4(1.0), glm::dvec3(1, 1, -1)) *
           glm::translate(glm::dmat4(1.0), glm::dvec3(-alpha * t_ / 2, 0, d));
  }
  // Toe-in: the eye orbits R by ψ = α·φ/2 and looks at R.
  const double psi = alpha * phi_ / 2, r = d + p_.convergenceZMm;
  const glm::dvec3 centre(r * std::sin(psi), 0, p_.convergenceZMm - r * std::cos(psi));
  const glm::dvec3 right(std::cos(psi), 0, std::sin(psi)), up(0, 1, 0);
  const glm::dvec3 forward(-std::sin(psi), 0, std::cos(psi));
  glm::dmat4 m(1.0);
  for (int c = 0; c < 3; ++c) {
    m[c][0] = right[c];
    m[c][1] = up[c];
    m[c][2] = -forward[c];
  }
  m[3][0] = -glm::dot(right, centre);
  m[3][1] = -glm::dot(up, centre);
  m[3][2] = glm::dot(forward, centre);
  return m;
}

Camera StereoRig::eyeCamera(Eye eye) const {
  Camera cam;
  cam.width = p_.viewport.widthPx;
  cam.height = p_.viewport.heightPx;
  cam.cameraFromWorld = cameraFromDisplay(eye) * p_.displayFromWorld;
  const double d = p_.viewingDistanceMm, k = near_ / d;
  const double halfW = p_.viewport.widthMm / 2, halfH = p_.viewport.heightMm / 2;
  // Off-axis: the frustum through the physical screen window from an eye shifted by α·t/2.
  const double shift = p_.model == CameraModel::kOffAxis ? eyeSign(eye) * t_ / 2 : 0.0;
  cam.clipFromCamera = Camera::frustum((-halfW - shift) * k, (halfW - shift) * k, -halfH * k,
                                       halfH * k, near_, far_);
  return cam;
}

Camera StereoRig::renderCamera(Eye eye) const {
  const int margin = std::abs(panPixels(eye));
  if (p_.model != CameraModel::kOnAxis || margin == 0) return eyeCamera(eye);
  Camera cam = eyeCamera(eye);
  cam.width += 2 * margin;
  // The same symmetric frustum and pixel size, |pan| pixels wider on each side.
  const double d = p_.viewingDistanceMm, k = near_ / d;
  const double halfW = p_.viewport.widthMm / 2 + margin / p_.viewport.pixelsPerMm();
  const double halfH = p_.viewport.heightMm / 2;
  cam.clipFromCamera = Camera::frustum(-halfW * k, halfW * k, -halfH * k, halfH * k, near_, far_);
  return cam;
}

int StereoRig::renderMarginPixels(Eye eye) const {
  if (p_.model != CameraModel::kOnAxis) return 0;
  // Eye pixel x shows the symmetric image at x − pan, which is render column x − pan + |pan|.
  const int pan = panPixels(eye);
  return std::abs(pan) - pan;
}

double StereoRig::exactPanPixels(Eye eye) const {
  if (p_.model != CameraModel::kOnAxis) return 0.0;
  return eyeSign(eye) * t_ / 2 * p_.viewport.pixelsPerMm();  // seed 004 eq. 17, the pan
}

int StereoRig::panPixels(Eye eye) const {
  return static_cast<int>(std::lround(exactPanPixels(eye)));
}

glm::dvec3 StereoRig::project(Eye eye, const glm::dvec3& world) const {
  glm::dvec3 px = eyeCamera(eye).pixelFromWorld(world);
  px.x += panPixels(eye);
  return px;
}

glm::dvec2 StereoRig::screenMmFromPixel(const glm::dvec2& px) const {
  const auto& v = p_.viewport;
  return {px.x * v.widthMm / v.widthPx - v.widthMm / 2,
          v.heightMm / 2 - px.y * v.heightMm / v.heightPx};
}

glm::dvec2 StereoRig::closedFormParallaxMm(const glm::dvec3& world) const {
  const glm::dvec3 p = displayFromWorld(world);
  const double d = p_.viewingDistanceMm;
  if (p_.model == CameraModel::kToeIn) {
    const ToeInParallax tp = toeInParallax(p, d, phi_, p_.convergenceZMm);
    return {tp.horizontalMm, tp.verticalMm};
  }
  if (p_.model == CameraModel::kOnAxis) {
    return {onAxisScreenX(p, 1, d, t_) - onAxisScreenX(p, -1, d, t_), 0.0};
  }
  return {offAxisScreenX(p, 1, d, t_) - offAxisScreenX(p, -1, d, t_), 0.0};
}

ParallaxReport StereoRig::parallaxReport() const {
  ParallaxReport r;
  r.budgetDeg = p_.budgetDeg;
  const double d = p_.viewingDistanceMm, pxPerMm = p_.viewport.pixelsPerMm();
  for (const auto& c : corners(p_.sceneBoundsWorld)) {
    const glm::dvec2 h = closedFormParallaxMm(c);
    r.crossedMm = std::min(r.crossedMm, h.x);
    r.uncrossedMm = std::max(r.uncrossedMm, h.x);
    r.maxVerticalMm = std::max(r.maxVerticalMm, std::abs(h.y));
  }
  r.crossedDeg = parallaxDeg(r.crossedMm, d);
  r.uncrossedDeg = parallaxDeg(r.uncrossedMm, d);
  r.crossedPx = r.crossedMm * pxPerMm;
  r.uncrossedPx = r.uncrossedMm * pxPerMm;
  const double worst = std::max(-r.crossedDeg, r.uncrossedDeg);
  r.overBudget = worst > r.budgetDeg * (1 + 1e-9);
  return r;
}

glm::dmat4 fitSceneToDisplay(const std::array<glm::dvec3, 2>& boundsWorld,
                             const EyeViewport& viewport, double azimuthDeg, double elevationDeg,
                             double spinDeg, double fill, double zeroParallaxZ,
                             const glm::dmat3& viewFromWorld) {
  const glm::dvec3 centre = (boundsWorld[0] + boundsWorld[1]) * 0.5;
  const double radius = 0.5 * glm::length(boundsWorld[1] - boundsWorld[0]);
  const double scale =
      radius > 0 ? fill * std::min(viewport.widthMm, viewport.heightMm) / 2 / radius : 1.0;
  // The orbit camera's orientation (volume/camera.h), then camera space → display space.
  const Camera orbit = orbitCamera(centre, 1.0, azimuthDeg, elevationDeg, 30, 1, 1);
  glm::dmat4 rot = orbit.cameraFromWorld;
  rot[3] = glm::dvec4(0, 0, 0, 1);
  rot = rot * glm::dmat4(viewFromWorld);
  const glm::dmat4 flip = glm::scale(glm::dmat4(1.0), glm::dvec3(1, 1, -1));
  const glm::dmat4 spin = glm::rotate(glm::dmat4(1.0), glm::radians(spinDeg), glm::dvec3(0, 1, 0));
  return glm::translate(glm::dmat4(1.0), glm::dvec3(0, 0, zeroParallaxZ)) * spin *
         glm::scale(glm::dmat4(1.0), glm::dvec3(scale)) * flip * rot *
         glm::translate(glm::dmat4(1.0), -centre);
}

}  // namespace dc::viewer
