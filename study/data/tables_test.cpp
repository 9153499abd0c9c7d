// The LaTeX tables are ready for a paper: booktabs rules, \small, the Markdown's columns, a
// width that fits a one-column article page (estimated with Computer Modern's metrics, as no
// TeX is installed here), titles and labels from the protocol, and no internal jargon.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include <gtest/gtest.h>

#include "study/data/export_labels.h"
#include "study/data/study_test_data.h"
#include "study/data/tables.h"

namespace dc::study {
namespace {

// Width in em of text set in Computer Modern Roman 10 pt (cmr10 advance widths; letters at
// the widest of their kind, so the estimate errs wide).
double emWidth(const std::string& text) {
  double w = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '-' && i + 1 < text.size() && text[i + 1] == '-') {
      w += 0.5;  // en dash
      ++i;
    } else if (std::isdigit(static_cast<unsigned char>(c))) {
      w += 0.5;
    } else if (c == '.' || c == ',' || c == ':' || c == ';' || c == '\'') {
      w += 0.278;
    } else if (c == '-') {
      w += 0.778;  // a minus sign in the numbers' cells
    } else if (c == '+' || c == '<' || c == '=') {
      w += 0.778;
    } else if (c == ' ') {
      w += 0.333;
    } else if (c == '[' || c == ']' || c == '(' || c == ')') {
      w += 0.389;
    } else if (std::isupper(static_cast<unsigned char>(c))) {
      w += 0.75;
    } else if (c == 'm' || c == 'w') {
      w += 0.833;
    } else {
      w += 0.556;
    }
  }
  return w;
}

// A cell's visible text: math shifts, braces and the commands we write removed.
std::string visible(std::string cell) {
  for (const char* cmd : {"\\textit", "\\times", "\\%", "\\&", "\\_"}) {
    for (auto p = cell.find(cmd); p != std::string::npos; p = cell.find(cmd)) {
      const std::string keep = std::string(cmd) == "\\times" ? "x" : std::string(cmd).substr(1);
      cell.replace(p, std::string(cmd).size(), keep.size() == 1 ? keep : "");
    }
  }
  std::string out;
  for (char c : cell)
    if (c != '$' && c != '{' && c != '}' && c != '^') out += c;
  while (!out.empty() && out.front() == ' ') out.erase(out.begin());
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

// The tabular's natural width in pt: each column as wide as its widest cell (rows that span
// columns with \multicolumn are left out), 3 pt gaps either side, none at the outer edges.
double tabularWidthPt(const std::string& tex, double fontPt) {
  const auto begin = tex.find("\\midrule"), end = tex.find("\\bottomrule");
  std::vector<std::string> rows;
  // The column header is above the first \midrule, the body between it and \bottomrule.
  const auto header = tex.rfind("\\\\", begin);
  const auto headerStart = tex.rfind('\n', header);
  rows.push_back(tex.substr(headerStart + 1, header - headerStart - 1));
  std::istringstream body(tex.substr(begin, end - begin));
  for (std::string line; std::getline(body, line);)
    if (line.find(" & ") != std::string::npos && line.find("\\multicolumn") == std::string::npos)
      rows.push_back(line.substr(0, line.rfind("\\\\")));
  std::vector<double> widths;
  for (const std::string& row : rows) {
    std::size_t col = 0, from = 0;
    for (;;) {
      const auto amp = row.find(" & ", from);
      const std::string cell = row.substr(from, amp == std::string::npos ? amp : amp - from);
      if (widths.size() <= col) widths.push_back(0);
      widths[col] = std::max(widths[col], emWidth(visible(cell)) * fontPt);
      ++col;
      if (amp == std::string::npos) break;
      from = amp + 3;
    }
  }
  double total = 0;
  for (double w : widths) total += w;
  return total + 6.0 * static_cast<double>(widths.size() - 1);
}

// Trials at the wide end of what a study gives: three-digit times and r near -1.
std::vector<TrialRecord> wideTrials() {
  auto trials = test::syntheticTrials(6, 5);
  for (std::size_t i = 0; i < trials.size(); ++i) {
    trials[i].timeS = 200.0 + 90.0 * std::sin(static_cast<double>(i));
    trials[i].distance = 0.09 - 0.0003 * trials[i].timeS + 0.001 * std::cos(i * 1.7);
  }
  return trials;
}

TEST(LatexTables, FitAOneColumnArticlePage) {
  // Tables 4 and 5 at \small (9 pt) are at most 345 pt wide, the text width of a 10 pt article.
  const StudySummary s = summarizeTrials(wideTrials());
  const std::string t4 = table4Latex(s), t5 = table5Latex(s);
  const double w4 = tabularWidthPt(t4, 9.0), w5 = tabularWidthPt(t5, 9.0);
  EXPECT_LE(w4, 345.0) << t4;
  EXPECT_LE(w5, 345.0) << t5;
  RecordProperty("table4_pt", std::to_string(w4));
  RecordProperty("table5_pt", std::to_string(w5));
  // The estimate is not vacuous: the old table's header alone came to more.
  EXPECT_GT(emWidth("System & PDC case & n & Mean & Std dev & Median & Q1--Q3 & Mean & Std dev & "
                    "Median & Q1--Q3") *
                10.0,
            345.0);
}

TEST(LatexTables, BooktabsSmallAndTheMarkdownColumns) {
  // booktabs rules and \small; Table 5 carries r, t, df, p, CI and significance like the
  // Markdown; the cue legend spells out the abbreviations.
  const StudySummary s = summarizeTrials(test::syntheticTrials(4, 4));
  for (const std::string& tex : {table4Latex(s), table5Latex(s)}) {
    for (const char* part : {"\\toprule", "\\midrule", "\\bottomrule", "\\small", "\\begin{table}",
                             "\\end{table}", "S+M: Stereo \\& Motion"})
      EXPECT_NE(tex.find(part), std::string::npos) << part << "\n" << tex;
    EXPECT_EQ(tex.find("\\hline"), std::string::npos) << tex;
  }
  const std::string t5 = table5Latex(s);
  EXPECT_NE(t5.find("Cue & $n$ & $r$ & $t$ & df & $p$ & 95\\% CI & Sig."), std::string::npos) << t5;
  const std::string md = table5Markdown(s);
  EXPECT_NE(md.find("| n | Pearson r | t | df | p | 95% CI (Fisher z) | Significant |"),
            std::string::npos);
  // Every body row has the header's number of columns.
  std::istringstream rows(t5);
  for (std::string line; std::getline(rows, line);) {
    if (line.ends_with("\\\\") && line.find("multicolumn") == std::string::npos) {
      EXPECT_EQ(std::count(line.begin(), line.end(), '&'), 7) << line;
    }
  }
}

TEST(LatexTables, TitlesAndLabelsComeFromTheProtocol) {
  // The protocol's "export" key renames systems, cues and metrics, leads every title, and
  // picks table* for two-column layouts; without it the words are neutral (no jargon).
  ExportLabels l;
  l.title = "Marker study";
  l.labels = {{"volume", "3D rendering"}, {"stereo_motion", "Both cues"}, {"time", "Duration"}};
  l.latexFloat = "table*";
  const StudySummary s = summarizeTrials(test::syntheticTrials(3, 3));
  const std::string t4 = table4Latex(s, l), md = table4Markdown(s, l);
  EXPECT_NE(t4.find("\\begin{table*}"), std::string::npos);
  EXPECT_NE(t4.find("\\end{table*}"), std::string::npos);
  EXPECT_NE(t4.find("\\textit{3D rendering}"), std::string::npos) << t4;
  EXPECT_NE(t4.find("S+M: Both cues"), std::string::npos) << t4;
  EXPECT_NE(t4.find("Duration (s)"), std::string::npos) << t4;
  EXPECT_NE(t4.find("\\caption{Marker study: accuracy"), std::string::npos) << t4;
  EXPECT_EQ(md.rfind("Marker study: accuracy", 0), 0u) << md;
  EXPECT_NE(md.find("| 3D rendering | Both cues |"), std::string::npos) << md;
  EXPECT_NE(md.find("Duration mean"), std::string::npos) << md;
  for (const std::string& text :
       {table4Markdown(s), table4Latex(s), table5Markdown(s), table5Latex(s), anovaMarkdown(s)}) {
    EXPECT_EQ(text.find("PDC"), std::string::npos) << text;
    EXPECT_EQ(text.find("seed"), std::string::npos) << text;
  }
}

TEST(LatexTables, ProtocolExportKeyIsChecked) {
  // A protocol's "export" key is read and checked: its words are kept, a misspelt key, an
  // unknown label or float is an error naming it; a stored text without one gives defaults.
  auto good = exportLabelsOfProtocolText(
      R"({"name": "p", "export": {"title": "T", "labels": {"xray": "Radiographs"},
          "latex_float": "table*"}})",
      "p.json");
  ASSERT_TRUE(good) << good.error().str();
  EXPECT_EQ(good->title, "T");
  EXPECT_EQ(good->label("xray"), "Radiographs");
  EXPECT_EQ(good->label("volume"), "Volume");
  EXPECT_EQ(good->latexFloat, "table*");
  for (const char* bad :
       {R"({"export": {"titel": "T"}})", R"({"export": {"labels": {"ct": "x"}}})",
        R"({"export": {"latex_float": "figure"}})", R"({"export": {"title": 3}})"}) {
    auto r = exportLabelsOfProtocolText(bad, "p.json");
    ASSERT_FALSE(r) << bad;
    EXPECT_NE(r.error().str().find("p.json"), std::string::npos) << r.error().str();
    EXPECT_NE(r.error().str().find("export"), std::string::npos) << r.error().str();
  }
  auto none = exportLabelsOfProtocolText(R"({"name": "p"})", "p.json");
  ASSERT_TRUE(none);
  EXPECT_EQ(none->latexFloat, "table");
  EXPECT_EQ(none->titled("accuracy"), "Accuracy");
}

}  // namespace
}  // namespace dc::study
