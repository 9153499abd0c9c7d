// One completed trial as the analysis sees it: a row of the trial_results view (DESIGN.md).
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace dc::study {

struct TrialRecord {
  std::string participantId;
  std::int64_t sessionId = 0;
  std::string system;  // "xray" | "volume"
  std::string cue;     // "stereo" | "motion" | "stereo_motion"
  int trialIndex = 0;
  bool isPractice = false;
  std::array<double, 3> target{};  // unit-cube coordinates of the data set
  std::array<double, 3> placed{};  // unit-cube coordinates
  double distance = 0.0;           // Euclidean, unit cube (seed 004 Table 4)
  double timeS = 0.0;
  std::string source;       // "human" | "scripted"
  std::string completedAt;  // ISO 8601 UTC
  std::string targetCue;    // "highlight" | "text" | "none" (stored before target cues)
};

}  // namespace dc::study
