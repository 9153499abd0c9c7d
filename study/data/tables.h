// The study's tables in the layout of seed 004: Table 4 (accuracy and time per system × cue:
// n, mean, SD, median, quartiles) and Table 5 (Pearson r of time against accuracy with its
// significance at .05), as Markdown and as LaTeX (tabular, no extra packages).
#pragma once

#include <string>

#include "study/data/study_summary.h"

namespace dc::study {

[[nodiscard]] std::string table4Markdown(const StudySummary& s);
[[nodiscard]] std::string table4Latex(const StudySummary& s);
[[nodiscard]] std::string table5Markdown(const StudySummary& s);
[[nodiscard]] std::string table5Latex(const StudySummary& s);
// The per-system ANOVAs across cues as a Markdown table: F(df1, df2), p, η², and with
// participants in every cue the repeated-measures F with its Greenhouse–Geisser p.
[[nodiscard]] std::string anovaMarkdown(const StudySummary& s);

// LaTeX special characters escaped (& % $ # _ { } ~ ^ \).
[[nodiscard]] std::string latexEscape(const std::string& text);

}  // namespace dc::study
