// Data units decided from real volumes (../shared/data/volumes) and from edge cases.
#include "volume/data_units.h"

#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "volume/phantom.h"
#include "volume/volume_io.h"

namespace dc::volume {
namespace {

namespace fs = std::filesystem;

const fs::path kVolumes = fs::path(DEPTHCUE_SHARED_DIR) / "data" / "volumes";

#define SKIP_WITHOUT_SHARED() \
  if (!fs::is_directory(kVolumes)) GTEST_SKIP() << "no shared data at " << kVolumes

DataUnits unitsOf(const std::string& rel) {
  auto v = openVolume((kVolumes / rel).string());
  EXPECT_TRUE(v) << rel << ": " << (v ? "" : v.error().str());
  return v ? detectDataUnits(*v) : DataUnits{};
}

Volume filled(const Dims& d, std::int16_t value) {
  Volume v = *Volume::allocate(d, ScalarType::kI16);
  for (auto& x : v.voxels<std::int16_t>()) x = value;
  return v;
}

TEST(DataUnits, CtInOtherUnitsIsMappedSoThatAirAndTissueLandAtTheirHu) {
  // CThead and headsq (stored 0..~3300, air near 0, soft tissue near 1070) are CT not in HU:
  // the map puts their air at −1000 HU and their soft-tissue peak near +40, bone above 300.
  SKIP_WITHOUT_SHARED();
  for (const char* rel : {"CThead", "headsq.vti"}) {
    const DataUnits u = unitsOf(rel);
    EXPECT_EQ(u.kind, UnitKind::kCtMapped) << rel << ": " << describe(u);
    EXPECT_NEAR(u.toHu(u.background), -1000.0, 1e-6) << rel;
    EXPECT_NEAR(u.toHu(u.bodyPeak), 40.0, 1e-6) << rel;
    EXPECT_GT(u.bodyPeak, 950.0) << rel;
    EXPECT_LT(u.bodyPeak, 1150.0) << rel;
    EXPECT_GT(u.toHu(u.bodyP98), 500.0) << rel << ": the densest 2 % of the body are bone";
  }
}

TEST(DataUnits, WindowedChestCtIsCtButNotHu) {
  // LIDC2 (u8, already windowed): the zero level is air; the body's first peak (~19) is the
  // lungs, not soft tissue (taken as tissue, the body's p98 would be ~9700 HU and the DVR a
  // white box), so the later soft-tissue peak (~126) anchors +40 HU and the lungs land near
  // −850 HU, the densest 2 % of the body at bone's few hundred HU.
  SKIP_WITHOUT_SHARED();
  const DataUnits u = unitsOf("LIDC2.vti");
  EXPECT_EQ(u.kind, UnitKind::kCtMapped) << describe(u);
  EXPECT_EQ(u.background, 0.0);
  EXPECT_GT(u.bodyPeak, 100.0);
  EXPECT_LT(u.bodyPeak, 150.0);
  EXPECT_NEAR(u.toHu(u.bodyPeak), 40.0, 1e-6);
  EXPECT_NEAR(u.toHu(19.0), -850.0, 50.0);
  EXPECT_GT(u.toHu(u.bodyP98), 300.0);
  EXPECT_LT(u.toHu(u.bodyP98), 2500.0);
  EXPECT_NE(describe(u).find("lung"), std::string::npos) << describe(u);
}

TEST(DataUnits, LungPeakIsTakenForSoftTissueOnlyWhenBoneWouldBeImplausible) {
  // Synthetic histograms of a windowed CT: air at 0, a lung peak at 24, a soft-tissue peak at
  // 120 and a bone tail to 250 give tissue at 120; without the later peak (a head: tissue
  // then a bone tail) the first peak stays soft tissue.
  auto make = [](bool withLung) {
    Histogram h;
    h.lo = 0;
    h.hi = 256;
    h.counts.assign(2048, 0);
    auto add = [&](double centre, double sigma, double n) {
      for (std::size_t i = 0; i < h.counts.size(); ++i) {
        const double v = (static_cast<double>(i) + 0.5) * 0.125, z = (v - centre) / sigma;
        h.counts[i] += static_cast<std::uint64_t>(n * std::exp(-0.5 * z * z));
      }
    };
    h.counts[0] = 5'000'000;
    if (withLung) add(24, 10, 20'000);
    add(withLung ? 120 : 40, 8, withLung ? 4'000 : 20'000);
    for (std::size_t i = (withLung ? 140 : 60) * 8; i < 250 * 8; ++i) h.counts[i] += 300;
    h.total = 0;
    for (auto c : h.counts) h.total += c;
    return h;
  };
  const DataUnits chest = detectDataUnits(make(true));
  EXPECT_EQ(chest.kind, UnitKind::kCtMapped) << chest.basis;
  EXPECT_NEAR(chest.bodyPeak, 120.0, 2.0) << chest.basis;
  const DataUnits head = detectDataUnits(make(false));
  EXPECT_EQ(head.kind, UnitKind::kCtMapped) << head.basis;
  EXPECT_NEAR(head.bodyPeak, 40.0, 2.0) << head.basis;
}

TEST(DataUnits, VesselMapAndMrAreScalarDataDescribedByBodyPercentiles) {
  // CT_AVM (vessels only, 96 % zero, rescale 2.2) has no soft-tissue peak; spm152 (T1) has no
  // bone: both are scalar data, their body the voxels above the zero background.
  SKIP_WITHOUT_SHARED();
  const DataUnits avm = unitsOf("CT_AVM.nii.gz");
  EXPECT_EQ(avm.kind, UnitKind::kScalar) << describe(avm);
  EXPECT_NEAR(avm.bodyFraction, 0.041, 0.005);
  EXPECT_NE(avm.basis.find("rescale"), std::string::npos) << avm.basis;
  const DataUnits t1 = unitsOf("spm152.nii.gz");
  EXPECT_EQ(t1.kind, UnitKind::kScalar) << describe(t1);
  EXPECT_EQ(t1.background, 0.0);
  // The brain's grey and white matter (stored ~150..220, slope 0.363): p50 near 64.
  EXPECT_NEAR(t1.bodyP50, 0.363 * 176, 4.0);
  EXPECT_GT(t1.bodyP98, t1.bodyP50);
  EXPECT_LT(t1.bodyP02, t1.bodyP50);
  EXPECT_LE(t1.bodyP98, 0.363 * 250 + 1e-6);
}

TEST(DataUnits, StatisticMapHasItsZerosAsBackgroundAndIsNotCt) {
  // spmMotor's t values run −6.9..12.2 around a 64 % zero mask: the body is the nonzero voxels.
  SKIP_WITHOUT_SHARED();
  const DataUnits u = unitsOf("spmMotor.nii.gz");
  EXPECT_EQ(u.kind, UnitKind::kScalar) << describe(u);
  EXPECT_EQ(u.background, 0.0);
  EXPECT_NEAR(u.bodyFraction, 0.357, 0.01);
  EXPECT_LT(u.bodyP02, 0.0);
  EXPECT_GT(u.bodyP98, 0.0);
}

TEST(DataUnits, ThePhantomIsInHu) {
  // The head phantom is stated in HU (air −1000): detected as HU with the identity map.
  auto ph = makeHeadPhantom({48, 48, 48});
  ASSERT_TRUE(ph);
  const DataUnits u = detectDataUnits(ph->volume);
  EXPECT_EQ(u.kind, UnitKind::kHounsfield) << describe(u);
  EXPECT_EQ(u.toHu(123.0), 123.0);
  EXPECT_NEAR(u.background, -1000.0, 5.0);
}

TEST(DataUnits, RescaledCtWithAnInterceptIsHu) {
  // Stored 0..3000 with the DICOM rescale −1024: air at 24 stored is −1000 HU, so the data is HU.
  Volume v = filled({32, 32, 32}, 24);
  auto vox = v.voxels<std::int16_t>();
  for (std::size_t i = 0; i < vox.size(); ++i)
    if (i % 3 == 0) vox[i] = static_cast<std::int16_t>(1064 + (i % 7));  // soft tissue
  v.setScaling({1.0, -1024.0});
  const DataUnits u = detectDataUnits(v);
  EXPECT_EQ(u.kind, UnitKind::kHounsfield) << describe(u);
  EXPECT_NE(u.basis.find("rescale"), std::string::npos);
}

TEST(DataUnits, ExtremeSlopesScaleEveryLevel) {
  // The same stored data with slope 1e-6 and 1e6: every level scales with the slope.
  Volume a = filled({16, 16, 16}, 0);
  auto vox = a.voxels<std::int16_t>();
  for (std::size_t i = 0; i < vox.size(); ++i)
    vox[i] = static_cast<std::int16_t>(i % 2 ? 0 : 100 + i % 50);
  Volume b = a.clone();
  a.setScaling({1e-6, 0.0});
  b.setScaling({1e6, 0.0});
  const DataUnits ua = detectDataUnits(a), ub = detectDataUnits(b);
  EXPECT_EQ(ua.kind, ub.kind);
  EXPECT_NEAR(ua.bodyP50 * 1e12, ub.bodyP50, 1e-3 * ub.bodyP50);
  EXPECT_NEAR(ua.bodyFraction, ub.bodyFraction, 1e-12);
  EXPECT_TRUE(std::isfinite(ua.bodyP98) && std::isfinite(ub.bodyP98));
}

TEST(DataUnits, EdgeCasesGiveFiniteScalarDescriptions) {
  // A constant volume is all background; an empty histogram has no voxel; a two-valued volume
  // has its low value as background and its high one as the body.
  const DataUnits c = detectDataUnits(filled({8, 8, 8}, 300));
  EXPECT_EQ(c.kind, UnitKind::kScalar);
  EXPECT_EQ(c.bodyFraction, 0.0);
  EXPECT_NEAR(c.bodyP50, 300.0, 1.0);
  const DataUnits e = detectDataUnits(Histogram{});
  EXPECT_EQ(e.kind, UnitKind::kScalar);
  EXPECT_EQ(e.basis, "no finite voxel");
  Volume two = filled({8, 8, 8}, 10);
  auto vox = two.voxels<std::int16_t>();
  for (std::size_t i = 0; i < vox.size() / 4; ++i) vox[i] = 500;
  const DataUnits t = detectDataUnits(two);
  EXPECT_EQ(t.kind, UnitKind::kScalar);
  EXPECT_NEAR(t.background, 10.0, 1.0);
  EXPECT_NEAR(t.bodyFraction, 0.25, 1e-9);
  EXPECT_NEAR(t.bodyP50, 500.0, 1.0);
  EXPECT_FALSE(t.inBody(10.0));
  EXPECT_TRUE(t.inBody(500.0));
}

TEST(DataUnits, BodyOnlyHidesTheBackgroundAndTheSkinAndJsonNamesTheKind) {
  // bodyOnly keeps the body's inside and makes the background and the body's two outer voxel
  // layers NaN; the JSON says the kind.
  Volume v = filled({12, 12, 12}, 0);
  for (std::int64_t k = 2; k < 10; ++k)
    for (std::int64_t j = 2; j < 10; ++j)
      for (std::int64_t i = 2; i < 10; ++i) v.voxels<std::int16_t>()[v.index(i, j, k)] = 700;
  const DataUnits u = detectDataUnits(v);
  auto b = bodyOnly(v, u);
  ASSERT_TRUE(b);
  const auto x = b->voxels<float>();
  EXPECT_EQ(x[v.index(6, 6, 6)], 700.0f);
  EXPECT_EQ(x[v.index(4, 4, 4)], 700.0f);
  EXPECT_TRUE(std::isnan(x[v.index(3, 6, 6)]));  // within two voxels of the surface
  EXPECT_TRUE(std::isnan(x[v.index(2, 2, 2)]));
  EXPECT_TRUE(std::isnan(x[v.index(0, 0, 0)]));  // background
  EXPECT_EQ(toJson(u)["kind"], "scalar");
}

}  // namespace
}  // namespace dc::volume
