// One completed trial: what the runner records (StudyStore::recordTrial) and what the analysis
// reads back, a row of the trial_results view (DESIGN.md).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>

namespace dc::study {

struct TrialRecord {
  std::string participantId;  // read back; recordTrial takes it from the session
  std::int64_t sessionId = 0;
  std::string system;  // "xray" | "volume"
  std::string cue;     // "stereo" | "motion" | "stereo_motion"
  int trialIndex = 0;
  bool isPractice = false;
  std::string dataset, feature;    // the protocol's ids
  std::array<double, 3> target{};  // unit-cube coordinates of the data set
  std::array<double, 3> placed{};  // unit-cube coordinates
  double distance = 0.0;           // Euclidean, unit cube (seed 004 Table 4)
  double timeS = 0.0;
  bool timedOut = false;
  std::string source;                   // "human" | "scripted"; read back, from the participant
  std::string completedAt;              // ISO 8601 UTC; read back, stamped when recorded
  std::optional<double> stimulusWaitS;  // the window's wait for the stimulus; none: headless
  std::string targetCue = "text";       // "highlight" | "text" | "none" (stored before target cues)
  std::string technique = "plain";      // the volume technique ("plain" before schema 5)
  std::string techniqueParams;          // its parameters as JSON; empty for plain
  std::string renderer = "raycast";     // the volume renderer used ("raycast" | "stack"; "" X-ray)
  std::string station;                  // the session's station; read back ("" where unnamed)
  std::optional<int> frameCount, droppedFrames;  // read back; none without frame timing
  // Read back from the session's protocol: the display the trial was shown on.
  double screenWidthMm = 0, viewingDistanceMm = 0, parallaxBudgetDeg = 0;
  std::string stereoOutput;

  // Who answered, across stations: the participant ID, after the station where one is named
  // (a station is an identifier and an ID has no control characters, so the key is unique).
  [[nodiscard]] std::string subject() const {
    return station.empty() ? participantId : station + '\x1f' + participantId;
  }
};

}  // namespace dc::study
