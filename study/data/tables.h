// The study's tables in the layout of seed 004: Table 4 (accuracy and time per system × cue:
// n, mean, SD, median, quartiles) and Table 5 (Pearson r of time against accuracy, t, df, p,
// its 95% CI and significance at .05), as Markdown and as LaTeX. The LaTeX has the Markdown's
// columns, needs the booktabs package, and fits a one-column article page (345 pt at 10 pt):
// \small, narrow column gaps, the system as a row above its cues, cues and long headers
// abbreviated with a legend in the caption; "latex_float": "table*" spans two columns.
#pragma once

#include <string>

#include "study/data/export_labels.h"
#include "study/data/study_summary.h"

namespace dc::study {

[[nodiscard]] std::string table4Markdown(const StudySummary& s, const ExportLabels& labels = {});
[[nodiscard]] std::string table4Latex(const StudySummary& s, const ExportLabels& labels = {});
[[nodiscard]] std::string table5Markdown(const StudySummary& s, const ExportLabels& labels = {});
[[nodiscard]] std::string table5Latex(const StudySummary& s, const ExportLabels& labels = {});
// The per-system ANOVAs across cues as a Markdown table: F(df1, df2), p, η², and with
// participants in every cue the repeated-measures F with its Greenhouse–Geisser p.
[[nodiscard]] std::string anovaMarkdown(const StudySummary& s, const ExportLabels& labels = {});

// LaTeX special characters escaped (& % $ # _ { } ~ ^ \).
[[nodiscard]] std::string latexEscape(const std::string& text);

}  // namespace dc::study
