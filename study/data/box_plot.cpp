#include "study/data/box_plot.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "volume/base/format.h"

namespace dc::study {
namespace {

constexpr Rgb kInk{30, 30, 30};
constexpr Rgb kGrid{225, 225, 225};
constexpr double kLeft = 90, kRight = 20, kTop = 50, kBottom = 90;

Rgb lighter(Rgb c) {
  auto mix = [](std::uint8_t v) { return static_cast<std::uint8_t>(v + (255 - v) * 0.6); };
  return {mix(c.r), mix(c.g), mix(c.b)};
}

Rgb cueColor(const std::string& cue) {
  if (cue == "stereo_motion") return {31, 119, 180};
  if (cue == "motion") return {255, 127, 14};
  if (cue == "stereo") return {44, 160, 44};
  return {120, 120, 120};
}

BoxPlot studyPlot(const StudySummary& s, bool distance, const ExportLabels& l) {
  BoxPlot p;
  const std::string metric = l.label(distance ? "accuracy" : "time");
  p.title = l.titled(metric + " per system and depth cue");
  p.yLabel = distance ? "distance (unit cube)" : "time (s)";
  for (const auto& c : s.cells)
    p.series.push_back(
        {l.label(c.system), l.label(c.cue), distance ? c.distance : c.timeS, cueColor(c.cue)});
  return p;
}

// The value range every box, whisker and outlier fits in, padded by 5%.
std::pair<double, double> valueRange(const std::vector<BoxStats>& stats) {
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& b : stats) {
    if (b.n == 0) continue;
    lo = std::min(lo, b.whiskerLow);
    hi = std::max(hi, b.whiskerHigh);
    for (double o : b.outliers) lo = std::min(lo, o), hi = std::max(hi, o);
  }
  if (!std::isfinite(lo)) return {0.0, 1.0};
  if (hi == lo) return {lo - 0.5 * (std::fabs(lo) + 1.0), hi + 0.5 * (std::fabs(hi) + 1.0)};
  const double pad = 0.05 * (hi - lo);
  return {lo - pad, hi + pad};
}

void drawAxes(Canvas& c, const BoxPlot& p, double lo, double hi) {
  const double w = p.width, h = p.height;
  auto yOf = [&](double v) { return kTop + (hi - v) / (hi - lo) * (h - kTop - kBottom); };
  const double step = niceStep(hi - lo, 6);
  for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * step; t += step) {
    const double y = yOf(t);
    c.line(kLeft, y, w - kRight, y, kGrid, 1.0, "grid");
    c.line(kLeft - 5, y, kLeft, y, kInk, 1.0, "tick");
    c.text(kLeft - 8, y + 4, strf("%g", std::fabs(t) < 1e-12 * step ? 0.0 : t), 10,
           TextAnchor::kEnd, kInk, "tick-label");
  }
  c.line(kLeft, kTop, kLeft, h - kBottom, kInk, 1.0, "axis");
  c.line(kLeft, h - kBottom, w - kRight, h - kBottom, kInk, 1.0, "axis");
  c.text(w / 2, 28, p.title, 16, TextAnchor::kMiddle, kInk, "title");
  c.text(10, kTop - 12, p.yLabel, 10, TextAnchor::kStart, kInk, "y-label");
}

void drawBox(Canvas& c, const BoxStats& b, double x, double halfW, Rgb color,
             const std::function<double(double)>& yOf) {
  c.line(x, yOf(b.whiskerLow), x, yOf(b.q1), kInk, 1.0, "whisker");
  c.line(x, yOf(b.q3), x, yOf(b.whiskerHigh), kInk, 1.0, "whisker");
  c.line(x - halfW / 2, yOf(b.whiskerLow), x + halfW / 2, yOf(b.whiskerLow), kInk, 1.0, "whisker");
  c.line(x - halfW / 2, yOf(b.whiskerHigh), x + halfW / 2, yOf(b.whiskerHigh), kInk, 1.0,
         "whisker");
  c.rect(x - halfW, yOf(b.q3), x + halfW, yOf(b.q1), color, true, lighter(color), "box");
  c.line(x - halfW, yOf(b.median), x + halfW, yOf(b.median), color, 3.0, "median");
  for (double o : b.outliers) c.circle(x, yOf(o), 3.0, color, false, {}, "outlier");
}

}  // namespace

double niceStep(double range, int count) {
  if (!(range > 0.0) || count < 1) return 1.0;
  const double raw = range / count;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return (f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0) * mag;
}

Result<BoxStats> boxStats(std::span<const double> values) {
  if (values.empty()) return makeError(ErrorCode::kBadInput, "a box needs at least one value");
  auto d = describe(values);
  if (!d) return std::unexpected(d.error());
  BoxStats b;
  b.n = d->n, b.q1 = d->q1, b.median = d->median, b.q3 = d->q3, b.mean = d->mean;
  const double iqr = b.q3 - b.q1, lo = b.q1 - 1.5 * iqr, hi = b.q3 + 1.5 * iqr;
  b.whiskerLow = b.q1, b.whiskerHigh = b.q3;
  for (double v : values) {
    if (v < lo || v > hi)
      b.outliers.push_back(v);
    else
      b.whiskerLow = std::min(b.whiskerLow, v), b.whiskerHigh = std::max(b.whiskerHigh, v);
  }
  std::sort(b.outliers.begin(), b.outliers.end());
  return b;
}

Result<Canvas> boxPlotCanvas(const BoxPlot& p) {
  if (p.width < 200 || p.height < 200)
    return makeError(ErrorCode::kBadUsage, "a box plot needs at least 200 × 200 pixels");
  std::vector<BoxStats> stats;
  for (const auto& s : p.series) {
    if (s.values.empty()) {
      stats.push_back({});
      continue;
    }
    auto b = boxStats(s.values);
    if (!b) return std::unexpected(b.error());
    stats.push_back(*b);
  }
  const auto [lo, hi] = valueRange(stats);
  Canvas c(p.width, p.height);
  drawAxes(c, p, lo, hi);
  const double plotW = p.width - kLeft - kRight, base = p.height - kBottom;
  std::size_t groups = 0;
  for (std::size_t i = 0; i < p.series.size(); ++i)
    if (i == 0 || p.series[i].group != p.series[i - 1].group) ++groups;
  // One slot per box plus one empty slot between groups.
  const double slots = static_cast<double>(p.series.size() + (groups > 0 ? groups - 1 : 0));
  const double slot = plotW / std::max(1.0, slots);
  auto yOf = [&](double v) { return kTop + (hi - v) / (hi - lo) * (base - kTop); };
  double at = 0.0, groupStart = 0.0;
  for (std::size_t i = 0; i < p.series.size(); ++i) {
    const bool newGroup = i > 0 && p.series[i].group != p.series[i - 1].group;
    if (newGroup) at += 1.0;
    if (i == 0 || newGroup) groupStart = at;
    const double x = kLeft + (at + 0.5) * slot;
    if (stats[i].n > 0) drawBox(c, stats[i], x, 0.3 * slot, p.series[i].color, yOf);
    c.text(x, base + 18, p.series[i].label, 10, TextAnchor::kMiddle, kInk, "box-label");
    c.text(x, base + 32, strf("n = %zu", stats[i].n), 10, TextAnchor::kMiddle, kInk, "box-n");
    const bool lastOfGroup = i + 1 == p.series.size() || p.series[i + 1].group != p.series[i].group;
    if (lastOfGroup)
      c.text(kLeft + (groupStart + at + 1.0) / 2.0 * slot, base + 62, p.series[i].group, 16,
             TextAnchor::kMiddle, kInk, "group-label");
    at += 1.0;
  }
  return c;
}

Result<std::string> boxPlotSvg(const BoxPlot& plot) {
  auto c = boxPlotCanvas(plot);
  if (!c) return std::unexpected(c.error());
  return c->svg();
}

Result<RgbRaster> boxPlotRaster(const BoxPlot& plot) {
  auto c = boxPlotCanvas(plot);
  if (!c) return std::unexpected(c.error());
  return RgbRaster{c->width(), c->height(), c->raster()};
}

BoxPlot accuracyBoxPlot(const StudySummary& s, const ExportLabels& labels) {
  return studyPlot(s, true, labels);
}
BoxPlot timeBoxPlot(const StudySummary& s, const ExportLabels& labels) {
  return studyPlot(s, false, labels);
}

}  // namespace dc::study
