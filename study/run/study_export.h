// Everything `depthcue study export` writes for a paper, from the study's trials: the tidy
// per-trial CSV, seed 004's Tables 4 and 5 (Markdown and LaTeX), the per-system ANOVAs with
// post-hoc tests (JSON and text), and box plots of accuracy and of time per system × cue
// (PNG and SVG).
#pragma once

#include <string>
#include <vector>

#include "study/data/export_labels.h"
#include "study/data/trial_record.h"
#include "volume/base/result.h"

namespace dc::study {

// Creates outDir if needed and writes: trials.csv, table4.md, table4.tex, table5.md,
// table5.tex, anova.json, anova.txt, accuracy_boxplot.{svg,png}, time_boxplot.{svg,png}.
// Practice trials are in the CSV but not in the statistics.
// The trials of one source ("human" or "scripted"): statistics never pool a person's trials
// with simulated or replayed ones. An empty `source` takes the only source present and refuses
// a database holding both, naming the counts.
[[nodiscard]] Result<std::vector<TrialRecord>> trialsOfSource(const std::vector<TrialRecord>& all,
                                                              const std::string& source);

// The trials of one source read from a study database, opened read-only.
[[nodiscard]] Result<std::vector<TrialRecord>> readStudyTrials(const std::string& dbPath,
                                                               const std::string& source);

// The titles and labels of the database's protocol ("export" key; defaults without one): the
// protocol text of its first session (merged stations share one protocol).
[[nodiscard]] Result<ExportLabels> readStudyExportLabels(const std::string& dbPath);

// With `progress`, a line per step on stderr (volume/base/progress.h): the CSV, the tables and
// ANOVAs, each box plot.
[[nodiscard]] Result<void> exportStudy(const std::vector<TrialRecord>& trials,
                                       const std::string& outDir, const ExportLabels& labels = {},
                                       bool progress = false);

}  // namespace dc::study
