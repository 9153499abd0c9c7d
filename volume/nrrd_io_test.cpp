// NRRD: attached/detached headers, raw/gzip, both endians, geometry fields, the writer, and
// every kind of malformed header refused with the file and line.
#include "volume/nrrd_io.h"

#include <string>
#include <string_view>

#include <gtest/gtest.h>

#include "volume/test_files.h"
#include "volume/volume_io.h"

namespace dc::volume {
namespace {

using testing::freshDir;
using testing::gzipped;
using testing::shorts;
using testing::writeFile;

const std::string kHead =
    "NRRD0004\n# a comment\ntype: short\ndimension: 3\nsizes: 3 2 2\n"
    "space directions: (0.5,0,0) (0,0.5,0) (0,0,2)\nspace origin: (1,2,3)\n";

TEST(Nrrd, ReadsAttachedBigEndianRaw) {
  // Big-endian shorts are swapped in place; directions and origin give worldFromVoxel.
  const auto dir = freshDir("nrrd_be");
  writeFile(dir / "a.nrrd", kHead + "endian: big\nencoding: raw\n\n" + shorts(12, 100, true));
  auto v = readNrrd((dir / "a.nrrd").string());
  ASSERT_TRUE(v) << v.error().str();
  EXPECT_EQ(v->dims(), (Dims{3, 2, 2}));
  EXPECT_EQ(v->storedAt(2, 1, 1), 1100);
  EXPECT_EQ(v->spacing(), glm::dvec3(0.5, 0.5, 2));
  EXPECT_EQ(glm::dvec3(v->worldFromVoxel()[3]), glm::dvec3(1, 2, 3));
}

TEST(Nrrd, ReadsDetachedGzipLittleEndianAndLps) {
  // A detached header names its gzip data file; an LPS space is flipped to RAS.
  const auto dir = freshDir("nrrd_gz");
  writeFile(dir / "d.raw.gz", gzipped(shorts(12, 7, false)));
  writeFile(dir / "d.nhdr", kHead +
                                "space: left-posterior-superior\nendian: little\n"
                                "encoding: gzip\ndata file: d.raw.gz\n");
  auto v = readNrrd((dir / "d.nhdr").string());
  ASSERT_TRUE(v) << v.error().str();
  EXPECT_EQ(v->storedAt(1, 0, 0), 7);
  EXPECT_EQ(v->storedAt(2, 1, 1), 77);
  EXPECT_EQ(glm::dvec3(v->worldFromVoxel()[3]), glm::dvec3(-1, -2, 3));
  EXPECT_EQ(v->worldFromVoxel()[0][0], -0.5);
}

TEST(Nrrd, GzipOfExactlyTheReadBufferSizeIsWhole) {
  // A valid gzip stream whose compressed size is an exact multiple of the 256 KiB read buffer
  // (262 144 and 524 288 bytes) reads whole: it was refused as "truncated".
  for (const std::size_t target : {std::size_t{262144}, std::size_t{524288}}) {
    std::string gz, raw;
    for (std::size_t n = target; n > target - 4096 && gz.size() != target; --n) {
      raw.assign(n, '\0');
      for (std::size_t i = 0; i < n; ++i) raw[i] = static_cast<char>((i * 2654435761u) >> 13);
      gz = gzipped(raw, 0);
    }
    ASSERT_EQ(gz.size(), target) << "no payload gives a stream of that size";
    const auto dir = freshDir("nrrd_gz_exact");
    writeFile(dir / "e.raw.gz", gz);
    writeFile(dir / "e.nhdr",
              "NRRD0004\ntype: uchar\ndimension: 3\nsizes: " + std::to_string(raw.size()) +
                  " 1 1\nencoding: gzip\ndata file: e.raw.gz\n");
    auto v = readNrrd((dir / "e.nhdr").string());
    ASSERT_TRUE(v) << v.error().str();
    EXPECT_EQ(v->storedAt(static_cast<std::int64_t>(raw.size()) - 1, 0, 0),
              static_cast<std::uint8_t>(raw.back()));
  }
}

TEST(Nrrd, HugeClaimOfATinyFileIsBadInputBeforeAllocating) {
  // A 100-byte file whose header claims 27 GB (raw) or 1 GiB (gzip) is bad input naming the
  // file (exit 2), found from the file's size before any voxel memory is asked for.
  const auto dir = freshDir("nrrd_huge");
  writeFile(dir / "h.nrrd",
            "NRRD0004\ntype: short\ndimension: 3\nsizes: 3000 3000 1500\nencoding: raw\n\nab");
  auto v = readNrrd((dir / "h.nrrd").string());
  ASSERT_FALSE(v);
  EXPECT_EQ(v.error().code, ErrorCode::kBadInput) << v.error().str();
  EXPECT_NE(v.error().str().find("h.nrrd"), std::string::npos) << v.error().str();
  writeFile(dir / "g.raw.gz", gzipped(std::string(64, 'x')));
  writeFile(dir / "g.nhdr",
            "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 1024 1024 1024\nencoding: gzip\n"
            "data file: g.raw.gz\n");
  v = readNrrd((dir / "g.nhdr").string());
  ASSERT_FALSE(v);
  EXPECT_EQ(v.error().code, ErrorCode::kBadInput) << v.error().str();
  EXPECT_NE(v.error().str().find("g.raw.gz"), std::string::npos) << v.error().str();
}

TEST(Nrrd, SpacingsWithoutDirections) {
  // "spacings" alone gives an axis-aligned grid at the origin.
  const auto dir = freshDir("nrrd_sp");
  writeFile(dir / "s.nrrd",
            "NRRD0001\ntype: uchar\ndimension: 3\nsizes: 2 2 1\n"
            "spacings: 1 1 2.5\nencoding: raw\n\nabcd");
  auto v = readNrrd((dir / "s.nrrd").string());
  ASSERT_TRUE(v) << v.error().str();
  EXPECT_EQ(v->spacing(), glm::dvec3(1, 1, 2.5));
  EXPECT_EQ(v->storedAt(1, 1, 0), 'd');
}

TEST(Nrrd, WriterRoundTripsRawAndGzip) {
  // writeNrrd then readNrrd gives the same voxels, geometry and scaling.
  auto v = openVolume("phantom:head:9x7x5");
  ASSERT_TRUE(v);
  glm::dmat4 m(1.0);
  m[0] = {0, 0.7, 0, 0};
  m[1] = {-0.6, 0, 0, 0};
  m[2] = {0, 0, 1.3, 0};
  m[3] = {-4, 5, 6.25, 1};
  v->setWorldFromVoxel(m);
  v->setScaling({0.5, -3.0});
  const auto dir = freshDir("nrrd_rt");
  for (bool gz : {false, true}) {
    const auto path = (dir / (gz ? "o.gz.nrrd" : "o.nrrd")).string();
    ASSERT_TRUE(writeNrrd(*v, path, gz));
    auto r = openVolume(path);
    ASSERT_TRUE(r) << r.error().str();
    EXPECT_EQ(r->dims(), v->dims());
    EXPECT_EQ(r->type(), v->type());
    EXPECT_EQ(r->worldFromVoxel(), m);
    EXPECT_EQ(r->scaling().slope, 0.5);
    EXPECT_EQ(r->scaling().intercept, -3.0);
    EXPECT_TRUE(std::equal(r->bytes().begin(), r->bytes().end(), v->bytes().begin()));
  }
}

struct BadCase {
  const char* name;
  std::string header;  // everything before the data
  std::string data;
  const char* message;  // a piece of the expected message
  int line;             // expected header line, 0 when none
};

TEST(Nrrd, MalformedInputsFailWithFileAndLine) {
  // Each malformed header or data is bad input (exit 2) naming the file (and header line).
  const std::string ok = "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n";
  const std::string d8(8, 'x');
  const BadCase cases[] = {
      {"magic", "NRRX0004\n\n", d8, "not a NRRD file", 1},
      {"type", "NRRD0004\ntype: double\n\n", d8, "unsupported type", 2},
      {"dim", "NRRD0004\ndimension: 4\n\n", d8, "3-D", 2},
      {"dimtext", "NRRD0004\ndimension: three\n\n", d8, "not an integer", 2},
      {"zero", "NRRD0004\nsizes: 2 0 2\n\n", d8, "positive", 2},
      {"negative", "NRRD0004\nsizes: 2 -3 2\n\n", d8, "positive", 2},
      {"nonnumeric", "NRRD0004\nsizes: 2 2x 2\n\n", d8, "not integers", 2},
      {"overflow",
       "NRRD0004\ntype: float\ndimension: 3\nsizes: 4611686018427387904 4 4\n"
       "encoding: raw\nendian: little\n\n",
       d8, "overflow", 0},
      {"huge",
       "NRRD0004\ntype: float\ndimension: 3\nsizes: 100000 100000 1000\n"
       "encoding: raw\nendian: little\n\n",
       d8, "GiB", 0},
      {"encoding", "NRRD0004\nencoding: bzip2\n\n", d8, "unsupported encoding", 2},
      {"endian", "NRRD0004\ntype: short\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n\n",
       std::string(16, 'x'), "endian", 0},
      {"spacing0", "NRRD0004\nspacings: 1 0 1\n\n", d8, "finite and positive", 2},
      {"spacingneg", "NRRD0004\nspacings: 1 -1 1\n\n", d8, "finite and positive", 2},
      {"spacingnan", "NRRD0004\nspacings: 1 nan 1\n\n", d8, "three finite numbers", 2},
      {"directions", ok + "space directions: (1,0,0) (2,0,0) (0,0,1)\n\n", d8, "coplanar", 6},
      {"dirsyntax", ok + "space directions: (1,0) (0,1,0) (0,0,1)\n\n", d8, "three vectors", 6},
      {"noline", ok + "garbage\n\n", d8, "field: value", 6},
      {"missing", "NRRD0004\ntype: uchar\n\n", d8, "no dimension", 0},
      {"truncated", ok + "\n", "xxxx", "truncated", 0},
      {"toolong", ok + "\n", d8 + "yy", "disagrees", 0},
      {"datafile", ok + "data file: nowhere.raw\n", "", "does not exist", 0},
      {"gzipcorrupt", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: gzip\n\n",
       std::string("\x1f\x8b\x08\x00garbagegarbage", 18), "gzip", 0},  // the NUL kept
      {"gziptrunc", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 64 64 64\nencoding: gzip\n\n",
       gzipped(std::string(262144, 'a')).substr(0, 100), "gzip", 0},
      {"gzipratio",
       "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 1024 1024 1024\nencoding: gzip\n\n",
       gzipped(std::string(1000, 'a')), "cannot hold", 0},
      {"gziplarge", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: gzip\n\n",
       gzipped(std::string(20, 'a')), "more data", 0},
  };
  const auto dir = freshDir("nrrd_bad");
  for (const auto& c : cases) {
    const auto path = (dir / (std::string(c.name) + ".nrrd")).string();
    writeFile(path, c.header + c.data);
    auto v = openVolume(path);
    ASSERT_FALSE(v) << c.name;
    EXPECT_EQ(v.error().exitStatus(), 2) << c.name << ": " << v.error().str();
    EXPECT_NE(v.error().message.find(c.message), std::string::npos)
        << c.name << ": " << v.error().str();
    EXPECT_NE(v.error().file.find(dir.string()), std::string::npos) << c.name;
    if (c.line > 0) {
      EXPECT_EQ(v.error().line, c.line) << c.name << ": " << v.error().str();
    }
  }
}

}  // namespace
}  // namespace dc::volume
