// The CSV-to-report path at the edges: values near the double range, exactly additive
// decimal designs, and the JSON forms of inf and NaN.
#include "study/data/stats_report.h"

#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "study/data/csv_analysis.h"
#include "volume/base/format.h"

namespace dc::study {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Result<AnovaReport> anova(const std::string& csv, bool subjects) {
  auto t = parseCsv(csv, "t.csv");
  if (!t) return std::unexpected(t.error());
  return anovaFromCsv(*t, "g", "v", subjects ? std::optional<std::string_view>("s") : std::nullopt);
}

TEST(StatsReport, ValuesNearTheDoubleMaximum) {
  // 1e308 and -1.5e308 in one column are analysed (not refused as "not finite"), and F equals
  // that of the same design at unit scale.
  auto big =
      anova("g,v\nA,1e308\nA,0.9e308\nA,0.95e308\nB,-1.5e308\nB,-1.4e308\nB,-1.3e308\n", false);
  ASSERT_TRUE(big) << big.error().str();
  auto unit = anova("g,v\nA,1\nA,0.9\nA,0.95\nB,-1.5\nB,-1.4\nB,-1.3\n", false);
  ASSERT_TRUE(unit);
  EXPECT_NEAR(big->oneWay.f, unit->oneWay.f, 1e-12 * unit->oneWay.f);
  EXPECT_NEAR(big->oneWay.p.p, unit->oneWay.p.p, 1e-12 * unit->oneWay.p.p);
  EXPECT_NEAR(big->groupStats[1].mean, -1.4e308, 1e-12 * 1.4e308);
  EXPECT_NEAR(big->groupStats[1].sd, 0.1e308, 1e-12 * 0.1e308);
}

TEST(StatsReport, AdditiveDecimalDesignHasInfiniteF) {
  // Subject + condition effects in decimals: the error SS is exactly 0 in the input, so the
  // repeated-measures F is +inf with p = 0, although the doubles of 0.1, 0.35, ... leave
  // rounding residue; one cell off by 0.001 gives a finite F.
  const int a[] = {10, 25, 70, 105}, b[] = {0, 30, 65};  // hundredths
  std::string csv = "s,g,v\n", off = "s,g,v\n";
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j) {
      const int x = a[i] + b[j];
      csv += strf("s%d,c%d,%d.%02d\n", i, j, x / 100, x % 100);
      const int y = 10 * x + (i == 2 && j == 1 ? 1 : 0);  // thousandths
      off += strf("s%d,c%d,%d.%03d\n", i, j, y / 1000, y % 1000);
    }
  auto r = anova(csv, true);
  ASSERT_TRUE(r) << r.error().str();
  ASSERT_TRUE(r->repeated);
  EXPECT_EQ(r->repeated->f, kInf);
  EXPECT_EQ(r->repeated->p.p, 0.0);
  EXPECT_EQ(r->repeated->ssError, 0.0);
  EXPECT_TRUE(r->subjects->exactlyAdditive);
  // The same cells as doubles do not cancel exactly: the exact decision is what gives inf.
  auto rounded = repeatedMeasuresAnova(r->subjects->cells);
  ASSERT_TRUE(rounded);
  EXPECT_GT(rounded->ssError, 0.0);
  auto j = toJson(*r);
  EXPECT_EQ(j["rm_F"], "inf");
  EXPECT_EQ(j["rm_p"], 0.0);
  auto o = anova(off, true);
  ASSERT_TRUE(o) << o.error().str();
  EXPECT_FALSE(o->subjects->exactlyAdditive);
  EXPECT_TRUE(std::isfinite(o->repeated->f));
  EXPECT_GT(o->repeated->f, 0.0);
}

TEST(StatsReport, JsonTellsInfFromNaN) {
  // F = +inf (no spread within groups) is the string "inf"; the undefined F of all-equal
  // values is null; -inf is "-inf"; finite numbers stay numbers.
  EXPECT_EQ(jsonNumber(kInf), "inf");
  EXPECT_EQ(jsonNumber(-kInf), "-inf");
  EXPECT_TRUE(jsonNumber(std::nan("")).is_null());
  EXPECT_EQ(jsonNumber(2.5), 2.5);
  auto flat = anova("g,v\nA,1\nA,1\nB,2\nB,2\n", false);
  ASSERT_TRUE(flat);
  auto j = toJson(*flat);
  EXPECT_EQ(j["F"], "inf");
  EXPECT_EQ(j["p"], 0.0);
  EXPECT_EQ(j["tukey"][0]["q"], "inf");
  auto equal = anova("g,v\nA,2\nA,2\nB,2\nB,2\n", false);
  ASSERT_TRUE(equal);
  EXPECT_TRUE(toJson(*equal)["F"].is_null());
}

TEST(StatsReport, JsonOfLabelsThatAreNotUtf8) {
  // A Latin-1 label cannot go into JSON as it is: dumpJson writes U+FFFD for the bad byte.
  auto r = anova("g,v\ncaf\xE9,1\ncaf\xE9,2\nB,3\nB,5\n", false);
  ASSERT_TRUE(r);
  const std::string text = dumpJson(toJson(*r));
  EXPECT_NE(text.find("caf\xEF\xBF\xBD"), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(text)["groups"][0]["name"], "caf\xEF\xBF\xBD");
}

}  // namespace
}  // namespace dc::study
