// The viewer's live rows of `bench twostage --live` (seed 000's region) and `bench probe
// --live` (seed 001's probe): a display loop at a fixed rate over the precomputed motion frames
// (stereo + motion), the cursor moved along a scripted circle and then resting, the updates
// made by the live worker (viewer/live_region.h). Reports updates/s presented, the latency
// from a cursor position to the display first showing its update (median, p95), the coarse
// updates' error against the exact ones of the same point, and the error at rest against a
// single-pass render with the technique fixed at the cursor.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "volume/base/result.h"
#include "volume/focus_context.h"

namespace dc::study::cli::bench {

struct LiveRowOpts {
  volume::Technique technique = volume::Technique::kRegion;
  int volume = 128;  // phantom edge, voxels
  int eye = 512;     // eye image edge, pixels
  int frames = 30;   // rocking frames per period
  int threads = 2;
  double moveS = 4.0;       // the cursor moves this long, then rests
  double displayHz = 60.0;  // the simulated display's refresh
};

struct LiveRow {
  std::string how;
  int frames = 0, eye = 0, volume = 0;
  double precomputeMs = 0;
  double displayFps = 0;       // display frames presented per second while moving
  double presentMedianMs = 0;  // the display's own work per frame
  double updatesPerS = 0;      // display frames showing a newer point, per second while moving
  double latencyMedianMs = 0, latencyP95Ms = 0;
  long long poses = 0, dropped = 0, coarse = 0, exact = 0;
  double coarseMedianMs = 0, exactMedianMs = 0, medianStride = 0;
  double coarseRmse = 0, coarseMax = 0;  // coarse updates against the exact ones, same point
  int coarseCompared = 0;
  // The same measured apart from the timing, at the resting point in frame 0's left eye:
  // stride 2 and 4 against the exact update (RGB over the footprint).
  double stride2Rmse = 0, stride2Max = 0, stride4Rmse = 0, stride4Max = 0;
  double restMax = 0, restSettleMs = 0;  // at rest, against single-pass; time to get exact
};

[[nodiscard]] Result<LiveRow> liveRow(const LiveRowOpts& o);
[[nodiscard]] nlohmann::json liveRowJson(const LiveRow& r);
// Lines of text for the row (what a reader of the bench's table sees).
[[nodiscard]] std::string liveRowText(const std::string& what, const LiveRow& r);

}  // namespace dc::study::cli::bench
