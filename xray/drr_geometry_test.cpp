// The radiograph's geometry: square pixels at the centre of rotation (magnification across the
// fan corrected) and θ = 0 antero-posterior for a patient volume.
#include <cmath>

#include <gtest/gtest.h>

#include "volume/patient_frame.h"
#include "xray/drr.h"
#include "xray/lodox_projection.h"

namespace dc::xray {
using namespace dc::volume;
namespace {

// Air with dense spheres (HU 1000) of the given world centres and radii; 2 mm voxels, 80³,
// world origin at the first voxel's centre.
Volume spheres(const std::vector<std::pair<glm::dvec3, double>>& balls, bool patient) {
  Volume v = *Volume::allocate({80, 80, 80}, ScalarType::kI16);
  v.setSpacingOrigin(glm::dvec3(2.0));
  v.setPatientOriented(patient);
  v.setPhantom(!patient);
  auto vox = v.voxels<std::int16_t>();
  for (std::int64_t k = 0; k < 80; ++k)
    for (std::int64_t j = 0; j < 80; ++j)
      for (std::int64_t i = 0; i < 80; ++i) {
        const glm::dvec3 w(2.0 * i, 2.0 * j, 2.0 * k);
        std::int16_t value = -1000;
        for (const auto& [c, r] : balls)
          if (glm::length(w - c) <= r) value = 1000;
        vox[v.index(i, j, k)] = value;
      }
  return v;
}

// The box (columns, rows) of pixels above half the image's maximum and their centroid.
struct Blob {
  glm::dvec2 sizePx{0}, centroidPx{0};
};
Blob blobOf(const Image& img, const glm::ivec4& window) {
  float peak = 0;
  for (int y = window.y; y < window.w; ++y)
    for (int x = window.x; x < window.z; ++x) peak = std::max(peak, img.at(x, y, 0));
  int x0 = window.z, x1 = -1, y0 = window.w, y1 = -1;
  glm::dvec2 sum(0);
  double n = 0;
  for (int y = window.y; y < window.w; ++y)
    for (int x = window.x; x < window.z; ++x) {
      if (img.at(x, y, 0) < 0.5f * peak) continue;
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
      sum += glm::dvec2(x + 0.5, y + 0.5);
      n += 1;
    }
  return {{x1 - x0 + 1.0, y1 - y0 + 1.0}, n > 0 ? sum / n : glm::dvec2(-1)};
}

TEST(DrrGeometry, SquareAtCentreDemagnifiesTheScanStep) {
  // The scan step becomes the across-fan pitch times z_off / L_s; the fan beam is kept.
  const ScannerGeometry g = ScannerGeometry::statscan();
  const ScannerGeometry s = g.squareAtCentre();
  EXPECT_DOUBLE_EQ(s.pixelPitchYMm, g.pixelPitchXMm * 800.0 / 1300.0);
  EXPECT_DOUBLE_EQ(s.pixelPitchXMm, g.pixelPitchXMm);
  EXPECT_DOUBLE_EQ(s.sourceToDetectorMm, g.sourceToDetectorMm);
  EXPECT_NEAR(s.heightPx * s.pixelPitchYMm, g.scanLengthMm, s.pixelPitchYMm);
  EXPECT_TRUE(s.validate("test"));
}

TEST(DrrGeometry, SphereAtTheCentreOfRotationComesOutRound) {
  // A 30 mm-radius sphere at the volume centre (= C) is round on the fitted detector within 5 %
  // (it was 1.625 times wider than tall before the correction), at θ = 0 and 30°.
  const glm::dvec3 centre(79.0);  // the world box centre
  const Volume v = spheres({{centre, 30.0}}, false);
  auto g = fitGeometryToVolume(v, ScannerGeometry::statscan(), 200);
  ASSERT_TRUE(g) << g.error().str();
  auto r = DrrRenderer::create(v, *g, DrrOptions{});
  ASSERT_TRUE(r) << r.error().str();
  for (double theta : {0.0, 30.0}) {
    const Image img = r->render(theta);
    const Blob b = blobOf(img, {0, 0, img.width, img.height});
    ASSERT_GT(b.sizePx.x, 10) << theta;
    EXPECT_NEAR(b.sizePx.x / b.sizePx.y, 1.0, 0.05)
        << "theta " << theta << ": " << b.sizePx.x << " x " << b.sizePx.y << " px";
  }
}

TEST(DrrGeometry, MarkerProjectionLandsOnTheResampledBead) {
  // A bead off the centre projects (eq. 24–25 on the fitted geometry) onto its own image within
  // a pixel at two gantry angles, and the two projections triangulate back to it.
  const glm::dvec3 bead(110.0, 50.0, 100.0);
  const Volume v = spheres({{bead, 6.0}}, true);
  auto g = fitGeometryToVolume(v, ScannerGeometry::statscan(), 200);
  ASSERT_TRUE(g);
  const DrrOptions o;
  auto r = DrrRenderer::create(v, *g, o);
  ASSERT_TRUE(r);
  const glm::dvec3 beadScanner(scannerFromWorld(v, *g, o) * glm::dvec4(bead, 1.0));
  std::vector<View> views;
  for (double theta : {0.0, 20.0}) {
    auto p = projectPoint(*g, theta, beadScanner);
    ASSERT_TRUE(p);
    const Image img = r->render(theta);
    const glm::ivec2 c(p->pixel);
    const Blob b = blobOf(img, {std::max(0, c.x - 15), std::max(0, c.y - 25),
                                std::min(img.width, c.x + 15), std::min(img.height, c.y + 25)});
    EXPECT_NEAR(b.centroidPx.x, p->pixel.x, 1.0) << theta;
    EXPECT_NEAR(b.centroidPx.y, p->pixel.y, 1.0) << theta;
    views.push_back({theta, b.centroidPx});
  }
  auto t = triangulate(*g, views);
  ASSERT_TRUE(t) << t.error().str();
  EXPECT_LT(glm::length(t->pointMm - beadScanner), 2.0);
}

TEST(DrrGeometry, ThetaZeroIsAnteroPosteriorForAPatient) {
  // At θ = 0 a patient lies for an AP view: its right on the image's left, superior at the
  // top, anterior nearer the source; a phantom keeps its axes (x right, y down, z along the beam).
  const Volume patient = spheres({{glm::dvec3(79.0), 10.0}}, true);
  const ScannerGeometry g = ScannerGeometry::statscan();
  const glm::dmat4 toScanner = scannerFromWorld(patient, g, DrrOptions{});
  const glm::dvec3 c(toScanner * glm::dvec4(79.0, 79.0, 79.0, 1.0));
  const auto at = [&](const glm::dvec3& offset) {
    return glm::dvec3(toScanner * glm::dvec4(glm::dvec3(79.0) + offset, 1.0)) - c;
  };
  const auto projected = [&](const glm::dvec3& offset) {
    return projectPoint(g, 0.0, c + at(offset))->pixel - projectPoint(g, 0.0, c)->pixel;
  };
  EXPECT_LT(projected({10, 0, 0}).x, -1.0);  // the patient's right (RAS +x) on the left
  EXPECT_LT(projected({0, 0, 10}).y, -1.0);  // superior (+z) towards the top row
  EXPECT_LT(at({0, 10, 0}).z, -9.999);       // anterior (+y) nearer the source
  EXPECT_NEAR(glm::length(at({0, 10, 0})), 10.0, 1e-9);
  const Volume phantom = spheres({{glm::dvec3(79.0), 10.0}}, false);
  const glm::dmat4 same = scannerFromWorld(phantom, g, DrrOptions{});
  EXPECT_EQ(glm::dmat3(same), glm::dmat3(1.0));
}

TEST(DrrGeometry, AssumedOrientationFollowsTheDicomSliceConvention) {
  // A file without orientation is taken as DICOM-stored axial slices: +x is the patient's
  // left, so it lands on the image's right at θ = 0; +y is posterior, farther from the source.
  Volume raw = spheres({{glm::dvec3(79.0), 10.0}}, true);
  raw.setPatientOriented(false);
  raw.setPhantom(false);
  const glm::dmat3 r = scannerFromWorldRotation(raw);
  EXPECT_GT((r * glm::dvec3(1, 0, 0)).x, 0.99);
  EXPECT_GT((r * glm::dvec3(0, 1, 0)).z, 0.99);
  EXPECT_LT((r * glm::dvec3(0, 0, 1)).y, -0.99);
}

}  // namespace
}  // namespace dc::xray
