// Box plots of accuracy and of time per system × cue (seed 004 Figures 54 and 55): Tukey
// boxes (quartiles type 7, whiskers to the furthest value within 1.5 IQR, outliers beyond),
// drawn into a Canvas that renders to SVG and to an RGB raster.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "study/data/export_labels.h"
#include "study/data/plot_canvas.h"
#include "study/data/study_summary.h"
#include "volume/base/result.h"

namespace dc::study {

struct BoxStats {
  std::size_t n = 0;
  double q1 = 0, median = 0, q3 = 0, mean = 0;
  double whiskerLow = 0, whiskerHigh = 0;  // furthest values within [q1 − 1.5 IQR, q3 + 1.5 IQR]
  std::vector<double> outliers;
};

// Errors: no values, or a non-finite value.
[[nodiscard]] Result<BoxStats> boxStats(std::span<const double> values);

struct BoxSeries {
  std::string group;  // boxes of one group (system) sit together under its label
  std::string label;  // the box's own label (cue)
  std::vector<double> values;
  Rgb color;
};

struct BoxPlot {
  std::string title, yLabel;
  std::vector<BoxSeries> series;
  int width = 900, height = 540;
};

// Empty series are drawn as a label with n = 0 and no box.
[[nodiscard]] Result<Canvas> boxPlotCanvas(const BoxPlot& plot);

struct RgbRaster {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // 3 bytes per pixel, row 0 at the top
};
[[nodiscard]] Result<std::string> boxPlotSvg(const BoxPlot& plot);
[[nodiscard]] Result<RgbRaster> boxPlotRaster(const BoxPlot& plot);

// The study's two figures: distance (accuracy) and time per system × cue.
[[nodiscard]] BoxPlot accuracyBoxPlot(const StudySummary& s, const ExportLabels& labels = {});
[[nodiscard]] BoxPlot timeBoxPlot(const StudySummary& s, const ExportLabels& labels = {});

// A "nice" tick step (1, 2 or 5 × 10^k) for about `count` ticks over a range.
[[nodiscard]] double niceStep(double range, int count);

}  // namespace dc::study
