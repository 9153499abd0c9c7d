// The on-axis rig renders the content of the off-axis rig (seed 004 eq. 17: translate, a
// symmetric projection, pan the image): each eye is rendered |pan| pixels wider on both sides
// and the pan cuts its image out, so nothing is lost off the edge. With t/2 a whole number of
// pixels the pairs agree to rounding (RMSE ≤ 1e-4 per channel); with a fractional pan the
// rounding shifts an eye by at most half a pixel (RMSE ≤ 0.03 on the head phantom).
#include <cmath>

#include <gtest/gtest.h>

#include "viewer/eye_renderer.h"
#include "viewer/stereo_camera.h"
#include "viewer/stereo_pair.h"
#include "volume/phantom.h"
#include "volume/raycaster.h"

namespace dc::viewer {
using namespace dc::volume;
namespace {

double rmse(const Image& a, const Image& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    const double d = a.pixels[i] - b.pixels[i];
    s += d * d;
  }
  return std::sqrt(s / static_cast<double>(a.pixels.size()));
}

double colourMean(const Image& im) {
  double s = 0.0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x)
      for (int c = 0; c < 3; ++c) s += im.at(x, y, c);
  return s / (3.0 * im.width * im.height);
}

StereoRigParams rigParams(const Volume& v, CameraModel model, double t) {
  StereoRigParams p;
  p.viewport = {96, 96, 48.0, 48.0};  // 2 px per mm
  p.viewingDistanceMm = 600;
  p.model = model;
  p.eyeSeparationMm = t;
  p.sceneBoundsWorld = v.worldBounds();
  p.displayFromWorld = fitSceneToDisplay(p.sceneBoundsWorld, p.viewport, 20, 10);
  return p;
}

// On-axis and off-axis pairs of one scene agree, even with a pan wider than the eye image.
TEST(OnAxisPan, MatchesOffAxisPairs) {
  auto ph = makeHeadPhantom({32, 32, 32});
  ASSERT_TRUE(ph);
  const RayCaster caster(ph->volume, TransferFunction::preset("phantom-beads").value());
  const EyeRenderer renderer(caster, RenderSettings{});
  // t/2 = 20, 60 (pan 120 px > 96 px width) and 20.3 mm (a fractional pan of 40.6 px).
  for (const double t : {40.0, 120.0, 40.6}) {
    auto on = StereoRig::create(rigParams(ph->volume, CameraModel::kOnAxis, t));
    auto off = StereoRig::create(rigParams(ph->volume, CameraModel::kOffAxis, t));
    ASSERT_TRUE(on && off) << (on ? off.error().str() : on.error().str());
    auto a = renderStereoPair(renderer, *on, PairStrategy::kExact);
    auto b = renderStereoPair(renderer, *off, PairStrategy::kExact);
    ASSERT_TRUE(a && b);
    const bool whole = std::abs(on->exactPanPixels(Eye::kRight) -
                                std::round(on->exactPanPixels(Eye::kRight))) < 1e-9;
    const double tolerance = whole ? 1e-4 : 0.03;
    EXPECT_LE(rmse(a->left, b->left), tolerance) << "t " << t;
    EXPECT_LE(rmse(a->right, b->right), tolerance) << "t " << t;
    EXPECT_GT(colourMean(a->left), 0.01) << "t " << t;  // not an empty eye
    EXPECT_GT(colourMean(a->right), 0.01) << "t " << t;
    EXPECT_EQ(a->left.width, 96);
  }
}

// A pan whose widened render would pass the renderers' limit is refused, with the reason.
TEST(OnAxisPan, RefusesAPanThatCannotFit) {
  auto ph = makeHeadPhantom({16, 16, 16});
  ASSERT_TRUE(ph);
  auto rig = StereoRig::create(rigParams(ph->volume, CameraModel::kOnAxis, 9000.0));
  ASSERT_FALSE(rig);
  EXPECT_NE(rig.error().message.find("on-axis camera: the pan of 9000 px"), std::string::npos)
      << rig.error().message;
  EXPECT_TRUE(StereoRig::create(rigParams(ph->volume, CameraModel::kOffAxis, 9000.0)));
}

}  // namespace
}  // namespace dc::viewer
