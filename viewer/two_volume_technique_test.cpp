// The volume scene with a second co-registered volume: seed 000's dual modality in both eyes,
// and seed 003's visibility guidance with one opacity modulation for the whole sequence.
#include <gtest/gtest.h>

#include "viewer/volume_scene.h"
#include "volume/phantom.h"
#include "volume/tumour_phantom.h"

namespace dc::viewer {
using namespace dc::volume;
namespace {

VolumeSceneParams sceneParams(Cue cue) {
  VolumeSceneParams p;
  p.display = *builtinDisplayProfile("stereoscope");
  p.mode = OutputMode::kSideBySideFull;
  p.eyeWidthPx = p.eyeHeightPx = 48;
  p.render.sampleStep = 1.0;
  p.render.threads = 2;
  p.cue = cue;
  p.motion.amplitudeDeg = 15;
  p.motion.frames = 4;
  return p;
}

double wholeDiffSum(const Image& a, const Image& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) s += std::abs(a.pixels[i] - b.pixels[i]);
  return s;
}

double maxPixelDiff(const Image& a, const Image& b) {
  double m = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i)
    m = std::max(m, static_cast<double>(std::abs(a.pixels[i] - b.pixels[i])));
  return m;
}

struct Head {
  Volume head, pet;
};
Head headWithTumour() {
  auto ph = makeHeadPhantom({40, 40, 40});
  EXPECT_TRUE(ph);
  auto pet = makeTumourPet(ph->volume);
  EXPECT_TRUE(pet);
  return {std::move(ph->volume), std::move(*pet)};
}

TEST(TwoVolumeTechnique, DualShowsTheSecondModalityInBothEyes) {
  // Dual modality changes both eyes of every motion frame against plain DVR; without its second
  // volume the scene is refused with a message naming what is missing.
  const Head h = headWithTumour();
  auto tf = TransferFunction::preset("phantom");
  ASSERT_TRUE(tf);
  VolumeSceneParams plainP = sceneParams(Cue::kStereoMotion), dualP = plainP;
  dualP.technique.technique = Technique::kDual;
  dualP.technique.roi.r0 = dualP.technique.roi.a0 = 0.6;
  dualP.second = {&h.pet, "phantom:tumour", "phantom:head", std::nullopt};
  auto plain = VolumeScene::create(h.head, *tf, plainP);
  auto dual = VolumeScene::create(h.head, *tf, dualP);
  ASSERT_TRUE(plain && dual) << (plain ? dual.error().str() : plain.error().str());
  EXPECT_NE((*dual)->techniqueNote().find("dual"), std::string::npos);
  auto a = (*plain)->precompute(), b = (*dual)->precompute();
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->size(), b->size());
  ASSERT_GE(b->size(), 2u);
  for (std::size_t i = 0; i < a->size(); ++i) {
    EXPECT_GT(wholeDiffSum((*a)[i].left, (*b)[i].left), 0.5) << "frame " << i;
    EXPECT_GT(wholeDiffSum((*a)[i].right, (*b)[i].right), 0.5) << "frame " << i;
  }
  VolumeSceneParams none = dualP;
  none.second = {};
  auto refused = VolumeScene::create(h.head, *tf, none);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("second volume"), std::string::npos);
}

TEST(TwoVolumeTechnique, VisibilityModulatesOnceForTheWholeSequence) {
  // Every eye of every motion frame is the visibility-guided image with the factors found once
  // at the centre view of 0 deg: the same modulated transfer function in all views.
  const Head h = headWithTumour();
  auto tf = TransferFunction::preset("phantom");
  ASSERT_TRUE(tf);
  VolumeSceneParams p = sceneParams(Cue::kStereoMotion);
  p.technique.technique = Technique::kVisibility;
  VisibilityParams& v = p.technique.visibility;
  v.window = {0.5 * kTumourPeak, 2.0 * kTumourPeak, 0.0};
  v.visibility = 1.0;  // never reached: both iterations run
  v.iterations = 2;
  p.second = {&h.pet, "phantom:tumour", "phantom:head", std::nullopt};
  auto scene = VolumeScene::create(h.head, *tf, p);
  ASSERT_TRUE(scene) << scene.error().str();
  EXPECT_NE((*scene)->techniqueNote().find("once for the sequence"), std::string::npos);
  const std::vector<float> factors = (*scene)->twoVolume()->sequenceFactors();
  ASSERT_EQ(static_cast<int>(factors.size()), v.bins);
  EXPECT_LT(*std::min_element(factors.begin(), factors.end()), 0.999f);  // it did modulate

  // The same technique outside the scene: the centre view at 0 deg gives the same factors.
  const RenderSettings& s = (*scene)->renderer().settings();
  const RayCaster caster(h.head, *tf, 2);
  auto pair = VolumePair::make(h.head, h.pet, "head", "pet");
  ASSERT_TRUE(pair);
  auto vg = VisibilityGuided::make(caster, &*pair, secondVolumeRamp(h.pet), v);
  ASSERT_TRUE(vg);
  auto rig0 = (*scene)->rigAt(0);
  ASSERT_TRUE(rig0);
  auto centre = vg->render(rig0->eyeCamera(Eye::kCentre), s);
  ASSERT_TRUE(centre);
  EXPECT_EQ(centre->roiFactors, factors);

  auto frames = (*scene)->precompute();
  ASSERT_TRUE(frames);
  ASSERT_GE(frames->size(), 2u);
  bool perViewWouldDiffer = false;
  for (const SceneFrame& f : *frames) {
    auto rig = (*scene)->rigAt(f.spinDeg);
    ASSERT_TRUE(rig);
    for (Eye eye : {Eye::kLeft, Eye::kRight}) {
      const Camera cam = rig->eyeCamera(eye);
      auto plain = caster.render(cam, s);
      ASSERT_TRUE(plain);
      auto fixed = vg->render(cam, s, *plain, &factors);
      ASSERT_TRUE(fixed);
      EXPECT_LT(maxPixelDiff(eye == Eye::kLeft ? f.left : f.right, fixed->image), 1e-5)
          << "frame at " << f.spinDeg << " deg";
      auto own = vg->render(cam, s, *plain);  // what a per-view modulation would use
      ASSERT_TRUE(own);
      if (own->roiFactors != factors) perViewWouldDiffer = true;
    }
  }
  EXPECT_TRUE(perViewWouldDiffer);  // so the shared factors are a real choice

  VolumeSceneParams perRay = p;
  perRay.technique.visibility.scope = HistogramScope::kRay;
  auto refused = VolumeScene::create(h.head, *tf, perRay);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("histogram roi"), std::string::npos);
}

}  // namespace
}  // namespace dc::viewer
