// DICOM series: files sorted by ImagePositionPatient along the normal (not by name),
// RescaleSlope/Intercept as ValueScaling, PixelSpacing and orientation in worldFromVoxel,
// and broken files refused. The files are written here: there is no real DICOM data.
#include "volume/dicom_io.h"

#include <cstdio>
#include <cstring>

#include <gtest/gtest.h>

#include "volume/test_files.h"
#include "volume/volume_io.h"

namespace dc::volume {
namespace {

using testing::freshDir;
using testing::writeFile;

void le16(std::string& s, unsigned v) {
  s += static_cast<char>(v & 0xff);
  s += static_cast<char>(v >> 8);
}
void le32(std::string& s, std::uint32_t v) {
  le16(s, v & 0xffff);
  le16(s, v >> 16);
}

// One explicit-VR little-endian element.
std::string element(unsigned group, unsigned elem, const char* vr, std::string value) {
  if (value.size() % 2) value += (std::strcmp(vr, "UI") == 0) ? '\0' : ' ';
  std::string s;
  le16(s, group);
  le16(s, elem);
  s += vr;
  if (std::strcmp(vr, "OW") == 0 || std::strcmp(vr, "OB") == 0 || std::strcmp(vr, "SQ") == 0) {
    le16(s, 0);
    le32(s, static_cast<std::uint32_t>(value.size()));
  } else {
    le16(s, static_cast<unsigned>(value.size()));
  }
  return s + value;
}

std::string strfDs(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "0\\0\\%g", v);
  return buf;
}

std::string us(unsigned v) {
  std::string s;
  le16(s, v);
  return s;
}

struct SliceSpec {
  double z = 0;
  int first = 0;  // pixel i holds first + i
  std::string syntax = "1.2.840.10008.1.2.1";
  std::string slope = "2", intercept = "-1024";
  int pixels = 12;
};

std::string dicomSlice(const SliceSpec& p) {
  std::string meta = element(2, 0x10, "UI", p.syntax);
  std::string s(128, '\0');
  s += "DICM";
  std::string len;
  le32(len, static_cast<std::uint32_t>(meta.size()));
  s += element(2, 0, "UL", len) + meta;
  s += element(0x20, 0xe, "UI", "1.2.3.1");
  s += element(0x20, 0x32, "DS", strfDs(p.z));
  s += element(0x20, 0x37, "DS", "1\\0\\0\\0\\1\\0");
  s += element(0x28, 2, "US", us(1)) + element(0x28, 0x10, "US", us(3)) +
       element(0x28, 0x11, "US", us(4)) + element(0x28, 0x30, "DS", "0.5\\0.75") +
       element(0x28, 0x100, "US", us(16)) + element(0x28, 0x103, "US", us(1)) +
       element(0x28, 0x1052, "DS", p.intercept) + element(0x28, 0x1053, "DS", p.slope);
  std::string pix;
  for (int i = 0; i < p.pixels; ++i) le16(pix, static_cast<unsigned>(p.first + i));
  return s + element(0x7fe0, 0x10, "OW", pix);
}

TEST(Dicom, SeriesIsSortedByPositionWithRescale) {
  // Names run against z: a.dcm has the highest z; the volume starts at the lowest.
  const auto dir = freshDir("dicom");
  writeFile(dir / "a.dcm", dicomSlice({.z = 5.0, .first = 0}));
  writeFile(dir / "b.dcm", dicomSlice({.z = 2.5, .first = 100}));
  writeFile(dir / "c.dcm", dicomSlice({.z = 0.0, .first = 200}));
  auto v = openVolume(dir.string());
  ASSERT_TRUE(v) << v.error().str();
  EXPECT_EQ(v->dims(), (Dims{4, 3, 3}));
  EXPECT_EQ(v->type(), ScalarType::kI16);
  EXPECT_EQ(v->storedAt(0, 0, 0), 200);
  EXPECT_EQ(v->storedAt(3, 2, 2), 11);
  EXPECT_EQ(v->valueAt(0, 0, 0), 2 * 200 - 1024);
  EXPECT_EQ(v->spacing(), glm::dvec3(0.75, 0.5, 2.5));
  // LPS (0, 0, 0) for the lowest slice; x and y flip into RAS.
  EXPECT_EQ(v->worldFromVoxel()[0][0], -0.75);
  EXPECT_EQ(v->worldFromVoxel()[2][2], 2.5);
  auto one = openVolume((dir / "b.dcm").string());  // a file opens its whole series
  ASSERT_TRUE(one);
  EXPECT_EQ(one->dims()[2], 3);
}

TEST(Dicom, BrokenSeriesAreBadInput) {
  // Compressed syntax, truncated pixels, zero slope, uneven spacing: exit 2 naming the file.
  const std::pair<SliceSpec, const char*> cases[] = {
      {{.z = 1, .syntax = "1.2.840.10008.1.2.4.50"}, "transfer syntax"},
      {{.z = 1, .pixels = 7}, "truncated"},
      {{.z = 1, .slope = "0"}, "RescaleSlope"},
      {{.z = 1, .intercept = "abc"}, "RescaleIntercept"},
      {{.z = 7}, "evenly spaced"},
  };
  for (const auto& [spec, message] : cases) {
    const auto dir = freshDir("dicom_bad");
    writeFile(dir / "0.dcm", dicomSlice({.z = 0}));
    writeFile(dir / "1.dcm", dicomSlice({.z = 2}));
    writeFile(dir / "x.dcm", dicomSlice(spec));
    auto v = openVolume(dir.string());
    ASSERT_FALSE(v) << message;
    EXPECT_EQ(v.error().exitStatus(), 2);
    EXPECT_NE(v.error().message.find(message), std::string::npos) << v.error().str();
    EXPECT_FALSE(v.error().file.empty());
  }
  const auto dir = freshDir("dicom_trunc");
  writeFile(dir / "t.dcm", dicomSlice({}).substr(0, 200));
  auto t = openVolume((dir / "t.dcm").string());
  ASSERT_FALSE(t);
  EXPECT_EQ(t.error().exitStatus(), 2);
}

}  // namespace
}  // namespace dc::volume
