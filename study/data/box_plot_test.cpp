// Box plots: Tukey box statistics, and the SVG and raster back ends agreeing on one layout.
#include "study/data/box_plot.h"

#include <cmath>

#include <gtest/gtest.h>

#include "study/data/study_test_data.h"

namespace dc::study {
namespace {

TEST(BoxStats, QuartilesWhiskersOutliers) {
  // Whiskers stop at the furthest value within 1.5 IQR; values beyond are outliers.
  std::vector<double> v{1, 2, 3, 4, 5, 6, 7, 8, 100};
  auto b = boxStats(v);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->median, 5.0);
  EXPECT_EQ(b->q1, 3.0);
  EXPECT_EQ(b->q3, 7.0);
  EXPECT_EQ(b->whiskerLow, 1.0);
  EXPECT_EQ(b->whiskerHigh, 8.0);
  ASSERT_EQ(b->outliers.size(), 1u);
  EXPECT_EQ(b->outliers[0], 100.0);
  auto one = boxStats(std::vector<double>{2.5});
  ASSERT_TRUE(one);
  EXPECT_EQ(one->whiskerLow, 2.5);
  EXPECT_FALSE(boxStats(std::vector<double>{}));
  EXPECT_FALSE(boxStats(std::vector<double>{1, NAN}));
}

TEST(BoxPlot, SvgHasOneBoxPerCellAndLabels) {
  // The study figure has six boxes (2 systems × 3 cues), their labels and group names.
  auto s = summarizeTrials(test::syntheticTrials(3, 5));
  auto svg = boxPlotSvg(accuracyBoxPlot(s));
  ASSERT_TRUE(svg) << svg.error().str();
  auto count = [&](const std::string& needle) {
    std::size_t n = 0;
    for (auto p = svg->find(needle); p != std::string::npos; p = svg->find(needle, p + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("class=\"box\""), 6u);
  EXPECT_EQ(count("class=\"median\""), 6u);
  EXPECT_NE(svg->find(">X-ray</text>"), std::string::npos);
  EXPECT_NE(svg->find(">Stereo &amp; Motion</text>"), std::string::npos);
  EXPECT_EQ(svg.value().rfind("<svg", 0), 0u);
}

TEST(BoxPlot, RasterDrawsTheSameBoxes) {
  // In the raster, the pixel at each box's centre on its median line has the cue colour,
  // and a pixel just inside the box (off the median) has the lighter fill.
  BoxPlot p;
  p.series.push_back({"G", "a", {1, 2, 3, 4, 5}, {200, 0, 0}});
  p.series.push_back({"G", "b", {3, 4, 5, 6, 7}, {0, 0, 200}});
  auto canvas = boxPlotCanvas(p);
  ASSERT_TRUE(canvas);
  auto r = boxPlotRaster(p);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->rgb.size(), static_cast<std::size_t>(r->width * r->height * 3));
  int medians = 0;
  for (const Shape& s : canvas->shapes()) {
    if (s.cssClass != "median") continue;
    ++medians;
    const int x = static_cast<int>(std::lround((s.x0 + s.x1) / 2));
    const int y = static_cast<int>(std::lround(s.y0));
    const std::size_t i = (static_cast<std::size_t>(y) * r->width + x) * 3;
    EXPECT_EQ(Rgb(r->rgb[i], r->rgb[i + 1], r->rgb[i + 2]), s.stroke);
    const std::size_t j = (static_cast<std::size_t>(y + 8) * r->width + x) * 3;
    EXPECT_NE(Rgb(r->rgb[j], r->rgb[j + 1], r->rgb[j + 2]), (Rgb{255, 255, 255}));
  }
  EXPECT_EQ(medians, 2);
}

TEST(BoxPlot, EmptyAndConstantSeries) {
  // An empty cell draws no box but keeps its label; constant data still get an axis range.
  BoxPlot p;
  p.series.push_back({"G", "empty", {}, {0, 0, 0}});
  p.series.push_back({"G", "flat", {2, 2, 2}, {0, 0, 0}});
  auto svg = boxPlotSvg(p);
  ASSERT_TRUE(svg);
  EXPECT_NE(svg->find("n = 0"), std::string::npos);
  EXPECT_EQ(svg->find("NaN"), std::string::npos);
  BoxPlot tiny = p;
  tiny.width = 10;
  EXPECT_FALSE(boxPlotRaster(tiny));
}

TEST(BoxPlot, NiceSteps) {
  // Tick steps are 1, 2 or 5 times a power of ten.
  EXPECT_DOUBLE_EQ(niceStep(1.0, 5), 0.2);
  EXPECT_DOUBLE_EQ(niceStep(0.07, 6), 0.01);
  EXPECT_DOUBLE_EQ(niceStep(300.0, 6), 50.0);
}

}  // namespace
}  // namespace dc::study
