// Raw + JSON sidecar (reader, writer round trip) and numbered slice series (numeric order,
// byte order, spacing from the command line or a sidecar), with their bad inputs.
#include "volume/raw_io.h"

#include <gtest/gtest.h>

#include "volume/slice_series.h"
#include "volume/test_files.h"
#include "volume/volume_io.h"

namespace dc::volume {
namespace {

using testing::freshDir;
using testing::gzipped;
using testing::shorts;
using testing::writeFile;

TEST(RawSidecar, ReadsBesideTheDataFile) {
  // file.raw + file.raw.json: dims, type, endian, spacing, origin and scaling apply.
  const auto dir = freshDir("raw_side");
  writeFile(dir / "v.raw", shorts(24, 3, true));
  writeFile(dir / "v.raw.json",
            R"({"dims": [4, 3, 2], "type": "i16", "endian": "big", "spacing": [1, 1, 2],
                "origin": [5, 6, 7], "scaling": {"slope": 2, "intercept": 1}})");
  auto v = openVolume((dir / "v.raw").string());
  ASSERT_TRUE(v) << v.error().str();
  EXPECT_EQ(v->dims(), (Dims{4, 3, 2}));
  EXPECT_EQ(v->storedAt(3, 2, 1), 69);
  EXPECT_EQ(v->valueAt(3, 2, 1), 139);
  EXPECT_EQ(v->spacing(), glm::dvec3(1, 1, 2));
  EXPECT_EQ(glm::dvec3(v->worldFromVoxel()[3]), glm::dvec3(5, 6, 7));
}

TEST(RawSidecar, StemSidecarAndGzipData) {
  // file.json beside file.raw, gzip-encoded data, opened through the sidecar itself.
  const auto dir = freshDir("raw_stem");
  writeFile(dir / "w.raw", gzipped(shorts(8, 1, false)));
  writeFile(dir / "w.json",
            R"({"dims": [2, 2, 2], "type": "u16", "endian": "little", "encoding": "gzip",
                "data": "w.raw"})");
  auto a = openVolume((dir / "w.raw").string());
  auto b = openVolume((dir / "w.json").string());
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->storedAt(1, 1, 1), 7);
  EXPECT_EQ(b->storedAt(1, 1, 1), 7);
}

TEST(RawSidecar, WriterRoundTrips) {
  // writeRaw then openVolume gives identical voxels, geometry and scaling.
  auto v = openVolume("phantom:head:6x5x4");
  ASSERT_TRUE(v);
  v->setSpacingOrigin({0.3, 0.4, 1.7}, {-1, 2, -3});
  v->setScaling({1.5, 4});
  const auto path = (freshDir("raw_rt") / "p.raw").string();
  ASSERT_TRUE(writeRaw(*v, path));
  auto r = openVolume(path);
  ASSERT_TRUE(r) << r.error().str();
  EXPECT_EQ(r->worldFromVoxel(), v->worldFromVoxel());
  EXPECT_EQ(r->scaling().slope, 1.5);
  EXPECT_EQ(r->scaling().intercept, 4);
  EXPECT_TRUE(std::equal(r->bytes().begin(), r->bytes().end(), v->bytes().begin()));
}

TEST(RawSidecar, MalformedSidecarsAreBadInput) {
  // Each broken sidecar field is refused with the sidecar's name.
  const std::pair<const char*, const char*> cases[] = {
      {"{", "not valid JSON"},
      {R"({"type": "u8"})", "\"dims\""},
      {R"({"dims": [2, 2, 0], "type": "u8"})", "positive integers"},
      {R"({"dims": [2, 2, 2.5], "type": "u8"})", "positive integers"},
      {R"({"dims": [2, "2", 2], "type": "u8"})", "finite numbers"},
      {R"({"dims": [2, 2, 2], "type": "f64"})", "unsupported"},
      {R"({"dims": [2, 2, 2], "type": "i16"})", "endian"},
      {R"({"dims": [2, 2, 2], "type": "u8", "spacing": [1, 0, 1]})", "finite and positive"},
      {R"({"dims": [2, 2, 2], "type": "u8", "spacing": [1, -2, 1]})", "finite and positive"},
      {R"({"dims": [2, 2, 2], "type": "u8", "encoding": "lz4"})", "encoding"},
      {R"({"dims": [2, 2, 3], "type": "u8"})", "truncated"},
      {R"({"dims": [2, 2, 1], "type": "u8"})", "disagrees"},
      {R"({"dims": [1000000000, 1000000000, 1000000000], "type": "u8"})", "overflow"},
  };
  const auto dir = freshDir("raw_bad");
  writeFile(dir / "d.raw", std::string(8, 'x'));
  for (const auto& [json, message] : cases) {
    writeFile(dir / "d.raw.json", json);
    auto v = openVolume((dir / "d.raw").string());
    ASSERT_FALSE(v) << json;
    EXPECT_EQ(v.error().exitStatus(), 2) << json;
    EXPECT_NE(v.error().message.find(message), std::string::npos) << json << v.error().str();
    EXPECT_NE(v.error().file.find("d.raw"), std::string::npos) << json;
  }
}

// Writes slices z = 1..n, each 4×4 big-endian shorts of value 100·z + i.
void writeSlices(const std::filesystem::path& dir, int n) {
  for (int z = 1; z <= n; ++z) {
    std::string s;
    for (int i = 0; i < 16; ++i) {
      const int v = 100 * z + i;
      s += std::string{static_cast<char>(v >> 8), static_cast<char>(v & 0xff)};
    }
    writeFile(dir / ("slice." + std::to_string(z)), s);
  }
}

TEST(SliceSeries, FolderIsReadInNumericOrderWithGuessedByteOrder) {
  // slice.1 … slice.12: slice.10 must be z = 9 (not z = 1); big-endian is recognised.
  const auto dir = freshDir("series_folder");
  writeSlices(dir, 12);
  writeFile(dir / "notes.txt", "ignored");
  LoadOptions opts;
  opts.spacing = glm::dvec3(1, 1, 2);
  auto v = openVolume(dir.string(), opts);
  ASSERT_TRUE(v) << v.error().str();
  EXPECT_EQ(v->dims(), (Dims{4, 4, 12}));
  EXPECT_EQ(v->type(), ScalarType::kI16);
  for (int z = 0; z < 12; ++z) EXPECT_EQ(v->storedAt(1, 0, z), 100 * (z + 1) + 1) << z;
  EXPECT_EQ(v->spacing(), glm::dvec3(1, 1, 2));
}

TEST(SliceSeries, SidecarGivesLayoutAndAspect) {
  // A sidecar with "slices", "first", "last" decides type, byte order and spacing.
  const auto dir = freshDir("series_side");
  writeSlices(dir, 5);
  writeFile(dir / "series.json",
            R"({"slices": "slice.%d", "first": 2, "last": 4, "dims": [4, 4], "type": "u16",
                "endian": "big", "spacing": [0.5, 0.5, 1]})");
  auto v = openVolume((dir / "series.json").string());
  ASSERT_TRUE(v) << v.error().str();
  EXPECT_EQ(v->dims(), (Dims{4, 4, 3}));
  EXPECT_EQ(v->storedAt(0, 0, 0), 200);
  EXPECT_EQ(v->spacing(), glm::dvec3(0.5, 0.5, 1));
  auto f = openVolume(dir.string());  // the folder finds the same sidecar
  ASSERT_TRUE(f) << f.error().str();
  EXPECT_EQ(f->dims(), (Dims{4, 4, 3}));
}

TEST(SliceSeries, GapsWrongSizesAndBadPatternsAreBadInput) {
  // A missing slice number, a slice of another size, and a pattern without %d fail cleanly.
  const auto dir = freshDir("series_bad");
  writeSlices(dir, 6);
  std::filesystem::remove(dir / "slice.4");
  auto gap = openVolume(dir.string());
  ASSERT_FALSE(gap);
  EXPECT_NE(gap.error().message.find("gap"), std::string::npos) << gap.error().str();
  writeFile(dir / "slice.4", "xx");
  auto size = openVolume(dir.string());
  ASSERT_FALSE(size);
  EXPECT_NE(size.error().file.find("slice.4"), std::string::npos) << size.error().str();
  auto pat = openVolume((dir / "slice.%s").string());
  ASSERT_FALSE(pat);
  EXPECT_EQ(pat.error().exitStatus(), 2);
  LoadOptions bad;
  bad.spacing = glm::dvec3(1, 0, 1);
  auto sp = openVolume(dir.string(), bad);
  ASSERT_FALSE(sp);
  EXPECT_EQ(sp.error().exitStatus(), 2);
}

TEST(SliceSeries, StanfordInfoBesideTheSlicesGivesTheVoxelShape) {
  // "X:Y:Z shape of each voxel is 1:1:2" in a .info (the Stanford archive's CThead) is the
  // spacing; --spacing still overrides it; no .info keeps 1,1,1; a shape of 0 or past the
  // double range is bad input naming the .info file.
  const auto dir = freshDir("series_info");
  writeSlices(dir, 4);
  EXPECT_EQ(openVolume(dir.string()).value().spacing(), glm::dvec3(1, 1, 1));
  writeFile(dir / "head.info",
            "Dimensions:\n4 slices of 4 x 4 pixels, voxel grid is rectangular, and X:Y:Z "
            "shape of each voxel is 1:1:2.5\n");
  auto v = openVolume(dir.string());
  ASSERT_TRUE(v) << v.error().str();
  EXPECT_EQ(v->spacing(), glm::dvec3(1, 1, 2.5));
  LoadOptions opts;
  opts.spacing = glm::dvec3(0.5, 0.5, 0.5);
  EXPECT_EQ(openVolume(dir.string(), opts).value().spacing(), glm::dvec3(0.5, 0.5, 0.5));
  for (const std::string& bad : {std::string("0:1:2"), "1:1:" + std::string(400, '9')}) {
    writeFile(dir / "head.info", "X:Y:Z shape of each voxel is " + bad + "\n");
    auto b = openVolume(dir.string());
    ASSERT_FALSE(b) << bad;
    EXPECT_EQ(b.error().exitStatus(), 2);
    EXPECT_NE(b.error().file.find("head.info"), std::string::npos) << b.error().str();
  }
}

TEST(SliceSeries, EndianGuessPrefersTheSmoothReading) {
  // A smooth ramp is recognised in either byte order.
  const std::string big = shorts(256, 3, true), little = shorts(256, 3, false);
  EXPECT_EQ(guessEndian16(std::as_bytes(std::span(big)), 16), Endian::kBig);
  EXPECT_EQ(guessEndian16(std::as_bytes(std::span(little)), 16), Endian::kLittle);
}

}  // namespace
}  // namespace dc::volume
