// `depthcue bench stereo`: what the stereo viewer costs on this machine, error beside time.
// Mono frame against exact and shared stereo pairs (with the shared pair's image error),
// precomputing a rocking sequence for both eyes, and presenting it with a moving cursor
// through the offscreen GL context at the display's pace.
#pragma once

#include <string>
#include <vector>

#include "viewer/volume_scene.h"
#include "viewer/xray_scene.h"

namespace dc::viewer {

struct StereoBenchParams {
  int eyeSize = 512;
  int frames = 60;          // per eye in the sequence
  int presentFrames = 240;  // frames presented for the frame-rate measurement
  int reps = 3;             // repetitions for the median of single renders
  VolumeSceneParams scene;  // display, mode, camera, render settings
};

struct StereoBenchRow {
  std::string what;
  double medianMs = 0;  // per item
  double totalMs = 0;   // where it is a batch (precompute, presenting)
  double ratio = 0;     // against one mono frame (0: not applicable)
  double fps = 0;       // presented frames per second (0: not applicable)
  std::string error;    // RMSE/max against the exact render, or what was checked
};

struct StereoBenchResult {
  std::string name = "stereo";        // the bench's name in the table's title
  std::string ratioLabel = "x mono";  // what the ratio column is against
  std::vector<StereoBenchRow> rows;
  std::string machine;   // the GL renderer that presented
  std::string parallax;  // the scene's parallax report
  double peakRssMb = 0;
};

[[nodiscard]] Result<StereoBenchResult> runStereoBench(const volume::Volume& volume,
                                                       const volume::TransferFunction& tf,
                                                       const StereoBenchParams& p);
// `depthcue bench xray-view`: the X-ray scene's cost, error beside time. One radiograph against
// a reference at a quarter of the step, the stereo pair and the rocking sequence synthesised,
// the frames composed for the output mode, and presenting with a moving cursor (patched frames
// checked against a full redraw, the cursor's drawn centre against its LODOX projection).
struct XrayViewBenchParams {
  int widthPx = 512;        // detector columns of the geometry fitted to the volume
  int frames = 24;          // rocking sequence
  int presentFrames = 240;  // frames presented for the rate
  int reps = 3;
  XraySceneParams scene;
};
[[nodiscard]] Result<StereoBenchResult> runXrayViewBench(const volume::Volume& volume,
                                                         const XrayViewBenchParams& p);

[[nodiscard]] std::string formatTable(const StereoBenchResult& r);
[[nodiscard]] std::string formatJson(const StereoBenchResult& r);

}  // namespace dc::viewer
