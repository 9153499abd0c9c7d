#include "study/data/posthoc.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "study/data/anova.h"
#include "study/data/descriptive.h"
#include "study/data/studentized_range.h"
#include "volume/base/format.h"

namespace dc::study {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

PValue scaled(PValue p, double factor) {
  if (p.belowFloor()) return {0.0, std::min(1.0, p.bound * factor)};
  return {std::min(1.0, p.p * factor), 0.0};
}

}  // namespace

void adjustPValues(std::vector<PairComparison>& pairs, Adjustment adjustment) {
  const double m = static_cast<double>(pairs.size());
  if (adjustment == Adjustment::kBonferroni) {
    for (auto& c : pairs) c.pAdjusted = scaled(c.p, m);
    return;
  }
  std::vector<std::size_t> order(pairs.size());
  std::iota(order.begin(), order.end(), 0);
  auto key = [&](std::size_t i) { return pairs[i].p.belowFloor() ? 0.0 : pairs[i].p.p; };
  std::stable_sort(order.begin(), order.end(), [&](auto i, auto j) { return key(i) < key(j); });
  PValue running{0.0, 0.0};
  for (std::size_t r = 0; r < order.size(); ++r) {
    PValue adj = scaled(pairs[order[r]].p, m - static_cast<double>(r));
    if (std::isnan(adj.p)) {
      pairs[order[r]].pAdjusted = adj;
      continue;
    }
    // Holm's adjusted values never decrease along the sorted order.
    const double v = adj.belowFloor() ? adj.bound : adj.p;
    const double prev = running.belowFloor() ? running.bound : running.p;
    if (v < prev) adj = running;
    running = adj;
    pairs[order[r]].pAdjusted = adj;
  }
}

Result<std::vector<PairComparison>> tukeyHsd(std::span<const std::vector<double>> input,
                                             double confidence) {
  // q is scale-free: compute on the values times 2^-e, scale differences and limits back.
  const int e = magnitudeExponent(input);
  const auto scaled = scaledByPowerOfTwo(input, e);
  const std::span<const std::vector<double>> groups = scaled;
  auto anova = oneWayAnova(groups);
  if (!anova) return std::unexpected(anova.error());
  const int k = static_cast<int>(groups.size());
  const double df = anova->dfWithin, ms = anova->msWithin;
  const double qCrit = studentizedRangeUpperQuantile(1.0 - confidence, k, df);
  std::vector<double> means(groups.size());
  for (std::size_t g = 0; g < groups.size(); ++g) means[g] = accurateMean(groups[g]);
  std::vector<PairComparison> out;
  for (std::size_t a = 0; a < groups.size(); ++a)
    for (std::size_t b = a + 1; b < groups.size(); ++b) {
      PairComparison c;
      c.a = a;
      c.b = b;
      c.df = df;
      c.diff = means[a] - means[b];
      const double se = std::sqrt(0.5 * ms *
                                  (1.0 / static_cast<double>(groups[a].size()) +
                                   1.0 / static_cast<double>(groups[b].size())));
      // No spread within groups: a difference is infinitely many standard errors (p = 0,
      // reported as below the floor, as fUpper does for F = inf); no difference is 0/0.
      c.statistic = se > 0.0 ? std::fabs(c.diff) / se
                             : (c.diff == 0.0 ? kNaN : std::numeric_limits<double>::infinity());
      if (std::isinf(c.statistic)) {
        c.p = {0.0, kPFloor};
      } else {
        const double sf = studentizedRangeSf(c.statistic, k, df);
        c.p = std::isnan(sf) ? PValue{kNaN, 0.0}
                             : (sf < kPFloor ? PValue{0.0, kPFloor} : PValue{sf, 0.0});
      }
      c.pAdjusted = c.p;
      c.ciLow = std::ldexp(c.diff - qCrit * se, e);
      c.ciHigh = std::ldexp(c.diff + qCrit * se, e);
      c.diff = std::ldexp(c.diff, e);
      out.push_back(c);
    }
  return out;
}

Result<std::vector<PairComparison>> pairedTTests(std::span<const std::vector<double>> data,
                                                 Adjustment adjustment) {
  if (data.size() < 2)
    return makeError(ErrorCode::kBadInput, "paired t-tests need at least two subjects");
  const std::size_t k = data[0].size();
  if (k < 2) return makeError(ErrorCode::kBadInput, "paired t-tests need two conditions");
  for (const auto& row : data) {
    if (row.size() != k) return makeError(ErrorCode::kBadInput, "ragged subject rows");
    for (double v : row)
      if (!std::isfinite(v)) return makeError(ErrorCode::kBadInput, "a value is not finite");
  }
  std::vector<PairComparison> out;
  const double n = static_cast<double>(data.size());
  // On the values times 2^-e, so differences and their squares stay finite at any magnitude.
  const int e = magnitudeExponent(data);
  const auto scaled = scaledByPowerOfTwo(data, e);
  for (std::size_t a = 0; a < k; ++a)
    for (std::size_t b = a + 1; b < k; ++b) {
      std::vector<double> d(data.size());
      for (std::size_t i = 0; i < data.size(); ++i) d[i] = scaled[i][a] - scaled[i][b];
      PairComparison c;
      c.a = a;
      c.b = b;
      c.df = n - 1.0;
      c.diff = accurateMean(d);
      const double se = std::sqrt(centredSumSquares(d, c.diff) / (n - 1.0) / n);
      // A zero SE: every difference equal; t is ±inf unless they are all zero (NaN).
      c.statistic =
          se > 0.0
              ? c.diff / se
              : (c.diff == 0.0 ? kNaN
                               : std::copysign(std::numeric_limits<double>::infinity(), c.diff));
      c.p = tTwoSided(c.statistic, c.df);
      const double tc = tUpperQuantile(0.025, c.df);
      c.ciLow = std::ldexp(c.diff - tc * se, e);
      c.ciHigh = std::ldexp(c.diff + tc * se, e);
      c.diff = std::ldexp(c.diff, e);
      out.push_back(c);
    }
  adjustPValues(out, adjustment);
  return out;
}

Result<std::vector<PairComparison>> pooledTTests(std::span<const std::vector<double>> groups,
                                                 Adjustment adjustment) {
  auto anova = oneWayAnova(groups);
  if (!anova) return std::unexpected(anova.error());
  std::vector<PairComparison> out;
  const double ms = anova->msWithin, df = anova->dfWithin;
  for (std::size_t a = 0; a < groups.size(); ++a)
    for (std::size_t b = a + 1; b < groups.size(); ++b) {
      PairComparison c;
      c.a = a;
      c.b = b;
      c.df = df;
      c.diff = accurateMean(groups[a]) - accurateMean(groups[b]);
      const double se = std::sqrt(ms * (1.0 / static_cast<double>(groups[a].size()) +
                                        1.0 / static_cast<double>(groups[b].size())));
      c.statistic = se > 0.0 ? c.diff / se : kNaN;
      c.p = tTwoSided(c.statistic, df);
      const double tc = tUpperQuantile(0.025, df);
      c.ciLow = c.diff - tc * se;
      c.ciHigh = c.diff + tc * se;
      out.push_back(c);
    }
  adjustPValues(out, adjustment);
  return out;
}

}  // namespace dc::study
