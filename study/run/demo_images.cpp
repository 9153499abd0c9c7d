#include "study/run/demo_images.h"

#include <cmath>
#include <filesystem>

#include "study/run/render_view.h"
#include "volume/image.h"
#include "volume/raycaster.h"
#include "xray/drr.h"

namespace dc::study {
using namespace dc::volume;
using namespace dc::xray;
namespace {

std::string file(const std::string& dir, const char* name) {
  return (std::filesystem::path(dir) / name).string();
}

// One eye of an off-axis pair: the centre camera moved by alpha·t/2 along its x axis, looking
// parallel, its frustum shifted so that the plane through the target keeps zero parallax.
Camera offAxisEye(const Camera& centre, const glm::dvec3& target, double eyeSep, double alpha) {
  const glm::dmat4& m = centre.cameraFromWorld;
  const glm::dvec3 right(m[0][0], m[1][0], m[2][0]);
  const glm::dvec3 up(m[0][1], m[1][1], m[2][1]);
  const glm::dvec3 eye = centre.eyeWorld();
  const double d = glm::length(target - eye);
  const glm::dvec3 shift = alpha * 0.5 * eyeSep * right;
  Camera c = centre;
  c.cameraFromWorld =
      Camera::lookAt(eye + shift, target + shift, up, 30.0, centre.width, centre.height, 1.0, 2.0)
          .cameraFromWorld;
  // Near and far of the centre camera, read back from its perspective matrix.
  const glm::dmat4& p = centre.clipFromCamera;
  const double nearDist = p[3][2] / (p[2][2] - 1.0), farDist = p[3][2] / (p[2][2] + 1.0);
  const double top = nearDist / p[1][1], halfWidth = nearDist / p[0][0];
  const double frustumShift = -alpha * 0.5 * eyeSep * nearDist / d;  // seed 004 eq. 8
  c.clipFromCamera = Camera::frustum(-halfWidth + frustumShift, halfWidth + frustumShift, -top, top,
                                     nearDist, farDist);
  return c;
}

}  // namespace

Result<void> writeXrayStereoPair(const Volume& volume, const XraySettings& xray, int widthPx,
                                 const std::string& dir) {
  auto g = fitGeometryToVolume(volume, ScannerGeometry::statscan(), widthPx);
  if (!g) return std::unexpected(g.error());
  auto drr = DrrRenderer::create(volume, *g, DrrOptions{});
  if (!drr) return std::unexpected(drr.error());
  const std::pair<const char*, double> eyes[] = {{"xray_left.png", 0.0},
                                                 {"xray_right.png", xray.stereoAngleDeg}};
  for (const auto& [name, theta] : eyes) {
    const Image radiograph =
        radiographFromLineIntegral(drr->render(theta), RadiographMode::kAttenuation);
    if (auto w = writeImage(file(dir, name), radiograph, PixelDepth::kU8); !w) return w;
  }
  return {};
}

Result<void> writeVolumeStereoPair(const Volume& volume, const std::string& source, int sizePx,
                                   const std::string& dir) {
  cli::RenderOptions o;
  o.source = source;
  o.width = o.height = sizePx;
  o.azimuth = 0.0;
  o.elevation = 0.0;
  auto view = cli::buildRenderView(o, volume);
  if (!view) return std::unexpected(view.error());
  const auto box = volume.worldBounds();
  const glm::dvec3 target = 0.5 * (box[0] + box[1]);
  const double d = glm::length(target - view->camera.eyeWorld());
  const double eyeSep = 0.028 * d;
  RayCaster caster(volume, view->tf);
  const std::pair<const char*, double> eyes[] = {{"volume_left.png", -1.0},
                                                 {"volume_right.png", 1.0}};
  for (const auto& [name, alpha] : eyes) {
    auto img = caster.render(offAxisEye(view->camera, target, eyeSep, alpha), view->settings);
    if (!img) return std::unexpected(img.error());
    if (auto w = writeImage(file(dir, name), *img, PixelDepth::kU8); !w) return w;
  }
  return {};
}

}  // namespace dc::study
