// The stereo rig and the motion cue around an anatomical view: the scene is placed in the
// view's frame, and rocking turns it about the view's vertical axis.
#include <cmath>

#include <gtest/gtest.h>

#include "viewer/stereo_camera.h"
#include "volume/patient_frame.h"

namespace dc::viewer {
namespace {

using volume::AnatomicalView;

const EyeViewport kViewport{512, 512, 256.0, 256.0};
const std::array<glm::dvec3, 2> kBox{glm::dvec3(-80, -100, -120), glm::dvec3(80, 100, 120)};

// A world direction in display space (x right, y up, z into the screen) for the placement.
glm::dvec3 displayDirection(const glm::dmat4& displayFromWorld, const glm::dvec3& w) {
  return glm::normalize(glm::dvec3(displayFromWorld * glm::dvec4(w, 0.0)));
}

TEST(ViewRotation, AnteriorViewPlacesThePatientUprightFacingTheViewer) {
  // RAS world, anterior view: superior is display up, the patient's right is display left and
  // anterior comes out of the screen (display −z).
  const glm::dmat3 r = volume::viewFromPatient(AnatomicalView::kAnterior);
  const glm::dmat4 m = fitSceneToDisplay(kBox, kViewport, 0, 0, 0, 0.8, 0, r);
  EXPECT_GT(displayDirection(m, {0, 0, 1}).y, 0.999);
  EXPECT_LT(displayDirection(m, {1, 0, 0}).x, -0.999);
  EXPECT_LT(displayDirection(m, {0, 1, 0}).z, -0.999);
  // The box stays centred on the screen whatever the rotation.
  EXPECT_NEAR(glm::length(glm::dvec3(m * glm::dvec4(0, 0, 0, 1))), 0.0, 1e-9);
}

TEST(ViewRotation, RockingTurnsAboutTheHeadsLongAxis) {
  // With the motion cue's spin, superior stays display up in every upright view while the
  // face turns away from the viewer's axis.
  for (AnatomicalView v : {AnatomicalView::kAnterior, AnatomicalView::kPosterior,
                           AnatomicalView::kLeft, AnatomicalView::kRight}) {
    const glm::dmat3 r = volume::viewFromPatient(v);
    for (double spin : {-15.0, 0.0, 15.0}) {
      const glm::dmat4 m = fitSceneToDisplay(kBox, kViewport, 0, 0, spin, 0.8, 0, r);
      EXPECT_GT(displayDirection(m, {0, 0, 1}).y, 0.999) << static_cast<int>(v) << " " << spin;
    }
    const glm::dmat4 turned = fitSceneToDisplay(kBox, kViewport, 0, 0, 15, 0.8, 0, r);
    const glm::dvec3 towardsViewer = glm::transpose(r) * glm::dvec3(0, 0, 1);
    EXPECT_NEAR(-displayDirection(turned, towardsViewer).z, std::cos(glm::radians(15.0)), 1e-9);
  }
}

TEST(ViewRotation, AzimuthAndElevationAreOffsetsFromTheView) {
  // From the anterior view, azimuth 90 looks from the patient's left (the patient's left side
  // faces the viewer) and elevation 90 looks down from above; superior stays up at azimuth 90.
  const glm::dmat3 r = volume::viewFromPatient(AnatomicalView::kAnterior);
  const glm::dmat4 side = fitSceneToDisplay(kBox, kViewport, 90, 0, 0, 0.8, 0, r);
  EXPECT_LT(displayDirection(side, {-1, 0, 0}).z, -0.999);
  EXPECT_GT(displayDirection(side, {0, 0, 1}).y, 0.999);
  const glm::dmat4 top = fitSceneToDisplay(kBox, kViewport, 0, 90, 0, 0.8, 0, r);
  EXPECT_LT(displayDirection(top, {0, 0, 1}).z, -0.999);
}

}  // namespace
}  // namespace dc::viewer
