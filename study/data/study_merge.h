// Merging the study databases of several stations into one (`depthcue study merge`): one
// protocol (by the hash stored with every session), participants keyed by (station,
// participant ID), every session, trial, frame timing and comment copied exactly once, all
// written to a temporary file that replaces the output only when it is complete and sound.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "volume/base/result.h"

namespace dc::study {

struct MergeInput {
  std::string path;
  std::string station;  // --station: names this file's unnamed sessions; "" leaves them
};

struct MergeCounts {
  std::int64_t sessions = 0, trials = 0, frameTimings = 0, feedback = 0;
  bool operator==(const MergeCounts&) const = default;
};

struct MergeReport {
  std::string protocolName, protocolHash;  // empty when no file holds a session
  std::vector<MergeCounts> inputs;         // as read, in the order given
  MergeCounts before, added, after;        // the output: after == before + added
  bool outputExisted = false;
  bool written = false;   // false: the output already held everything (left untouched)
  std::string integrity;  // PRAGMA integrity_check of the result: "ok"
};

// Merges `inputs` (opened read-only, schema 5 or newer) into `outPath`, which may already
// hold an earlier merge: a session already there (same station, participant and start time)
// gains only the trials it lacks, so re-running adds nothing. Refused before anything is
// written (exit 2, naming the files): a missing file, one that is not a study database or is
// older than schema 5, an output that is also an input, sessions of different protocols
// (naming both files and both hashes), and one participant ID in two files as different
// sessions without a station telling them apart.
[[nodiscard]] Result<MergeReport> mergeStudies(std::span<const MergeInput> inputs,
                                               const std::string& outPath);

}  // namespace dc::study
