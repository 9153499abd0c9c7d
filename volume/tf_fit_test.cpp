// Presets fitted to data units, the automatic transfer functions and the additive exposure.
#include "volume/tf_fit.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

namespace dc::volume {
namespace {

DataUnits ctMapped() {  // air at 25, soft tissue at 1065 (CThead-like)
  DataUnits u;
  u.kind = UnitKind::kCtMapped;
  u.huPerValue = 1040.0 / 1040.0;
  u.huOffset = -1025.0;
  u.background = 25;
  u.backgroundLo = -INFINITY;
  u.backgroundHi = 650;
  u.bodyP02 = 760;
  u.bodyP50 = 1080;
  u.bodyP98 = 2450;
  u.bodyPeak = 1065;
  return u;
}

DataUnits mr() {  // background 0, brain 30..80
  DataUnits u;
  u.background = 0;
  u.backgroundLo = -INFINITY;
  u.backgroundHi = 1;
  u.bodyP02 = 30;
  u.bodyP50 = 64;
  u.bodyP98 = 80;
  u.bodyPeak = 64;
  return u;
}

TEST(TfFit, CtPresetsAreAppliedThroughTheMapToHu) {
  // ct-bone's first visible point (150 HU) lands at the stored value that maps to 150 HU.
  const DataUnits u = ctMapped();
  auto tf = fittedPreset("ct-bone", u);
  ASSERT_TRUE(tf);
  EXPECT_NEAR(tf->firstVisibleValue(), u.fromHu(150.0), 1e-9);
  EXPECT_EQ(tf->opacity(u.background), 0.0);      // air is clear
  EXPECT_EQ(tf->opacity(u.bodyPeak), 0.0);        // so is soft tissue
  EXPECT_GT(tf->opacity(u.fromHu(1000.0)), 0.3);  // bone is not
}

TEST(TfFit, MrPresetIsRelativeToTheBodyPercentiles) {
  // "mr": background clear, the body's 98th percentile its densest point; on data of any scale.
  for (double scale : {1.0, 1e-3, 1e4}) {
    DataUnits u = mr();
    u.bodyP02 *= scale;
    u.bodyP50 *= scale;
    u.bodyP98 *= scale;
    auto tf = fittedPreset("mr", u);
    ASSERT_TRUE(tf);
    EXPECT_EQ(tf->opacity(0.0), 0.0) << scale;
    EXPECT_NEAR(tf->opacity(u.bodyP98), 0.3, 1e-12) << scale;
    EXPECT_GT(tf->opacity(u.bodyP50), 0.0) << scale;
  }
}

TEST(TfFit, AutoDvrClearsAirAndShowsBoneAboveTissue) {
  // CT: air clear, soft tissue faint, bone (≥ 300 HU) more opaque; MR: background clear.
  const DataUnits u = ctMapped();
  const TransferFunction tf = autoTransferFunction(u, CompositeMode::kDvr);
  EXPECT_EQ(tf.opacity(u.background), 0.0);
  EXPECT_GT(tf.opacity(u.bodyPeak), 0.0);
  EXPECT_LT(tf.opacity(u.bodyPeak), 0.02);
  EXPECT_GT(tf.opacity(u.fromHu(1000.0)), 10 * tf.opacity(u.bodyPeak));
  const TransferFunction m = autoTransferFunction(mr(), CompositeMode::kDvr);
  EXPECT_EQ(m.opacity(0.0), 0.0);
  EXPECT_GT(m.opacity(80.0), m.opacity(64.0));
}

TEST(TfFit, AutoProjectionsShowTheBodyOpaqueAndTheBackgroundClear) {
  // MIP and MinIP: the body is opaque and grey-ramped over its percentiles, MIP's ramp white
  // above p98 (its brightest samples are denser), MinIP's at the median; additive rises.
  const DataUnits u = mr();
  for (CompositeMode mode : {CompositeMode::kMip, CompositeMode::kMinip}) {
    const TransferFunction tf = autoTransferFunction(u, mode);
    EXPECT_EQ(tf.opacity(u.bodyP50), 1.0);
    EXPECT_LT(tf.colour(u.bodyP02).r, tf.colour(u.bodyP98).r);
  }
  EXPECT_EQ(autoTransferFunction(u, CompositeMode::kMip).opacity(0.0), 0.0);
  const TransferFunction mip = autoTransferFunction(u, CompositeMode::kMip);
  EXPECT_GT(mip.colour(u.bodyP98).r, 0.6);
  EXPECT_LT(mip.colour(u.bodyP98).r, 0.9);
  const TransferFunction minip = autoTransferFunction(u, CompositeMode::kMinip);
  EXPECT_NEAR(minip.colour(u.bodyP50 + 0.5 * (u.bodyP98 - u.bodyP50)).r, 1.0, 1e-12);
  EXPECT_EQ(minip.opacity(u.bodyP02 - 1.0), 1.0);  // bodyOnly has removed the background
  const TransferFunction a = autoTransferFunction(u, CompositeMode::kAdditive);
  EXPECT_EQ(a.opacity(0.0), 0.0);
  EXPECT_LT(a.opacity(u.bodyP50), a.opacity(u.bodyP98));
}

TEST(TfFit, AStatisticMapsZeroBackgroundStaysClear) {
  // A background interval inside the range (t values around a zero mask): DVR, MIP and
  // additive give it no opacity although the body has values on both sides of it.
  DataUnits u;
  u.background = 0;
  u.backgroundLo = -0.005;
  u.backgroundHi = 0.005;
  u.bodyP02 = -1.8;
  u.bodyP50 = 0.5;
  u.bodyP98 = 3.3;
  u.bodyPeak = 0.5;
  for (CompositeMode mode : {CompositeMode::kDvr, CompositeMode::kMip, CompositeMode::kAdditive}) {
    const TransferFunction tf = autoTransferFunction(u, mode);
    EXPECT_EQ(tf.opacity(0.0), 0.0) << toString(mode);
    EXPECT_GT(tf.opacity(3.0), 0.0) << toString(mode);
  }
}

TEST(TfFit, AllBackgroundDataGetsAFiniteRamp) {
  // A constant volume (p2 = p50 = p98): every automatic function still has increasing points.
  DataUnits u;
  u.background = u.bodyP02 = u.bodyP50 = u.bodyP98 = u.bodyPeak = 300;
  u.backgroundLo = -INFINITY;
  u.backgroundHi = 301;
  for (CompositeMode mode : {CompositeMode::kDvr, CompositeMode::kMip, CompositeMode::kMinip,
                             CompositeMode::kAdditive}) {
    const TransferFunction tf = autoTransferFunction(u, mode);
    const auto& pts = tf.opacityPoints();
    for (std::size_t i = 1; i < pts.size(); ++i) EXPECT_GE(pts[i].value, pts[i - 1].value);
    EXPECT_TRUE(std::isfinite(pts.back().value));
  }
}

TEST(TfFit, UnknownPresetsAndTheListNameEveryPreset) {
  // The unknown-preset error and presetList name every preset; the list has a line each.
  auto bad = fittedPreset("no-such", mr());
  ASSERT_FALSE(bad);
  const std::string list = TransferFunction::presetList();
  for (const auto& name : TransferFunction::presetNames()) {
    EXPECT_NE(bad.error().message.find(name), std::string::npos) << name;
    EXPECT_NE(list.find("  " + name + " "), std::string::npos) << name;
  }
  EXPECT_EQ(std::count(list.begin(), list.end(), '\n'),
            static_cast<long>(TransferFunction::presetNames().size()) + 1);  // + auto
}

TEST(TfFit, AutoExposureBringsTheObjectsHighPercentileToNinetyPercent) {
  // A dim object scaled up so its 99th percentile shows at 0.9; a black image is left alone.
  Image im(10, 10, 4, 0.0f);
  for (int x = 0; x < 10; ++x)
    for (int c = 0; c < 3; ++c) im.at(x, 5, c) = 0.01f * (x + 1);
  const double k = autoExposure(im);
  EXPECT_NEAR(k, 0.9 / 0.09, 1e-4);  // the 99th percentile of 10 values is the 9th
  EXPECT_NEAR(im.at(0, 5, 0), 0.1, 1e-5);
  EXPECT_EQ(im.at(9, 5, 0), 1.0f);  // clamped
  EXPECT_EQ(im.at(0, 0, 0), 0.0f);
  Image black(4, 4, 3, 0.0f);
  EXPECT_EQ(autoExposure(black), 1.0);
}

}  // namespace
}  // namespace dc::volume
