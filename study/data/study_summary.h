// The study's trials summarised per system × cue: the cells of seed 004 Tables 4 and 5, and
// the per-system ANOVAs across cues (its F(2,21) tests). Practice trials are left out.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "study/data/correlation.h"
#include "study/data/descriptive.h"
#include "study/data/stats_report.h"
#include "study/data/trial_record.h"

namespace dc::study {

struct CueCell {
  std::string system, cue;       // as stored: "xray"/"volume", "stereo"/"motion"/"stereo_motion"
  std::vector<double> distance;  // unit-cube Euclidean error per trial
  std::vector<double> timeS;
  std::optional<Descriptive> accuracy, time;  // empty when the cell has no trials
  std::optional<Pearson> correlation;         // time against accuracy (Table 5)
  std::string correlationSkipped;             // why not (n < 3, constant, ...)
};

struct SystemAnova {
  std::string system;
  std::string metric;  // "distance" | "time_s"
  std::optional<AnovaReport> report;
  std::string skipped;  // why the ANOVA could not run
};

struct StudySummary {
  std::vector<CueCell> cells;  // systems xray, volume then others; cues in seed order
  std::vector<SystemAnova> anovas;
  std::size_t trials = 0, practiceExcluded = 0, nonFiniteExcluded = 0;
};

[[nodiscard]] StudySummary summarizeTrials(const std::vector<TrialRecord>& trials);

// Display names (ExportLabels defaults): "X-ray", "Volume"; "Stereo & Motion", "Motion Only",
// "Stereo Only". Unknown names are shown as stored.
[[nodiscard]] std::string systemLabel(const std::string& system);
[[nodiscard]] std::string cueLabel(const std::string& cue);

}  // namespace dc::study
