#include "xray/image_sequence.h"

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "volume/base/format.h"

namespace dc::xray {
using namespace dc::volume;
namespace {

// Gaussian blobs at the given centres: features that alignment and markers can follow.
Image blobs(int w, int h, const std::vector<glm::dvec2>& centres, double sigma = 2.5) {
  Image im(w, h, 1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double v = 0;
      for (const auto& c : centres) {
        const glm::dvec2 d = glm::dvec2(x + 0.5, y + 0.5) - c;
        v += std::exp(-glm::dot(d, d) / (2 * sigma * sigma));
      }
      im.at(x, y, 0) = static_cast<float>(std::min(1.0, v));
    }
  return im;
}

std::string tempPath(const std::string& name) {
  return (std::filesystem::path(testing::TempDir()) / name).string();
}

TEST(ImageSequence, LoadsSixteenBitFilesFromAFolderInNameOrder) {
  // PNG and TIFF at 16 bits keep values finer than 1/255; a folder loads sorted by name.
  const std::filesystem::path dir = tempPath("seq16");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  for (int f = 0; f < 3; ++f) {
    Image im(8, 4, 1);
    for (int i = 0; i < 32; ++i) im.pixels[i] = (1000 * f + i * 7) / 65535.0f;
    const std::string name = strf("f%d%s", f, f == 1 ? ".tif" : ".png");
    ASSERT_TRUE(writeImage((dir / name).string(), im, PixelDepth::kU16));
  }
  std::vector<std::string> paths{dir.string()};
  auto seq = ImageSequence::load(paths);
  ASSERT_TRUE(seq) << seq.error().str();
  ASSERT_EQ(seq->size(), 3);
  for (int f = 0; f < 3; ++f)
    EXPECT_NEAR(seq->frame(f).image.pixels[5], (1000 * f + 35) / 65535.0, 0.5 / 65535) << f;
  EXPECT_NE(seq->frame(1).source.find("f1.tif"), std::string::npos);
}

TEST(ImageSequence, RefusesMismatchedAndMissingFiles) {
  // A frame of another size names its file; a missing file is bad input.
  const std::string a = tempPath("mm_a.png"), b = tempPath("mm_b.png");
  ASSERT_TRUE(writeImage(a, Image(8, 8, 1, 0.5f)));
  ASSERT_TRUE(writeImage(b, Image(9, 8, 1, 0.5f)));
  std::vector<std::string> paths{a, b};
  auto r = ImageSequence::load(paths);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().file, b);
  std::vector<std::string> missing{tempPath("no_such_frame.png")};
  EXPECT_FALSE(ImageSequence::load(missing));
  std::vector<std::string> none;
  EXPECT_FALSE(ImageSequence::load(none));
}

TEST(ImageSequence, AnimationAndStereoPairsNFramesApart) {
  // Ping-pong runs 0..n−1..1; pairs are (i, i+N) and need 1 ≤ N < n.
  std::vector<Image> frames(5, Image(4, 4, 1));
  auto seq = ImageSequence::fromImages(std::move(frames));
  ASSERT_TRUE(seq);
  EXPECT_EQ(seq->animationOrder(Loop::kPingPong), (std::vector<int>{0, 1, 2, 3, 4, 3, 2, 1}));
  EXPECT_EQ(seq->animationOrder(Loop::kForward).size(), 5u);
  auto pairs = seq->stereoPairs(2);
  ASSERT_TRUE(pairs);
  ASSERT_EQ(pairs->size(), 3u);
  EXPECT_EQ((*pairs)[2].left, 2);
  EXPECT_EQ((*pairs)[2].right, 4);
  EXPECT_FALSE(seq->stereoPairs(0));
  EXPECT_FALSE(seq->stereoPairs(5));
  seq->setAngles(0, 2.5);
  EXPECT_DOUBLE_EQ(*seq->frame(4).thetaDeg, 10.0);
}

TEST(ImageSequence, MarkersStayInSyncAcrossFrames) {
  // Placing sets every frame; a synchronised move shifts all frames; a local one only its own.
  std::vector<Image> frames(3, Image(20, 20, 1));
  auto seq = ImageSequence::fromImages(std::move(frames));
  ASSERT_TRUE(seq);
  seq->placeMarker("tip", {5, 6});
  ASSERT_TRUE(seq->moveMarker("tip", 1, {7, 9}));
  for (int f = 0; f < 3; ++f) EXPECT_EQ(*seq->marker("tip", f), glm::dvec2(7, 9));
  ASSERT_TRUE(seq->moveMarker("tip", 2, {8, 9}, MarkerSync::kThisFrame));
  EXPECT_EQ(*seq->marker("tip", 2), glm::dvec2(8, 9));
  EXPECT_EQ(*seq->marker("tip", 0), glm::dvec2(7, 9));
  // A later synchronised move keeps the per-frame offset.
  ASSERT_TRUE(seq->moveMarker("tip", 0, {6, 9}));
  EXPECT_EQ(*seq->marker("tip", 2), glm::dvec2(7, 9));
  EXPECT_FALSE(seq->moveMarker("nose", 0, {1, 1}));
  EXPECT_FALSE(seq->moveMarker("tip", 3, {1, 1}));
  EXPECT_FALSE(seq->marker("tip", 3));
}

TEST(ImageSequence, CropMovesPixelsAndMarkersTogether) {
  // After a crop the marker still sits on its blob; crops outside the image are refused.
  auto seq = ImageSequence::fromImages({blobs(40, 30, {{20.5, 15.5}})});
  ASSERT_TRUE(seq);
  seq->placeMarker("blob", {20.5, 15.5});
  ASSERT_TRUE(seq->crop(10, 5, 20, 20));
  EXPECT_EQ(seq->width(), 20);
  const glm::dvec2 m = *seq->marker("blob", 0);
  EXPECT_EQ(m, glm::dvec2(10.5, 10.5));
  EXPECT_FLOAT_EQ(seq->frame(0).image.at(10, 10, 0), 1.0f);
  EXPECT_FALSE(seq->crop(5, 5, 20, 20));
  EXPECT_FALSE(seq->crop(0, 0, 0, 5));
}

TEST(ImageSequence, FitMarkersRecoversKnownMaps) {
  // Least squares recovers a translation and a similarity exactly from exact markers.
  const Similarity2 truth{1.1, 0.2, {3.0, -4.0}};
  std::vector<glm::dvec2> from{{10, 10}, {30, 12}, {18, 27}}, to;
  for (auto p : from) to.push_back(truth.apply(p));
  auto s = fitMarkers(from, to, AlignModel::kSimilarity);
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->scale, 1.1, 1e-12);
  EXPECT_NEAR(s->angleRad, 0.2, 1e-12);
  EXPECT_NEAR(s->translation.x, 3.0, 1e-10);
  auto t = fitMarkers(from, to, AlignModel::kTranslation);
  ASSERT_TRUE(t);
  EXPECT_EQ(t->scale, 1.0);
  const glm::dvec2 p = truth.inverse().apply(truth.apply({5, 7}));
  EXPECT_NEAR(p.x, 5, 1e-12);
  EXPECT_NEAR(p.y, 7, 1e-12);
  std::vector<glm::dvec2> one{{1, 1}};
  EXPECT_FALSE(fitMarkers(one, one, AlignModel::kSimilarity));
  EXPECT_TRUE(fitMarkers(one, one, AlignModel::kTranslation));
}

TEST(ImageSequence, AlignByMarkersBringsFramesOntoTheReference) {
  // A shifted and a rotated/scaled frame end up on the reference's blobs and markers.
  const std::vector<glm::dvec2> ref{{20, 20}, {44, 22}, {30, 40}};
  const Similarity2 shift{1.0, 0.0, {3.0, -2.0}}, sim{1.05, 0.1, {-2.0, 1.5}};
  std::vector<glm::dvec2> a, b;
  for (auto p : ref) a.push_back(shift.inverse().apply(p)), b.push_back(sim.inverse().apply(p));
  auto seq = ImageSequence::fromImages({blobs(64, 60, ref), blobs(64, 60, a), blobs(64, 60, b)});
  ASSERT_TRUE(seq);
  const char* names[] = {"m0", "m1", "m2"};
  for (int m = 0; m < 3; ++m) {
    seq->placeMarker(names[m], ref[m]);
    ASSERT_TRUE(seq->moveMarker(names[m], 1, a[m], MarkerSync::kThisFrame));
    ASSERT_TRUE(seq->moveMarker(names[m], 2, b[m], MarkerSync::kThisFrame));
  }
  auto report = seq->alignByMarkers(0, AlignModel::kSimilarity);
  ASSERT_TRUE(report) << report.error().str();
  EXPECT_NEAR(report->frameToReference[2].scale, 1.05, 1e-9);
  EXPECT_LT(report->residualPx[1], 1e-9);
  for (int f = 1; f < 3; ++f) {
    for (int m = 0; m < 3; ++m) {
      EXPECT_NEAR(seq->marker(names[m], f)->x, ref[m].x, 1e-9);
      EXPECT_NEAR(seq->marker(names[m], f)->y, ref[m].y, 1e-9);
    }
    // Pixels agree with the reference away from the borders (bilinear resampling error).
    double maxDiff = 0;
    for (int y = 10; y < 50; ++y)
      for (int x = 10; x < 54; ++x)
        maxDiff = std::max(maxDiff, double(std::abs(seq->frame(f).image.at(x, y, 0) -
                                                    seq->frame(0).image.at(x, y, 0))));
    EXPECT_LT(maxDiff, 0.05) << f;
  }
  auto empty = ImageSequence::fromImages({Image(4, 4, 1), Image(4, 4, 1)});
  EXPECT_FALSE(empty->alignByMarkers(0, AlignModel::kTranslation));
}

TEST(ImageSequence, MedianRemovesImpulsesAndKeepsEdges) {
  // Salt pixels on a step edge vanish; the edge stays exactly where it was.
  Image im(16, 16, 1);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) im.at(x, y, 0) = x < 8 ? 0.2f : 0.8f;
  im.at(3, 3, 0) = 1.0f;
  im.at(12, 9, 0) = 0.0f;
  auto seq = ImageSequence::fromImages({im});
  ASSERT_TRUE(seq->medianDenoise(1));
  const Image& out = seq->frame(0).image;
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) EXPECT_EQ(out.at(x, y, 0), x < 8 ? 0.2f : 0.8f) << x << "," << y;
  EXPECT_FALSE(seq->medianDenoise(0));
}

TEST(ImageSequence, MarkersFromJsonRoundTrip) {
  // Shared and per-frame markers read back as written; bad shapes are refused by name.
  auto seq = ImageSequence::fromImages({Image(8, 8, 1), Image(8, 8, 1)});
  ASSERT_TRUE(seq);
  auto j = nlohmann::json::parse(R"({"markers": {"a": [1, 2], "b": [[3, 4], [5, 6]]}})");
  ASSERT_TRUE(readMarkers(*seq, j, "m.json"));
  EXPECT_EQ(*seq->marker("a", 1), glm::dvec2(1, 2));
  EXPECT_EQ(*seq->marker("b", 1), glm::dvec2(5, 6));
  EXPECT_EQ(markersToJson(*seq)["b"][0][1].get<double>(), 4.0);
  for (const char* bad :
       {R"({"markers": {"a": [1]}})", R"({"markers": {"a": [[1, 2]]}})",
        R"({"markers": {"a": ["x", 2]}})", R"({"marks": {}})", R"({"markers": {}, "extra": 1})"}) {
    auto r = readMarkers(*seq, nlohmann::json::parse(bad), "m.json");
    ASSERT_FALSE(r) << bad;
    EXPECT_EQ(r.error().file, "m.json");
  }
}

}  // namespace
}  // namespace dc::xray
