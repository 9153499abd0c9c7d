#include "volume/patient_frame.h"

#include <gtest/gtest.h>

namespace dc::volume {
namespace {

// Where a patient direction (RAS) appears in the view: x right, y up, z towards the viewer.
glm::dvec3 inView(AnatomicalView v, const glm::dvec3& ras) {
  return viewFromPatient(v) * ras;
}

TEST(PatientFrame, EveryViewIsARotation) {
  // Each view's matrix is orthonormal with determinant +1 (no mirror image).
  for (const auto& [view, name] : kAnatomicalViewNames) {
    const glm::dmat3 m = viewFromPatient(view);
    EXPECT_NEAR(glm::determinant(m), 1.0, 1e-12) << name;
    const glm::dmat3 i = m * glm::transpose(m);
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r) EXPECT_NEAR(i[c][r], c == r ? 1.0 : 0.0, 1e-12) << name;
  }
}

TEST(PatientFrame, ViewsShowThePatientAsRadiologistsDo) {
  // Anterior: superior up, the patient's right on the image's left, the face towards the viewer;
  // posterior: superior up, right on the right; lateral views upright, looking from that side;
  // axial views with anterior up.
  const glm::dvec3 R(1, 0, 0), A(0, 1, 0), S(0, 0, 1);
  EXPECT_EQ(inView(AnatomicalView::kAnterior, S), glm::dvec3(0, 1, 0));
  EXPECT_EQ(inView(AnatomicalView::kAnterior, R), glm::dvec3(-1, 0, 0));
  EXPECT_EQ(inView(AnatomicalView::kAnterior, A), glm::dvec3(0, 0, 1));
  EXPECT_EQ(inView(AnatomicalView::kPosterior, S), glm::dvec3(0, 1, 0));
  EXPECT_EQ(inView(AnatomicalView::kPosterior, R), glm::dvec3(1, 0, 0));
  EXPECT_EQ(inView(AnatomicalView::kPosterior, A), glm::dvec3(0, 0, -1));
  EXPECT_EQ(inView(AnatomicalView::kLeft, S), glm::dvec3(0, 1, 0));
  EXPECT_EQ(inView(AnatomicalView::kLeft, R), glm::dvec3(0, 0, -1));
  EXPECT_EQ(inView(AnatomicalView::kRight, S), glm::dvec3(0, 1, 0));
  EXPECT_EQ(inView(AnatomicalView::kRight, R), glm::dvec3(0, 0, 1));
  EXPECT_EQ(inView(AnatomicalView::kSuperior, A), glm::dvec3(0, 1, 0));
  EXPECT_EQ(inView(AnatomicalView::kSuperior, S), glm::dvec3(0, 0, 1));
  EXPECT_EQ(inView(AnatomicalView::kInferior, A), glm::dvec3(0, 1, 0));
  EXPECT_EQ(inView(AnatomicalView::kInferior, S), glm::dvec3(0, 0, -1));
  EXPECT_EQ(inView(AnatomicalView::kInferior, R), glm::dvec3(-1, 0, 0));
}

TEST(PatientFrame, UnorientedVolumesAssumeDicomAxialSlices) {
  // A volume without orientation has world +x = patient left, +y = posterior, +z = superior;
  // an oriented one is RAS already.
  Volume v = *Volume::allocate({2, 2, 2}, ScalarType::kU8);
  EXPECT_EQ(patientFromWorld(v) * glm::dvec3(1, 0, 0), glm::dvec3(-1, 0, 0));
  EXPECT_EQ(patientFromWorld(v) * glm::dvec3(0, 1, 0), glm::dvec3(0, -1, 0));
  EXPECT_EQ(patientFromWorld(v) * glm::dvec3(0, 0, 1), glm::dvec3(0, 0, 1));
  v.setPatientOriented(true);
  EXPECT_EQ(patientFromWorld(v), glm::dmat3(1.0));
  EXPECT_NE(assumedOrientationNote("CThead").find("CThead: no patient orientation in the file"),
            std::string::npos);
}

TEST(PatientFrame, OrbitCameraInViewLooksFromTheView) {
  // From the anterior view the camera sits anterior of the target with superior up on the
  // image; the identity gives orbitCamera itself.
  Volume v = *Volume::allocate({2, 2, 2}, ScalarType::kU8);
  v.setPatientOriented(true);
  const glm::dvec3 target(10, 20, 30);
  const Camera c =
      orbitCameraInView(viewFromWorld(v, AnatomicalView::kAnterior), target, 100, 0, 0, 30, 64, 64);
  const glm::dvec3 eye = c.eyeWorld();
  EXPECT_NEAR(eye.y - target.y, 100.0, 1e-9);
  EXPECT_LT(c.pixelFromWorld(target + glm::dvec3(0, 0, 10)).y, 31.0);  // superior: top
  EXPECT_LT(c.pixelFromWorld(target + glm::dvec3(10, 0, 0)).x, 31.0);  // right: left side
  const Camera plain = orbitCameraInView(glm::dmat3(1.0), target, 100, 30, 15, 30, 64, 64);
  const Camera orbit = orbitCamera(target, 100, 30, 15, 30, 64, 64);
  EXPECT_EQ(plain.cameraFromWorld, orbit.cameraFromWorld);
}

}  // namespace
}  // namespace dc::volume
