// MetaImage (.mha LOCAL, .mhd + data file, zlib-compressed, LPS→RAS) and vtk.js folders,
// with malformed headers refused.
#include <gtest/gtest.h>

#include "volume/metaimage_io.h"
#include "volume/test_files.h"
#include "volume/volume_io.h"
#include "volume/vtkjs_io.h"

namespace dc::volume {
namespace {

using testing::freshDir;
using testing::gzipped;
using testing::shorts;
using testing::writeFile;

const std::string kMeta =
    "ObjectType = Image\nNDims = 3\nDimSize = 3 2 2\nElementType = MET_SHORT\n"
    "ElementSpacing = 0.5 0.5 2\nOffset = 1 2 3\n";

TEST(MetaImage, LocalDataBigEndian) {
  // .mha: data follow ElementDataFile = LOCAL; MSB byte order swaps; LPS offset flips x, y.
  const auto dir = freshDir("mha");
  writeFile(dir / "a.mha",
            kMeta + "ElementByteOrderMSB = True\nElementDataFile = LOCAL\n" + shorts(12, 5, true));
  auto v = openVolume((dir / "a.mha").string());
  ASSERT_TRUE(v) << v.error().str();
  EXPECT_EQ(v->storedAt(2, 1, 1), 55);
  EXPECT_EQ(v->spacing(), glm::dvec3(0.5, 0.5, 2));
  EXPECT_EQ(glm::dvec3(v->worldFromVoxel()[3]), glm::dvec3(-1, -2, 3));
}

TEST(MetaImage, DetachedCompressedData) {
  // .mhd naming a zlib/gzip-compressed data file.
  const auto dir = freshDir("mhd");
  writeFile(dir / "b.zraw", gzipped(shorts(12, 2, false)));
  writeFile(dir / "b.mhd", kMeta + "CompressedData = True\nElementDataFile = b.zraw\n");
  auto v = openVolume((dir / "b.mhd").string());
  ASSERT_TRUE(v) << v.error().str();
  EXPECT_EQ(v->storedAt(2, 1, 1), 22);
}

TEST(MetaImage, MalformedHeadersAreBadInput) {
  // Broken fields name the file and line.
  const std::pair<std::string, const char*> cases[] = {
      {"NDims = 2\nElementDataFile = LOCAL\n", "3-D"},
      {"NDims = 3\nDimSize = 3 0 2\nElementDataFile = LOCAL\n", "positive"},
      {"NDims = 3\nDimSize = 3 2 2\nElementType = MET_DOUBLE\nElementDataFile = LOCAL\n",
       "unsupported"},
      {kMeta.substr(0, kMeta.find("ElementSpacing")) + "ElementSpacing = 1 nan 1\n", "finite"},
      {kMeta + "ElementDataFile = LOCAL\n", "truncated"},
      {kMeta + "ElementDataFile = missing.raw\n", "does not exist"},
      {kMeta, "no ElementDataFile"},
      {"NDims 3\n", "Key = Value"},
  };
  const auto dir = freshDir("mha_bad");
  for (const auto& [text, message] : cases) {
    writeFile(dir / "x.mha", text);
    auto v = openVolume((dir / "x.mha").string());
    ASSERT_FALSE(v) << text;
    EXPECT_EQ(v.error().exitStatus(), 2);
    EXPECT_NE(v.error().message.find(message), std::string::npos) << v.error().str();
  }
}

std::string vtkIndex(const std::string& extent, const std::string& type, std::size_t size) {
  return R"({"vtkClass": "vtkImageData", "origin": [1, 2, 3], "spacing": [2, 2, 3],
    "extent": )" +
         extent +
         R"(, "pointData": {"arrays": [{"data": {"numberOfComponents": 1,
    "dataType": ")" +
         type + R"(", "size": )" + std::to_string(size) +
         R"(, "ref": {"registration": "setScalars", "encode": "LittleEndian",
    "basepath": "data", "id": "abc"}}}]}})";
}

TEST(VtkJs, ReadsGzipArrayAndShiftsOriginByExtent) {
  // extent starting at 1 moves voxel 0 one spacing along each axis from the origin.
  const auto dir = freshDir("vtkjs");
  std::filesystem::create_directories(dir / "data");
  writeFile(dir / "index.json", vtkIndex("[1, 3, 0, 1, 0, 1]", "Int16Array", 12));
  writeFile(dir / "data" / "abc.gz", gzipped(shorts(12, 4, false)));
  auto v = openVolume(dir.string());
  ASSERT_TRUE(v) << v.error().str();
  EXPECT_EQ(v->dims(), (Dims{3, 2, 2}));
  EXPECT_EQ(v->storedAt(2, 1, 1), 44);
  EXPECT_EQ(glm::dvec3(v->worldFromVoxel()[3]), glm::dvec3(3, 2, 3));
}

TEST(VtkJs, MalformedIndexIsBadInput) {
  // Wrong sizes, types, extents and missing data are refused, naming index.json.
  const auto dir = freshDir("vtkjs_bad");
  std::filesystem::create_directories(dir / "data");
  writeFile(dir / "data" / "abc.gz", gzipped(shorts(12, 4, false)));
  const std::pair<std::string, const char*> cases[] = {
      {vtkIndex("[0, 2, 0, 1, 0, 1]", "Int16Array", 13), "disagrees"},
      {vtkIndex("[0, 2, 0, 1, 0, 1]", "Float64Array", 12), "unsupported"},
      {vtkIndex("[0, 2, 0, 1, 1, 0]", "Int16Array", 12), "extent"},
      {vtkIndex("[0, 2, 0, 1, 0, 2]", "Int16Array", 18), "truncated"},
      {"[1, 2]", "JSON object"},
      {"{\"vtkClass\": \"vtkPolyData\"}", "vtkImageData"},
  };
  for (const auto& [text, message] : cases) {
    writeFile(dir / "index.json", text);
    auto v = openVolume(dir.string());
    ASSERT_FALSE(v) << text;
    EXPECT_EQ(v.error().exitStatus(), 2);
    EXPECT_NE(v.error().message.find(message), std::string::npos) << v.error().str();
  }
}

}  // namespace
}  // namespace dc::volume
