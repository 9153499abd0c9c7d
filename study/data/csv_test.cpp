// The tidy-CSV reader: quoting, line endings, and errors that point at file and line.
#include "study/data/csv.h"

#include <gtest/gtest.h>

#include <string>

#include "study/data/trial_csv.h"

namespace dc::study {
namespace {

TEST(Csv, QuotedFieldsAndCrlf) {
  // Quoted commas, doubled quotes, embedded newlines and CRLF endings read back exactly.
  auto t = parseCsv("a,b,c\r\n1,\"x, y\",\"say \"\"hi\"\"\"\r\n2,\"two\nlines\",z\r\n", "t.csv");
  ASSERT_TRUE(t) << t.error().str();
  ASSERT_EQ(t->rows(), 2u);
  EXPECT_EQ(t->cell(0, 1), "x, y");
  EXPECT_EQ(t->cell(0, 2), "say \"hi\"");
  EXPECT_EQ(t->cell(1, 1), "two\nlines");
  EXPECT_EQ(t->line(1), 3);
  EXPECT_EQ(*t->column("c"), 2u);
}

TEST(Csv, OutOfRangeCellsNameLineAndColumn) {
  // 1e400 and -1e400 are refused at their file:line and column; 1e308 and -1.5e308 are
  // finite values and read as such, and a 37-digit decimal is a number.
  auto t = parseCsv("g,v\nA,1\nB,1e400\nC,-1e400\n", "big.csv");
  ASSERT_TRUE(t);
  auto d = t->decimals(1);
  ASSERT_FALSE(d);
  EXPECT_EQ(d.error().str(),
            "big.csv:3: column 'v': value '1e400' is beyond the range of a double (+-1.8e308)");
  EXPECT_EQ(d.error().exitStatus(), 2);
  auto neg = parseCsv("g,v\nA,1\nC,-1e400\n", "neg.csv");
  ASSERT_TRUE(neg);
  auto n = neg->decimals(1);
  ASSERT_FALSE(n);
  EXPECT_EQ(n.error().str(),
            "neg.csv:3: column 'v': value '-1e400' is beyond the range of a double (+-1.8e308)");
  auto ok = parseCsv("v\n1e308\n-1.5e308\n1234567890123456789012345678901234567\n", "ok.csv");
  ASSERT_TRUE(ok);
  auto v = ok->decimals(0);
  ASSERT_TRUE(v) << v.error().str();
  EXPECT_EQ((*v)[0].approx, 1e308);
  EXPECT_EQ((*v)[1].approx, -1.5e308);
  EXPECT_EQ((*v)[2].approx, 1234567890123456789012345678901234567.0);
}

TEST(Csv, BlankLinesNoTrailingNewlineAndBom) {
  // A BOM, blank lines and a missing final newline are tolerated.
  auto t = parseCsv("\xEF\xBB\xBFg,v\n\nA,1\n\nB,2", "t.csv");
  ASSERT_TRUE(t) << t.error().str();
  EXPECT_EQ(t->header()[0], "g");
  ASSERT_EQ(t->rows(), 2u);
  EXPECT_EQ(t->cell(1, 0), "B");
  EXPECT_EQ(t->line(1), 5);
}

TEST(Csv, ErrorsNameFileAndLine) {
  // Ragged rows, unclosed quotes, stray quotes and bad numbers are reported with file:line.
  auto ragged = parseCsv("a,b\n1,2\n3\n", "r.csv");
  ASSERT_FALSE(ragged);
  EXPECT_EQ(ragged.error().str(), "r.csv:3: row has 1 fields but the header has 2");
  auto open = parseCsv("a,b\n1,\"2\n3,4\n", "q.csv");
  ASSERT_FALSE(open);
  EXPECT_EQ(open.error().line, 2);
  EXPECT_FALSE(parseCsv("a\nx\"y\n", "s.csv"));
  EXPECT_FALSE(parseCsv("", "e.csv"));
  auto t = parseCsv("g,v\nA,1.5\nB,abc\n", "n.csv");
  ASSERT_TRUE(t);
  auto d = t->decimals(1);
  ASSERT_FALSE(d);
  EXPECT_EQ(d.error().str(), "n.csv:3: column 'v': 'abc' is not a number");
  EXPECT_EQ(d.error().exitStatus(), 2);
  auto missing = t->column("w");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("columns: g, v"), std::string::npos);
}

TEST(Csv, NonFiniteRejectedUnlessAllowed) {
  // nan/inf cells are an input error by default, with their line.
  auto t = parseCsv("v\n1\nnan\ninf\n", "f.csv");
  ASSERT_TRUE(t);
  auto strict = t->decimals(0);
  ASSERT_FALSE(strict);
  EXPECT_EQ(strict.error().line, 3);
  auto lax = t->decimals(0, true);
  ASSERT_TRUE(lax);
  EXPECT_EQ((*lax)[2].kind, Decimal::Kind::kPosInf);
}

TEST(Csv, LargeColumnReportsTheFirstBadRowInFileOrder) {
  // Over several parallel chunks of rows, every value is read and, of two bad rows in
  // different chunks, the earlier one in the file is reported.
  const int rows = 300000;
  std::string text = "v\n";
  for (int r = 0; r < rows; ++r) text += std::to_string(r) + "\n";
  auto good = parseCsv(text, "big.csv");
  ASSERT_TRUE(good) << good.error().str();
  auto values = good->decimals(0);
  ASSERT_TRUE(values) << values.error().str();
  ASSERT_EQ(values->size(), static_cast<std::size_t>(rows));
  for (int r = 0; r < rows; r += 997) EXPECT_EQ((*values)[r].approx, r);
  EXPECT_EQ(values->back().approx, rows - 1);
  const std::string late = "\n250000\n", early = "\n70000\n";
  text.replace(text.find(late), late.size(), "\nlate\n");
  text.replace(text.find(early), early.size(), "\nearly\n");
  auto bad = parseCsv(text, "big.csv");
  ASSERT_TRUE(bad) << bad.error().str();
  auto d = bad->decimals(0);
  ASSERT_FALSE(d);
  EXPECT_EQ(d.error().str(), "big.csv:70002: column 'v': 'early' is not a number");
}

TEST(Csv, FieldQuotingRoundTrips) {
  // The writer's quoting (trial_csv.h) reads back to the same text through this parser.
  EXPECT_EQ(csvField("plain"), "plain");
  EXPECT_EQ(csvField("a,b"), "\"a,b\"");
  const std::string tricky = "he said \"x\",\nthen left";
  auto t = parseCsv("h\n" + csvField(tricky) + "\n", "rt.csv");
  ASSERT_TRUE(t);
  EXPECT_EQ(t->cell(0, 0), tricky);
}

TEST(Csv, MissingFileIsInputError) {
  // A file that cannot be opened exits 2 with its name.
  auto t = readCsv("no/such/file.csv");
  ASSERT_FALSE(t);
  EXPECT_EQ(t.error().file, "no/such/file.csv");
  EXPECT_EQ(t.error().exitStatus(), 2);
}

TEST(Csv, WhereKeepsTheMatchingRowsAndTheirLines) {
  // --where filters: values of one column are alternatives, different columns must all
  // match; the kept rows keep their file lines for later messages.
  auto t = parseCsv(
      "system,cue,v\nxray,stereo,1\nvolume,stereo,2\nxray,motion,3\n"
      "xray,stereo,x\n",
      "w.csv");
  ASSERT_TRUE(t) << t.error().str();
  const std::vector<RowFilter> one = {{"system", "xray"}, {"cue", "stereo"}};
  auto a = t->where(one);
  ASSERT_TRUE(a) << a.error().str();
  ASSERT_EQ(a->rows(), 2u);
  EXPECT_EQ(a->cell(0, 2), "1");
  EXPECT_EQ(a->line(1), 5);
  const auto bad = a->decimals(2);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().str().find("w.csv:5"), std::string::npos) << bad.error().str();
  const std::vector<RowFilter> either = {{"cue", "stereo"}, {"cue", "motion"}};
  auto b = t->where(either);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->rows(), 4u);
  const std::vector<RowFilter> none = {{"system", "ct"}};
  auto c = t->where(none);
  ASSERT_FALSE(c);
  EXPECT_NE(c.error().str().find("no rows match --where system=ct"), std::string::npos);
  const std::vector<RowFilter> unknown = {{"station", "a"}};
  auto d = t->where(unknown);
  ASSERT_FALSE(d);
  EXPECT_NE(d.error().str().find("no column 'station'"), std::string::npos);
}

TEST(Csv, RowFilterSyntax) {
  // COLUMN=VALUE splits at the first '='; an empty value is allowed, a missing '=' or
  // column is a usage error quoting the text.
  auto f = parseRowFilter("label=a=b");
  ASSERT_TRUE(f);
  EXPECT_EQ(f->column, "label");
  EXPECT_EQ(f->value, "a=b");
  auto empty = parseRowFilter("note=");
  ASSERT_TRUE(empty);
  EXPECT_EQ(empty->value, "");
  for (const char* bad : {"system", "=xray", ""}) {
    auto r = parseRowFilter(bad);
    ASSERT_FALSE(r) << bad;
    EXPECT_EQ(r.error().code, ErrorCode::kBadUsage);
  }
}

}  // namespace
}  // namespace dc::study
