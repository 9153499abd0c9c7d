// Test helper: a small synthetic study (2 systems × 3 cues × participants × trials).
#pragma once

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "study/data/trial_record.h"

namespace dc::study::test {

inline std::vector<TrialRecord> syntheticTrials(int participants, int trialsPerCue,
                                                unsigned seed = 3) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<TrialRecord> out;
  const char* systems[] = {"xray", "volume"};
  const char* cues[] = {"stereo", "motion", "stereo_motion"};
  int index = 0;
  for (int p = 0; p < participants; ++p)
    for (int s = 0; s < 2; ++s)
      for (int c = 0; c < 3; ++c)
        for (int t = 0; t < trialsPerCue; ++t) {
          TrialRecord r;
          r.participantId = std::string("P").append(std::to_string(p + 1));
          r.sessionId = p + 1;
          r.system = systems[s];
          r.cue = cues[c];
          r.trialIndex = index++;
          r.isPractice = t == 0;
          r.distance = std::fabs(0.04 + 0.01 * c + 0.01 * noise(rng));
          r.timeS = 50.0 + 10.0 * s + 5.0 * c + 8.0 * noise(rng);
          r.source = "scripted";
          r.completedAt = "2026-12-12T10:00:00Z";
          out.push_back(r);
        }
  return out;
}

}  // namespace dc::study::test
