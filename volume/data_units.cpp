#include "volume/data_units.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include <nlohmann/json.hpp>

#include "volume/base/format.h"
#include "volume/otsu.h"

namespace dc::volume {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A soft-tissue peak 40 HU above water; air −1000 HU.
constexpr double kTissueHu = 40.0, kAirHu = -1000.0;
// The highest plausible 98th percentile of a body in HU, the HU range of aerated lung, and
// the HU above which a voxel counts as bone in the description.
constexpr double kMaxP98Hu = 2500.0, kBoneHu = 1080.0;
constexpr double kLungHu[2] = {-950.0, -600.0};

struct Bins {
  const Histogram& h;
  double w;
  [[nodiscard]] double lo(std::size_t i) const { return h.lo + static_cast<double>(i) * w; }
  [[nodiscard]] double centre(std::size_t i) const { return lo(i) + 0.5 * w; }
};

// Value below which the fraction q of the counted voxels lie (linear within a bin).
double quantile(const Bins& b, const std::vector<std::uint64_t>& c, std::uint64_t total, double q) {
  const double target = q * static_cast<double>(total);
  double acc = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const double next = acc + static_cast<double>(c[i]);
    if (c[i] > 0 && next >= target)
      return b.lo(i) + b.w * std::clamp((target - acc) / c[i], 0.0, 1.0);
    acc = next;
  }
  return b.lo(c.size());
}

std::size_t binOf(const Bins& b, std::size_t n, double v) {
  return std::min(n - 1, static_cast<std::size_t>(std::max(0.0, (v - b.h.lo) / b.w)));
}

// The body's histogram peak, smoothed; nullopt unless it stands clear of the body's low edge
// (CT's soft tissue does; MR's and a vessel map's do not).
std::optional<double> interiorPeak(const Bins& b, const std::vector<std::uint64_t>& c, double p02,
                                   double p98) {
  const std::size_t n = c.size();
  // Smoothed over 1/64 of the range.
  const std::vector<double> s = boxSmoothed(c, std::max<std::size_t>(1, c.size() / 128));
  const auto at = [&](double v) { return binOf(b, n, v); };
  const std::size_t i0 = at(p02), i1 = at(p98);
  std::size_t m = i0;
  for (std::size_t i = i0; i <= i1; ++i)
    if (s[i] > s[m]) m = i;
  const double peak = b.centre(m);
  if (peak < p02 + 0.05 * (p98 - p02) || !(s[m] >= 1.5 * s[i0])) return std::nullopt;
  return peak;
}

// A chest CT's first body peak is the lungs (about −850 HU), not soft tissue. The candidates
// are the peaks above `first` + 10 % of the body's range (and below p98) of the counts
// smoothed twice over 1/32 of the range (wide enough that integer data's empty bins do not
// make peaks), each standing ≥ 1.2× above the valley between it and `first`; highest first.
std::vector<double> laterPeaks(const Bins& b, const std::vector<std::uint64_t>& c, double first,
                               double p02, double p98) {
  const std::size_t n = c.size();
  const std::size_t half = std::max<std::size_t>(1, n / 64);
  const std::vector<double> s = boxSmoothed(boxSmoothed(c, half), half);
  const std::size_t i0 = binOf(b, n, first + 0.1 * (p98 - p02)), i1 = binOf(b, n, p98);
  std::vector<std::pair<double, std::size_t>> found;
  double valley = s[binOf(b, n, first)];
  for (std::size_t i = binOf(b, n, first); i <= i1; ++i) {
    valley = std::min(valley, s[i]);
    const bool local = i > 0 && i + 1 < n && s[i] >= s[i - 1] && s[i] > s[i + 1];
    if (i >= i0 && local && s[i] >= 1.2 * valley) found.emplace_back(s[i], i);
  }
  std::sort(found.begin(), found.end(), std::greater<>());
  std::vector<double> out;
  out.reserve(found.size());
  for (const auto& f : found) out.push_back(b.centre(f.second));
  return out;
}

}  // namespace

std::string_view toString(UnitKind k) {
  return toName(kUnitKindNames, k);
}

DataUnits detectDataUnits(const Histogram& h) {
  DataUnits u;
  const std::size_t n = h.counts.size();
  if (h.total == 0 || n == 0 || !(h.hi > h.lo)) {
    u.basis = "no finite voxel";
    return u;
  }
  const Bins b{h, h.binWidth()};
  const auto total = static_cast<double>(h.total);
  const std::size_t mode = static_cast<std::size_t>(
      std::max_element(h.counts.begin(), h.counts.end()) - h.counts.begin());
  const bool zeroInMode = b.lo(mode) <= 0.0 && 0.0 < b.lo(mode + 1);
  // Background: a single dominant level at the bottom or at zero (padding, a masked map),
  // else everything below Otsu's threshold.
  if (static_cast<double>(h.counts[mode]) >= 0.2 * total && (mode == 0 || zeroInMode)) {
    u.background = zeroInMode ? 0.0 : h.lo;
    u.backgroundLo = mode == 0 ? -kInf : b.lo(mode);
    u.backgroundHi = b.lo(mode + 1);
  } else {
    const std::size_t t = otsuThreshold(h.counts);
    std::size_t m = 0;
    for (std::size_t i = 0; i <= t; ++i)
      if (h.counts[i] > h.counts[m]) m = i;
    u.background = b.centre(m);
    u.backgroundLo = -kInf;
    u.backgroundHi = b.lo(t + 1);
  }
  std::vector<std::uint64_t> body(n, 0);
  std::uint64_t bodyTotal = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (u.inBody(b.centre(i))) {
      body[i] = h.counts[i];
      bodyTotal += h.counts[i];
    }
  u.bodyFraction = static_cast<double>(bodyTotal) / total;
  if (bodyTotal == 0) {  // all background (a constant volume): describe what there is
    body = h.counts;
    bodyTotal = h.total;
  }
  u.bodyP02 = quantile(b, body, bodyTotal, 0.02);
  u.bodyP50 = quantile(b, body, bodyTotal, 0.50);
  u.bodyP98 = quantile(b, body, bodyTotal, 0.98);
  const auto peak = interiorPeak(b, body, u.bodyP02, u.bodyP98);
  u.bodyPeak = peak.value_or(u.bodyP50);

  double air = 0, below = 0, tail = 0;
  const double tissueSpan = u.bodyPeak - u.background;
  for (std::size_t i = 0; i < n; ++i) {
    const double v = b.centre(i), c = static_cast<double>(h.counts[i]);
    if (v >= -1200 && v <= -800) air += c;
    if (v < u.background - 0.02 * std::abs(u.bodyP50 - u.background)) below += c;
    if (tissueSpan > 0 && u.inBody(v) && v >= u.background + 2.0 * tissueSpan) tail += c;
  }
  if (air >= 0.01 * total && u.bodyP50 >= -300 && u.bodyP50 <= 400) {
    u.kind = UnitKind::kHounsfield;
    u.basis = strf("values in HU: %.0f %% of the voxels are air near -1000, body median %.0f",
                   100.0 * air / total, u.bodyP50);
  } else if (peak && tissueSpan > 0 && below < 0.02 * total &&
             tail >= 0.01 * static_cast<double>(bodyTotal)) {
    // Two anchors: the air (background) peak is −1000 HU, the soft-tissue peak +40 HU.
    u.kind = UnitKind::kCtMapped;
    u.huPerValue = (kTissueHu - kAirHu) / tissueSpan;
    u.huOffset = kAirHu - u.huPerValue * u.background;
    std::string lung;
    // No body's 98th percentile lies above kMaxP98Hu (dense bone is 1000..2000 HU): then the
    // first peak was the lungs, and soft tissue is a later peak that maps them near −850 HU.
    if (u.toHu(u.bodyP98) > kMaxP98Hu) {
      for (const double tissue : laterPeaks(b, body, u.bodyPeak, u.bodyP02, u.bodyP98)) {
        const double slope = (kTissueHu - kAirHu) / (tissue - u.background);
        const double offset = kAirHu - slope * u.background;
        const double lungHu = slope * u.bodyPeak + offset;
        if (lungHu >= kLungHu[0] && lungHu <= kLungHu[1] &&
            slope * u.bodyP98 + offset <= kMaxP98Hu) {
          lung = strf(", the lower peak at %g being lung (%.0f HU)", u.bodyPeak, lungHu);
          u.bodyPeak = tissue;
          u.huPerValue = slope;
          u.huOffset = offset;
          break;
        }
      }
    }
    tail = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (u.inBody(b.centre(i)) && u.toHu(b.centre(i)) >= kBoneHu)
        tail += static_cast<double>(h.counts[i]);
    u.basis = strf(
        "CT not in HU: air peak at %g and soft-tissue peak at %g mapped to -1000 and "
        "+40 HU%s, %.1f %% of the body denser (bone)",
        u.background, u.bodyPeak, lung.c_str(), 100.0 * tail / static_cast<double>(bodyTotal));
  } else {
    u.basis = peak ? "no CT histogram (no air below the data or no bone above the tissue peak)"
                   : "no CT histogram (no tissue peak above the background)";
  }
  return u;
}

DataUnits detectDataUnits(const Volume& v) {
  DataUnits u = detectDataUnits(computeHistogram(v, 2048));
  const ValueScaling& s = v.scaling();
  if (s.slope != 1.0 || s.intercept != 0.0)
    u.basis += strf(" (after the file's rescale %g·v%+g)", s.slope, s.intercept);
  return u;
}

std::string describe(const DataUnits& u) {
  std::string s(toString(u.kind));
  if (u.kind == UnitKind::kCtMapped) s += strf(" (HU = %.4g·v%+.4g)", u.huPerValue, u.huOffset);
  s += strf(
      ": background %.4g, body %.0f %% of the voxels, body percentiles 2/50/98 = %.4g/%.4g/%.4g; ",
      u.background, 100.0 * u.bodyFraction, u.bodyP02, u.bodyP50, u.bodyP98);
  return s + u.basis;
}

nlohmann::json toJson(const DataUnits& u) {
  nlohmann::json j{
      {"kind", std::string(toString(u.kind))},
      {"background", u.background},
      {"body_fraction", u.bodyFraction},
      {"body_percentiles", {{"p2", u.bodyP02}, {"p50", u.bodyP50}, {"p98", u.bodyP98}}},
      {"body_peak", u.bodyPeak},
      {"basis", u.basis}};
  if (u.isCt()) j["hu_from_value"] = {{"slope", u.huPerValue}, {"intercept", u.huOffset}};
  return j;
}

Result<Volume> bodyOnly(const Volume& v, const DataUnits& u) {
  auto out = Volume::allocate(v.dims(), ScalarType::kF32, "body mask");
  if (!out) return std::unexpected(out.error());
  out->setWorldFromVoxel(v.worldFromVoxel());
  auto dst = out->voxels<float>();
  const ValueScaling s = v.scaling();
  std::vector<std::uint8_t> inside(dst.size());
  visitVoxels(v, [&](auto src) {
    for (std::size_t i = 0; i < src.size(); ++i) {
      const double x = s.apply(static_cast<double>(src[i]));
      inside[i] = std::isfinite(x) && u.inBody(x);
      dst[i] = static_cast<float>(x);
    }
  });
  // Two erosions by the six face neighbours; the volume's own faces do not erode.
  const Dims d = v.dims();
  const std::int64_t step[3] = {1, d[0], d[0] * d[1]};
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<std::uint8_t> next = inside;
    for (std::int64_t k = 0, n = 0; k < d[2]; ++k)
      for (std::int64_t j = 0; j < d[1]; ++j)
        for (std::int64_t i = 0; i < d[0]; ++i, ++n) {
          if (!inside[n]) continue;
          const std::int64_t at[3] = {i, j, k};
          for (int a = 0; a < 3 && next[n]; ++a) {
            if (at[a] > 0 && !inside[n - step[a]]) next[n] = 0;
            if (at[a] + 1 < d[a] && !inside[n + step[a]]) next[n] = 0;
          }
        }
    inside.swap(next);
  }
  for (std::size_t i = 0; i < dst.size(); ++i)
    if (!inside[i]) dst[i] = std::numeric_limits<float>::quiet_NaN();
  return out;
}

}  // namespace dc::volume
