#include "xray/drr.h"

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "volume/data_units.h"
#include "volume/phantom.h"
#include "xray/lodox_projection.h"

namespace dc::xray {
using namespace dc::volume;
namespace {

// 1 mm pixels, L_s = 1000 mm, C = (0, 0, 500) mm; 200 × 120 image.
ScannerGeometry smallGeometry() {
  ScannerGeometry g;
  g.sourceToDetectorMm = 1000;
  g.detectorWidthMm = 200;
  g.scanLengthMm = 120;
  g.pixelPitchXMm = g.pixelPitchYMm = 1.0;
  g.widthPx = 200;
  g.heightPx = 120;
  g.centreXOffMm = 0;
  g.centreZOffMm = 500;
  return g;
}

// A constant box: every voxel the same value, so μ is constant over the whole cell box.
Volume constantBox(const Dims& dims, const glm::dvec3& spacing, std::int16_t value) {
  Volume v = *Volume::allocate(dims, ScalarType::kI16);
  for (auto& x : v.voxels<std::int16_t>()) x = value;
  v.setSpacingOrigin(spacing);
  v.setPhantom(true);  // no patient: it keeps the scanner's axes (no AP rotation)
  return v;
}

// The chord of a ray through an axis-aligned box (independent slab intersection).
double chord(const FanRay& ray, const glm::dvec3& lo, const glm::dvec3& hi) {
  double t0 = 0, t1 = INFINITY;
  for (int a = 0; a < 3; ++a) {
    if (ray.directionMm[a] == 0) {
      if (ray.originMm[a] < lo[a] || ray.originMm[a] > hi[a]) return 0;
      continue;
    }
    double ta = (lo[a] - ray.originMm[a]) / ray.directionMm[a];
    double tb = (hi[a] - ray.originMm[a]) / ray.directionMm[a];
    t0 = std::max(t0, std::min(ta, tb));
    t1 = std::min(t1, std::max(ta, tb));
  }
  return std::max(0.0, t1 - t0);
}

TEST(Drr, AttenuationMapping) {
  // HU: air → 0, water → μ_water, below air clamps to 0; linear scales and clamps.
  AttenuationMap hu;
  EXPECT_DOUBLE_EQ(hu.muPerMm(-1000), 0.0);
  EXPECT_DOUBLE_EQ(hu.muPerMm(0), 0.02);
  EXPECT_DOUBLE_EQ(hu.muPerMm(1000), 0.04);
  EXPECT_DOUBLE_EQ(hu.muPerMm(-3000), 0.0);
  auto lin = parseAttenuation("linear:0.5");
  ASSERT_TRUE(lin);
  EXPECT_DOUBLE_EQ(lin->muPerMm(4), 2.0);
  EXPECT_DOUBLE_EQ(lin->muPerMm(-4), 0.0);
  EXPECT_DOUBLE_EQ(parseAttenuation("hu:0.019")->muWaterPerMm, 0.019);
  EXPECT_FALSE(parseAttenuation("hu:-1"));
  EXPECT_FALSE(parseAttenuation("hu:x"));
  EXPECT_FALSE(parseAttenuation("density"));
}

TEST(Drr, CentralRaysThroughAConstantBoxGiveDepthOverCosine) {
  // θ = 0: rays entering the front face and leaving the back face cross depth·√(1+(r/L)²).
  const ScannerGeometry g = smallGeometry();
  Volume v = constantBox({20, 10, 40}, {1.0, 1.0, 1.0}, 0);  // water: μ = 0.02 /mm
  DrrOptions o;
  o.stepVoxels = 0.7;
  auto r = DrrRenderer::create(v, g, o);
  ASSERT_TRUE(r) << r.error().str();
  const Image img = r->render(0.0);
  // The box spans x ∈ [−10, 10], z ∈ [480, 520] mm; rays with |r_x| ≤ 10·1000/520 cross both
  // faces. μ is held in float, hence the relative tolerance.
  for (int x = 80; x < 120; ++x) {
    const double rx = x + 0.5 - 100.0;
    if (std::abs(rx) * 520.0 / 1000.0 > 10.0 - 1e-9) continue;  // exits through a side
    const double expected = 0.02 * 40.0 * std::sqrt(1 + (rx / 1000) * (rx / 1000));
    EXPECT_NEAR(img.at(x, 60, 0), expected, 2e-7 * expected) << x;
    EXPECT_NEAR(r->lineIntegral(0.0, {x + 0.5, 60.5}), expected, 1e-7 * expected) << x;
  }
  // Along the scan the box covers y ∈ [−5, 5]: rows outside are empty.
  EXPECT_EQ(img.at(100, 60 + 6, 0), 0.0f);
  EXPECT_GT(img.at(100, 60 + 4, 0), 0.0f);
}

TEST(Drr, ConstantBoxEqualsAnalyticChordAtAnyAngle) {
  // At θ = 0, 27, 90° and for every pixel, including edges, ∫μ = μ·chord (μ held in float).
  const ScannerGeometry g = smallGeometry();
  Volume v = constantBox({16, 12, 24}, {1.5, 1.0, 0.75}, 500);  // HU 500 → 0.03 /mm
  DrrOptions o;
  o.stepVoxels = 1.3;
  auto r = DrrRenderer::create(v, g, o);
  ASSERT_TRUE(r);
  const auto [wlo, whi] = v.worldBounds();
  const glm::dvec3 shift(scannerFromWorld(v, g, o)[3]);
  for (double theta : {0.0, 27.0, 90.0}) {
    // The volume stays put in the scanner frame; the gantry turns the ray.
    for (int y = 0; y < g.heightPx; y += 7) {
      for (int x = 0; x < g.widthPx; x += 3) {
        FanRay ray = backProject(g, theta, {x + 0.5, y + 0.5});
        const double expected = 0.03 * chord(ray, wlo + shift, whi + shift);
        EXPECT_NEAR(r->lineIntegral(theta, {x + 0.5, y + 0.5}), expected, 1e-7 * expected + 1e-15)
            << theta << " " << x << " " << y;
      }
    }
  }
}

TEST(Drr, BeadsLandWhereProjectPutsThem) {
  // The centroid of each bead's shadow is where projectPoint puts its centre (< 0.02 px).
  const glm::dvec3 spacing(0.5);
  std::vector<Bead> beads{
      {{10, 12, 10}, 2.0, 1000}, {{30, 20, 25}, 2.5, 1000}, {{20, 30, 34}, 2.0, 1000}};
  auto ph = makeBeadsPhantom({80, 80, 80}, spacing, beads);
  ASSERT_TRUE(ph) << ph.error().str();
  ScannerGeometry g = smallGeometry();
  g.pixelPitchXMm = g.pixelPitchYMm = 0.4;
  g.widthPx = 500;
  g.heightPx = 300;
  DrrOptions o;
  o.attenuation.kind = AttenuationMap::Kind::kLinear;
  o.stepVoxels = 0.25;
  o.volumeCentreMm = g.centreOfRotationMm() + glm::dvec3(6, -4, 15);  // placed off centre
  auto r = DrrRenderer::create(ph->volume, g, o);
  ASSERT_TRUE(r);
  const glm::dmat4 toScanner = scannerFromWorld(ph->volume, g, o);
  for (double theta : {0.0, 40.0, 90.0}) {
    const Image img = r->render(theta);
    for (const Bead& b : beads) {
      auto p = projectPoint(g, theta, glm::dvec3(toScanner * glm::dvec4(b.centreWorld, 1)));
      ASSERT_TRUE(p);
      double sw = 0, su = 0, sv = 0;
      const int half = 14;  // window wider than a shadow (radius ≤ 2.5 mm ·2 / 0.4 mm)
      for (int y = int(p->pixel.y) - half; y <= int(p->pixel.y) + half; ++y)
        for (int x = int(p->pixel.x) - half; x <= int(p->pixel.x) + half; ++x) {
          const double w = img.at(x, y, 0);
          sw += w;
          su += w * (x + 0.5);
          sv += w * (y + 0.5);
        }
      ASSERT_GT(sw, 0);
      EXPECT_NEAR(su / sw, p->pixel.x, 0.02) << theta;
      EXPECT_NEAR(sv / sw, p->pixel.y, 0.02) << theta;
    }
  }
}

TEST(Drr, ThreadCountDoesNotChangeTheImage) {
  // Rows are independent: one thread and several give identical pixels.
  auto ph = makeHeadPhantom({24, 24, 24});
  ASSERT_TRUE(ph);
  auto g = fitGeometryToVolume(ph->volume, ScannerGeometry::statscan(), 64);
  ASSERT_TRUE(g) << g.error().str();
  DrrOptions one, many;
  one.threads = 1;
  many.threads = 4;
  auto a = DrrRenderer::create(ph->volume, *g, one)->render(15);
  auto b = DrrRenderer::create(ph->volume, *g, many)->render(15);
  EXPECT_EQ(a.pixels, b.pixels);
  float mx = 0;
  for (float p : a.pixels) mx = std::max(mx, p);
  EXPECT_GT(mx, 0.3f);  // 24 mm of tissue and bone attenuate noticeably
}

TEST(Drr, FittedGeometryKeepsTheVolumeInViewAtEveryAngle) {
  // The fitted detector holds the whole shadow at 0–90°: the border columns stay empty.
  auto ph = makeHeadPhantom({32, 32, 32});
  ASSERT_TRUE(ph);
  auto g = fitGeometryToVolume(ph->volume, ScannerGeometry::statscan(), 96);
  ASSERT_TRUE(g);
  DrrOptions o;
  o.stepVoxels = 1;
  auto r = DrrRenderer::create(ph->volume, *g, o);
  for (double theta : {0.0, 45.0, 90.0}) {
    Image img = r->render(theta);
    for (int y = 0; y < img.height; ++y) {
      EXPECT_EQ(img.at(0, y, 0), 0.0f);
      EXPECT_EQ(img.at(img.width - 1, y, 0), 0.0f);
    }
  }
  ScannerGeometry tight = ScannerGeometry::statscan();
  tight.centreZOffMm = 10;  // the volume would reach behind the source
  EXPECT_FALSE(fitGeometryToVolume(ph->volume, tight, 64));
}

TEST(Drr, NonFiniteVoxelsAttenuateNothing) {
  // NaN and ±inf voxels lie outside the data (README, "Volumes"): the radiograph equals that
  // of the volume with those voxels set to air, and stays finite.
  auto ph = makeHeadPhantom({24, 24, 24});
  ASSERT_TRUE(ph);
  Volume bad = *Volume::allocate(ph->volume.dims(), ScalarType::kF32);
  Volume air = *Volume::allocate(ph->volume.dims(), ScalarType::kF32);
  bad.setWorldFromVoxel(ph->volume.worldFromVoxel());
  air.setWorldFromVoxel(ph->volume.worldFromVoxel());
  const float special[3] = {NAN, INFINITY, -INFINITY};
  for (std::int64_t n = 0; n < bad.voxelCount(); ++n) {
    const float hu = static_cast<float>(
        ph->volume.scaling().apply(static_cast<double>(ph->volume.voxels<std::int16_t>()[n])));
    const bool outside = n % 7 == 0;
    bad.voxels<float>()[n] = outside ? special[n % 3] : hu;
    air.voxels<float>()[n] = outside ? -1000.0f : hu;
  }
  ASSERT_GT(bad.nonFiniteCount(), 0);
  auto g = fitGeometryToVolume(bad, ScannerGeometry::statscan(), 64);
  ASSERT_TRUE(g);
  const Image a = DrrRenderer::create(bad, *g, DrrOptions{})->render(20);
  const Image b = DrrRenderer::create(air, *g, DrrOptions{})->render(20);
  EXPECT_EQ(a.pixels, b.pixels);
  float mx = 0;
  for (float p : a.pixels) mx = std::max(mx, p);
  EXPECT_GT(mx, 0.1f);
}

TEST(Drr, RefusesBadOptionsAndHugeImages) {
  // Step sizes out of range and radiographs too big to hold are usage errors, not crashes.
  Volume v = constantBox({4, 4, 4}, glm::dvec3(1), 0);
  DrrOptions o;
  o.stepVoxels = 0;
  EXPECT_FALSE(DrrRenderer::create(v, smallGeometry(), o));
  o.stepVoxels = NAN;
  EXPECT_FALSE(DrrRenderer::create(v, smallGeometry(), o));
  auto huge = DrrRenderer::create(v, ScannerGeometry::statscan(), DrrOptions{});
  ASSERT_FALSE(huge);
  EXPECT_NE(huge.error().message.find("--binning"), std::string::npos);
  EXPECT_TRUE(DrrRenderer::create(v, ScannerGeometry::statscan().binned(16), DrrOptions{}));
}

TEST(Drr, RadiographModesAndSixteenBitFiles) {
  // Attenuation = 1 − transmission, and a 16-bit PNG keeps more than 8 bits of it.
  Image li(4, 1, 1);
  li.pixels = {0.0f, 0.1f, 1.0f, 30.0f};
  Image att = radiographFromLineIntegral(li, RadiographMode::kAttenuation);
  Image tr = radiographFromLineIntegral(li, RadiographMode::kTransmission);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(att.pixels[i] + tr.pixels[i], 1.0, 1e-6);
  EXPECT_EQ(att.pixels[0], 0.0f);
  EXPECT_NEAR(radiographFromLineIntegral(li, RadiographMode::kLineIntegral, 0.5).pixels[2], 0.5,
              1e-7);
  EXPECT_FALSE(parseRadiographMode("negative"));
  Image ramp(256, 1, 1);
  for (int i = 0; i < 256; ++i) ramp.pixels[i] = i / 65535.0f * 37;
  const std::string path = testing::TempDir() + "/drr16.png";
  ASSERT_TRUE(writeImage(path, ramp, PixelDepth::kU16));
  auto back = readImage(path);
  ASSERT_TRUE(back);
  for (int i = 0; i < 256; ++i) EXPECT_NEAR(back->pixels[i], ramp.pixels[i], 0.6 / 65535);
}

TEST(Drr, AngleRanges) {
  // FROM:TO:STEP includes both ends, runs either way, and refuses a zero or backward step.
  auto a = angleRange(0, 90, 15);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->size(), 7u);
  EXPECT_DOUBLE_EQ(a->back(), 90);
  auto b = angleRange(10, 0, -2.5);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->size(), 5u);
  EXPECT_FALSE(angleRange(0, 10, 0));
  EXPECT_FALSE(angleRange(0, 10, -1));
  EXPECT_FALSE(angleRange(0, 1e6, 1e-3));
}

TEST(Drr, AutoAttenuationFollowsTheDataUnits) {
  // auto: HU as it is; CT not in HU through its map (its soft-tissue peak → 40 HU); other data
  // linear with background 0 and body median μ_water; a body-less (constant) volume as HU.
  const AttenuationMap a = *parseAttenuation("auto:0.03");
  EXPECT_EQ(a.kind, AttenuationMap::Kind::kAuto);
  DataUnits ct;
  ct.kind = UnitKind::kCtMapped;
  ct.huPerValue = 1.0;
  ct.huOffset = -1025.0;
  AttenuationMap r = resolveAttenuation(a, ct);
  EXPECT_EQ(r.kind, AttenuationMap::Kind::kHounsfield);
  EXPECT_NEAR(r.muPerMm(25.0), 0.0, 1e-12);            // air
  EXPECT_NEAR(r.muPerMm(1065.0), 0.03 * 1.04, 1e-12);  // soft tissue
  DataUnits mr;
  mr.background = 10.0;
  mr.bodyP50 = 60.0;
  mr.bodyFraction = 0.5;
  r = resolveAttenuation(a, mr);
  EXPECT_EQ(r.kind, AttenuationMap::Kind::kLinear);
  EXPECT_NEAR(r.muPerMm(10.0), 0.0, 1e-12);
  EXPECT_NEAR(r.muPerMm(60.0), 0.03, 1e-12);
  EXPECT_EQ(r.muPerMm(0.0), 0.0);  // below the background clamps to 0
  DataUnits flat;
  flat.background = flat.bodyP50 = 300.0;
  EXPECT_EQ(resolveAttenuation(a, flat).kind, AttenuationMap::Kind::kHounsfield);
  EXPECT_EQ(resolveAttenuation(*parseAttenuation("linear"), mr).kind,
            AttenuationMap::Kind::kLinear);  // an explicit kind is kept
  EXPECT_FALSE(parseAttenuation("auto:0"));
  EXPECT_FALSE(parseAttenuation("auto:1e9"));
  EXPECT_NE(parseAttenuation("x", "attenuation").error().message.find("attenuation must be"),
            std::string::npos);
}

TEST(Drr, NonHuCtIsNotAWhiteRectangle) {
  // A box of "air" at stored 0 holding a block of tissue at 1000 and bone at 2500 (CT stored
  // +1024-like): auto gives no attenuation outside the block, where hu gave water everywhere.
  Volume v = constantBox({32, 32, 32}, glm::dvec3(1.0), 0);
  auto vox = v.voxels<std::int16_t>();
  for (std::int64_t k = 8; k < 24; ++k)
    for (std::int64_t j = 8; j < 24; ++j)
      for (std::int64_t i = 8; i < 24; ++i)
        vox[v.index(i, j, k)] = static_cast<std::int16_t>(i < 12 ? 2500 : 1000 + (i + j) % 5);
  const ScannerGeometry g = smallGeometry();
  DrrOptions autoOpts, huOpts;
  huOpts.attenuation.kind = AttenuationMap::Kind::kHounsfield;
  const auto a = DrrRenderer::create(v, g, autoOpts), h = DrrRenderer::create(v, g, huOpts);
  ASSERT_TRUE(a && h);
  // A ray at the box's edge (outside the block) and one through its middle.
  const glm::dvec2 edge(100.5 + 26.0, 60.5), middle(100.5, 60.5);
  EXPECT_NEAR(a->lineIntegral(0, edge), 0.0, 1e-9);
  EXPECT_GT(h->lineIntegral(0, edge), 0.2);
  EXPECT_GT(a->lineIntegral(0, middle), 0.2);
}

TEST(Drr, DefaultWindowSpansTheObjectsPixelsAndFlagsDegenerateImages) {
  // Percentiles 30 and 99.8 of the object's pixels (not the empty background), one window for
  // all images; no object or one value is degenerate.
  Image a(100, 10, 1, 0.0f), b(100, 10, 1, 0.0f);
  for (int x = 0; x < 50; ++x)
    for (int y = 0; y < 10; ++y) a.at(x, y, 0) = 0.2f + 0.6f * static_cast<float>(x) / 49.0f;
  for (int y = 0; y < 10; ++y) b.at(0, y, 0) = 0.99f;
  const Image* both[] = {&a, &b};
  const RadiographWindow w = defaultRadiographWindow(both, RadiographMode::kAttenuation);
  EXPECT_FALSE(w.degenerate);
  EXPECT_NEAR(w.lo, 0.2 + 0.6 * 15.0 / 49.0, 0.02);  // the 153rd of 510 object pixels
  EXPECT_GT(w.hi, 0.79);
  EXPECT_LE(w.hi, 0.991);
  const Image blank(10, 10, 1, 0.0f);
  const Image* one[] = {&blank};
  EXPECT_TRUE(defaultRadiographWindow(one, RadiographMode::kAttenuation).degenerate);
  const Image grey(10, 10, 1, 0.5f);
  const Image* flat[] = {&grey};
  const RadiographWindow f = defaultRadiographWindow(flat, RadiographMode::kAttenuation);
  EXPECT_TRUE(f.degenerate);
  EXPECT_LT(f.lo, 0.5);
  EXPECT_GT(f.hi, 0.5);
  const Image open(10, 10, 1, 1.0f);  // transmission 1 everywhere: no object
  const Image* t[] = {&open};
  EXPECT_TRUE(defaultRadiographWindow(t, RadiographMode::kTransmission).degenerate);
}

TEST(Drr, DefaultWindowLeavesOutTheThinRaysAroundABodyButNotATailOfThinStructure) {
  // A head CT's frame: 2/3 of it thin streaks in the air (line integrals 0.02..0.4), 1/3 a
  // body (3..5.5). Counted as the object, the streaks would put the window's low end in the
  // air; split off (Otsu, two modes far apart) the window spans the body's 30th..99.8th
  // percentiles. A vessel map's steadily falling tail of thin rays (one mode) is not split,
  // and neither is a sphere's disc (path lengths from 0 at the rim to the full diameter).
  Image head(300, 10, 1, 0.0f);
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 300; ++x)
      head.at(x, y, 0) = x < 200 ? 0.02f + 0.38f * static_cast<float>((x * 7 + y * 13) % 200) / 199
                                 : 3.0f + 2.5f * static_cast<float>(x - 200) / 99.0f;
  const Image* h[] = {&head};
  const RadiographWindow w = defaultRadiographWindow(h, RadiographMode::kDensity);
  EXPECT_FALSE(w.degenerate);
  EXPECT_NEAR(w.lo, 3.0 + 2.5 * 0.30, 0.05);
  EXPECT_NEAR(w.hi, 5.5, 0.02);
  EXPECT_NEAR(w.bodyFraction, 1.0 / 3.0, 0.01);
  // The same frame shown in attenuation mode: the same pixels are the body.
  const Image att = radiographFromLineIntegral(head, RadiographMode::kAttenuation);
  const Image* ha[] = {&att};
  const RadiographWindow wa = defaultRadiographWindow(ha, RadiographMode::kAttenuation);
  EXPECT_NEAR(wa.lo, -std::expm1(-(3.0 + 2.5 * 0.30)), 2e-3);
  EXPECT_NEAR(wa.bodyFraction, 1.0 / 3.0, 0.01);

  Image vessels(400, 1, 1, 0.0f);  // exponential: many thin rays, few thick ones
  for (int x = 0; x < 400; ++x)
    vessels.at(x, 0, 0) = static_cast<float>(-0.3 * std::log(1.0 - (x + 0.5) / 400.0));
  const Image* v[] = {&vessels};
  EXPECT_EQ(defaultRadiographWindow(v, RadiographMode::kDensity).bodyFraction, 1.0);

  Image disc(101, 101, 1, 0.0f);
  for (int y = 0; y < 101; ++y)
    for (int x = 0; x < 101; ++x) {
      const double r2 = ((x - 50) * (x - 50) + (y - 50) * (y - 50)) / 2500.0;
      if (r2 < 1) disc.at(x, y, 0) = static_cast<float>(4.0 * std::sqrt(1 - r2));
    }
  const Image* d[] = {&disc};
  EXPECT_EQ(defaultRadiographWindow(d, RadiographMode::kDensity).bodyFraction, 1.0);
}

TEST(Drr, DensityModeIsTheLineIntegralAndTheDefaultModeName) {
  // "density" shows ∫μ itself (windowed later); attenuation 1 − e^−L crowds L = 3..6 into
  // 0.95..0.998 where density keeps them apart.
  EXPECT_EQ(parseRadiographMode("density").value(), RadiographMode::kDensity);
  EXPECT_FALSE(parseRadiographMode("dens").has_value());
  Image li(2, 1, 1, 0.0f);
  li.at(0, 0, 0) = 3.0f;
  li.at(1, 0, 0) = 6.0f;
  const Image d = radiographFromLineIntegral(li, RadiographMode::kDensity);
  EXPECT_FLOAT_EQ(d.at(0, 0, 0), 3.0f);
  EXPECT_FLOAT_EQ(d.at(1, 0, 0), 6.0f);
  const Image a = radiographFromLineIntegral(li, RadiographMode::kAttenuation);
  EXPECT_LT(a.at(1, 0, 0) - a.at(0, 0, 0), 0.05f);
}

}  // namespace
}  // namespace dc::xray
