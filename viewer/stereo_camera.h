// Stereo camera rigs on a physical display (seed 004 §4.2): off-axis (parallel eyes, shifted
// frusta), on-axis (translate, symmetric projection, pan the image) and toe-in (eyes orbit
// a convergence point). Each eye becomes a dc::Camera, so any renderer draws it.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>

#include <glm/glm.hpp>

#include "viewer/display_profile.h"
#include "viewer/parallax.h"
#include "volume/base/enum_names.h"
#include "volume/base/result.h"
#include "volume/camera.h"

namespace dc::viewer {

enum class CameraModel { kOffAxis, kOnAxis, kToeIn };
inline constexpr EnumNames<CameraModel, 3> kCameraModelNames{{
    {CameraModel::kOffAxis, "off-axis"},
    {CameraModel::kOnAxis, "on-axis"},
    {CameraModel::kToeIn, "toe-in"},
}};
[[nodiscard]] std::string_view toString(CameraModel m);
[[nodiscard]] std::optional<CameraModel> parseCameraModel(std::string_view s);

inline constexpr double kDefaultParallaxBudgetDeg = 1.5;  // seed 004 §4.2, β

struct StereoRigParams {
  EyeViewport viewport;
  double viewingDistanceMm = 600;
  CameraModel model = CameraModel::kOffAxis;
  std::optional<double> eyeSeparationMm;  // given; otherwise from the budget (eq. 21)
  bool separationIsFallback = false;      // a given separation came from the 0.028·d rule
  double budgetDeg = kDefaultParallaxBudgetDeg;
  glm::dmat4 displayFromWorld{1.0};  // where the scene sits in display space (mm)
  std::array<glm::dvec3, 2> sceneBoundsWorld{glm::dvec3(0), glm::dvec3(0)};
  double convergenceZMm = 0;  // toe-in: R on the z axis (0 = on the screen plane)
};

// Largest crossed (in front, ≤ 0) and uncrossed (behind, ≥ 0) screen parallax of a scene.
struct ParallaxReport {
  double crossedMm = 0, uncrossedMm = 0;
  double crossedDeg = 0, uncrossedDeg = 0;
  double crossedPx = 0, uncrossedPx = 0;
  double maxVerticalMm = 0;  // toe-in only
  double budgetDeg = kDefaultParallaxBudgetDeg;
  bool overBudget = false;
  [[nodiscard]] std::string summary() const;  // one line; names the budget when over it
};

class StereoRig {
 public:
  // Fails when the scene reaches the eyes, the budget cannot be met, or the numbers are bad.
  [[nodiscard]] static Result<StereoRig> create(const StereoRigParams& p);

  [[nodiscard]] volume::Camera eyeCamera(Eye eye) const;
  // The camera an eye's image is rendered with: eyeCamera(eye), except on-axis, where the
  // symmetric frustum is widened by |pan| pixels on each side so that panning loses nothing;
  // the eye's image is then columns [renderMarginPixels, + width) of that render, which equals
  // the off-axis eye's image up to the pan's rounding to whole pixels.
  [[nodiscard]] volume::Camera renderCamera(Eye eye) const;
  [[nodiscard]] int renderMarginPixels(Eye eye) const;
  // The widest on-axis render (eye width + 2·|pan|) a rig may ask for; a pan needing more is
  // refused when the rig is created.
  static constexpr int kMaxRenderWidthPx = 16384;
  // On-axis: the whole-pixel pan (α·t/2 on screen) applied to the eye's image; 0 otherwise.
  [[nodiscard]] int panPixels(Eye eye) const;
  [[nodiscard]] double exactPanPixels(Eye eye) const;
  // Final image position (pixels, pan included) and camera depth of a world point.
  [[nodiscard]] glm::dvec3 project(Eye eye, const glm::dvec3& world) const;
  // Screen position in display millimetres (x right, y up from the centre) of a pixel.
  [[nodiscard]] glm::dvec2 screenMmFromPixel(const glm::dvec2& px) const;

  [[nodiscard]] ParallaxReport parallaxReport() const;
  // Closed-form parallax (mm) of a world point under this rig's model.
  [[nodiscard]] glm::dvec2 closedFormParallaxMm(const glm::dvec3& world) const;

  [[nodiscard]] double eyeSeparationMm() const { return t_; }
  [[nodiscard]] bool usedFallbackSeparation() const { return fallback_; }
  [[nodiscard]] double toeAngleRad() const { return phi_; }
  [[nodiscard]] const StereoRigParams& params() const { return p_; }
  [[nodiscard]] double sceneNearZ() const { return zNear_; }
  [[nodiscard]] double sceneFarZ() const { return zFar_; }
  [[nodiscard]] glm::dvec3 displayFromWorld(const glm::dvec3& w) const;

 private:
  StereoRig() = default;
  [[nodiscard]] glm::dmat4 cameraFromDisplay(Eye eye) const;
  StereoRigParams p_;
  double t_ = 0, phi_ = 0, zNear_ = 0, zFar_ = 0, near_ = 1, far_ = 2;
  bool fallback_ = false;
};

// Places a world box in display space as seen from an orbit direction (azimuth about +y from
// +z, elevation, degrees) after rotating the scene by spinDeg about the box's vertical axis:
// its centre at the screen centre and depth zeroParallaxZ, uniformly scaled so that its
// bounding sphere spans `fill` of the smaller screen side. viewFromWorld (an anatomical view,
// volume/patient_frame.h) turns the world first, so the orbit and the spin are about the
// view's axes (the head's long axis stays vertical while the scene rocks).
[[nodiscard]] glm::dmat4 fitSceneToDisplay(const std::array<glm::dvec3, 2>& boundsWorld,
                                           const EyeViewport& viewport, double azimuthDeg,
                                           double elevationDeg, double spinDeg = 0,
                                           double fill = 0.8, double zeroParallaxZ = 0,
                                           const glm::dmat3& viewFromWorld = glm::dmat3(1.0));

}  // namespace dc::viewer
