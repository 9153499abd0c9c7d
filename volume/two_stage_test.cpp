// Seed 000's two-stage rendering (eq. 7): the base + supplemental result equals a single pass
// to float rounding for every partial storage factor and at the edges of the region.
#include "volume/two_stage.h"

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "volume/seed000_test_scene.h"

namespace dc::volume {
namespace {

using testing::contextTf;
using testing::faceOnCamera;
using testing::focusTf;
using testing::maxDiff;
using testing::shellVolume;

struct Scene {
  Volume volume = shellVolume(32);
  RayCaster caster{volume, contextTf(), 2};
  FocusContext technique{volume, contextTf(), focusTf(), 0.0};
  RenderSettings settings;
  Camera camera = faceOnCamera(volume, 40);
  Scene() {
    settings.sampleStep = 1.0;
    settings.threads = 2;
  }
};

struct Outcome {
  double maxDiff;
  SupplementalStats stats;
  Image image;
};

Outcome twoStageAgainstSingle(const Scene& s, const RoiParams& p, int n, const Camera& cam) {
  const TwoStageRenderer r(s.caster, s.technique, s.settings);
  const auto roi = DoubleConeRoi::forCamera(p, s.volume, cam);
  const auto base = r.base(cam, n, static_cast<float>(p.l));
  EXPECT_TRUE(base) << base.error().str();
  SupplementalStats st;
  auto two = r.supplemental(*base, cam, roi, &st);
  EXPECT_TRUE(two) << two.error().str();
  const Image one = *r.singlePass(cam, roi);
  return {maxDiff(*two, one), st, std::move(*two)};
}

// C_L + T_L·(C_R + T_R·C_T) over stored positions equals the single pass for n = 1, 4, 16
// and for a blended range [l, h], while taking far fewer samples.
TEST(TwoStage, EqualsSinglePassForEveryStorageFactor) {
  const Scene s;
  RoiParams p;
  p.r0 = p.a0 = 0.3;
  p.centre = {0.45, 0.55, 0.5};
  for (int n : {1, 4, 16}) {
    for (auto [l, h] : {std::pair{0.0, 1.0}, std::pair{0.016, 0.5}}) {
      p.l = l;
      p.h = h;
      const Outcome o = twoStageAgainstSingle(s, p, n, s.camera);
      EXPECT_LT(o.maxDiff, 1e-5) << "n " << n << " l " << l;
      EXPECT_GT(o.stats.samples, 0);
      EXPECT_LT(o.stats.samples, o.stats.totalSamples / 4);
      EXPECT_GE(o.stats.samples, o.stats.roiSamples);
    }
  }
}

// Larger n widens the supplemental stretch (Table 1's rows) but never below the region.
TEST(TwoStage, WideningGrowsWithStorageFactor) {
  const Scene s;
  const TwoStageRenderer r(s.caster, s.technique, s.settings);
  RoiParams p;
  const auto roi = DoubleConeRoi::forCamera(p, s.volume, s.camera);
  const auto one = r.countSupplemental(s.camera, roi, 1);
  const auto four = r.countSupplemental(s.camera, roi, 4);
  const auto sixteen = r.countSupplemental(s.camera, roi, 16);
  ASSERT_TRUE(one && four && sixteen);
  EXPECT_EQ(one->samples, one->roiSamples);
  EXPECT_LT(one->samples, four->samples);
  EXPECT_LT(four->samples, sixteen->samples);
  EXPECT_EQ(one->totalSamples, sixteen->totalSamples);
  EXPECT_EQ(widenToStored(5, 9, 40, 4), std::pair(4, 12));
  EXPECT_EQ(widenToStored(5, 39, 39, 4), std::pair(4, 39));  // the ray's end is stored
  EXPECT_EQ(widenToStored(3, 3, 39, 4), std::pair(0, 0));
}

// The base stores ⌈count/n⌉ + 1 positions per ray: storage falls with n.
TEST(TwoStage, StorageFollowsPartialStorageFactor) {
  const Scene s;
  const TwoStageRenderer r(s.caster, s.technique, s.settings);
  const auto b1 = r.base(s.camera, 1, 0.0f);
  const auto b4 = r.base(s.camera, 4, 0.0f);
  ASSERT_TRUE(b1 && b4);
  std::int64_t positions = 0;
  for (int c : b4->count) positions += storedPositions(c, 4);
  EXPECT_EQ(static_cast<std::int64_t>(b4->leading.size()), positions);
  EXPECT_GT(b1->bytes(), 3 * b4->bytes());
  EXPECT_EQ(storedPositions(8, 4), 3);
  EXPECT_EQ(storedPositions(9, 4), 4);
  EXPECT_EQ(storedPositions(0, 4), 0);
}

// Edges: the region outside the volume (nothing re-marched, the base image), larger than the
// volume (whole rays), touching the rays' first or last samples, n longer than any ray, r0 or
// a0 at 0, l = h, and a camera inside the region: all equal the single pass.
TEST(TwoStage, EdgeCasesEqualSinglePass) {
  const Scene s;
  RoiParams outside;
  outside.centre = {2.5, 0.5, 0.5};
  Outcome o = twoStageAgainstSingle(s, outside, 4, s.camera);
  EXPECT_LT(o.maxDiff, 1e-6);
  EXPECT_EQ(o.stats.samples, 0);

  RoiParams huge;
  huge.r0 = huge.a0 = 8.0;
  o = twoStageAgainstSingle(s, huge, 4, s.camera);
  EXPECT_LT(o.maxDiff, 1e-5);
  EXPECT_EQ(o.stats.samples, o.stats.totalSamples);

  for (double z : {1.0, 0.0}) {  // centred on the front face (z = 1 faces the eye), the back
    RoiParams face;
    face.centre = {0.5, 0.5, z};
    face.r0 = face.a0 = 0.2;
    o = twoStageAgainstSingle(s, face, 4, s.camera);
    EXPECT_LT(o.maxDiff, 1e-5) << z;
    EXPECT_GT(o.stats.samples, 0) << z;
  }

  RoiParams p;
  o = twoStageAgainstSingle(s, p, 100000, s.camera);
  EXPECT_LT(o.maxDiff, 1e-5);
  {
    const TwoStageRenderer r(s.caster, s.technique, s.settings);
    const auto roi = DoubleConeRoi::forCamera(p, s.volume, s.camera);
    const auto byRay = r.countSupplemental(s.camera, roi, 1 << 30);  // every touched ray whole
    ASSERT_TRUE(byRay);
    EXPECT_EQ(o.stats.samples, byRay->samples);
    EXPECT_GT(o.stats.samples, r.countSupplemental(s.camera, roi, 16)->samples);
  }

  for (auto zero : {&RoiParams::r0, &RoiParams::a0}) {
    RoiParams q;
    q.*zero = 0.0;
    o = twoStageAgainstSingle(s, q, 4, s.camera);
    EXPECT_LT(o.maxDiff, 1e-6);
    EXPECT_EQ(o.stats.samples, 0);
  }
  RoiParams flat;
  flat.l = flat.h = 0.3;
  o = twoStageAgainstSingle(s, flat, 4, s.camera);
  EXPECT_LT(o.maxDiff, 1e-6);
  EXPECT_EQ(o.stats.samples, 0);

  const glm::dvec3 c(15.5, 15.5, 15.5);
  const Camera inside = Camera::lookAt(c + glm::dvec3(2, 1, 6), c, {0, 1, 0}, 60, 24, 24, 0.5, 200);
  RoiParams around;
  around.r0 = around.a0 = 0.5;  // 16 voxels: the eye, 6.4 from the centre, is inside
  o = twoStageAgainstSingle(s, around, 4, inside);
  EXPECT_LT(o.maxDiff, 1e-5);
  EXPECT_GT(o.stats.samples, 0);
}

// The supplemental pass casts only the region's screen footprint and leaves the rest of the
// image the base image: equal to the single pass for a centred region (a small footprint), a
// region partly off-screen, one containing the camera (the whole image) and one outside the
// volume (nothing cast).
TEST(TwoStage, FootprintRestrictedPassEqualsSinglePass) {
  const Scene s;
  const TwoStageRenderer r(s.caster, s.technique, s.settings);
  const auto base = r.base(s.camera, 4, 0.0f);
  ASSERT_TRUE(base);
  const Image plain = r.baseImage(*base);
  const PixelRect whole{0, 0, s.camera.width, s.camera.height};
  const auto check = [&](const Camera& cam, const BaseComponents& b, const RoiParams& p) {
    const auto roi = DoubleConeRoi::forCamera(p, s.volume, cam);
    Image out = r.baseImage(b);
    SupplementalStats st;
    const auto rect = r.supplementalInto(b, cam, roi, out, &st);
    EXPECT_TRUE(rect) << rect.error().str();
    const Image one = *r.singlePass(cam, roi);
    EXPECT_LT(maxDiff(out, one), 1e-5);
    EXPECT_LE(st.rays, rect->area());
    return std::pair(*rect, st);
  };
  RoiParams centred;
  centred.r0 = centred.a0 = 0.15;
  auto [rect, st] = check(s.camera, *base, centred);
  EXPECT_GT(st.rays, 0);
  EXPECT_LT(rect.area(), whole.area() / 3);
  // Outside the footprint the image is the base's, pixel for pixel.
  const auto roi = DoubleConeRoi::forCamera(centred, s.volume, s.camera);
  const Image two = *r.supplemental(*base, s.camera, roi);
  for (int y = 0; y < two.height; ++y)
    for (int x = 0; x < two.width; ++x)
      if (!rect.contains(x, y)) {
        for (int c = 0; c < 4; ++c) ASSERT_EQ(two.at(x, y, c), plain.at(x, y, c));
      }

  RoiParams edge;  // centred on the volume's right face: half the region off-screen
  edge.centre = {1.0, 0.5, 0.6};
  edge.r0 = edge.a0 = 0.3;
  std::tie(rect, st) = check(s.camera, *base, edge);
  EXPECT_EQ(rect.x1, whole.x1);
  EXPECT_GT(rect.x0, 0);
  EXPECT_GT(st.rays, 0);

  RoiParams outside;
  outside.centre = {0.5, 0.5, 1.5};  // between the volume and the eye, clear of both
  outside.r0 = outside.a0 = 0.2;
  std::tie(rect, st) = check(s.camera, *base, outside);
  EXPECT_FALSE(rect.empty());
  EXPECT_EQ(st.samples, 0);
  outside.centre = {0.5, 9.0, 0.5};  // above the image
  std::tie(rect, st) = check(s.camera, *base, outside);
  EXPECT_TRUE(rect.empty());

  const glm::dvec3 c(15.5, 15.5, 15.5);
  const Camera inside = Camera::lookAt(c + glm::dvec3(2, 1, 6), c, {0, 1, 0}, 60, 24, 24, 0.5, 200);
  const auto insideBase = r.base(inside, 4, 0.0f);
  ASSERT_TRUE(insideBase);
  RoiParams around;
  around.r0 = around.a0 = 0.5;
  std::tie(rect, st) = check(inside, *insideBase, around);
  EXPECT_EQ(rect, (PixelRect{0, 0, 24, 24}));
}

// A base from another camera or another l is refused rather than combined.
TEST(TwoStage, RefusesAMismatchedBase) {
  const Scene s;
  const TwoStageRenderer r(s.caster, s.technique, s.settings);
  const auto b = r.base(s.camera, 4, 0.0f);
  ASSERT_TRUE(b);
  const auto roi = DoubleConeRoi::forCamera({}, s.volume, s.camera);
  Camera other = faceOnCamera(s.volume, 20);
  EXPECT_FALSE(r.supplemental(*b, other, roi));
  RoiParams p;
  p.l = 0.2;
  EXPECT_FALSE(r.supplemental(*b, s.camera, DoubleConeRoi::forCamera(p, s.volume, s.camera)));
  other = s.camera;
  other.cameraFromWorld = glm::translate(other.cameraFromWorld, glm::dvec3(3, 0, 0));
  EXPECT_FALSE(r.supplemental(*b, other, roi));
  EXPECT_FALSE(r.base(s.camera, 0, 0.0f));
}

}  // namespace
}  // namespace dc::volume
