// The volume renderer's technique on the command line (`depthcue render --technique
// region|dual`, seed 000): the ROI, ω' range, partial storage, second modality and focus
// transfer function, turned into a rendered image through the CPU ray caster's hooks.
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "study/run/probe_options.h"
#include "study/run/render_view.h"
#include "study/run/technique_visibility.h"
#include "volume/base/result.h"
#include "volume/focus_context.h"
#include "volume/image.h"
#include "volume/volume.h"

namespace dc::study::cli {

struct TechniqueOptions {
  std::string technique = "plain";
  std::vector<double> roi{0.5, 0.5, 0.5};
  double r0 = 0.25, a0 = 0.25, l = 0.0, h = 1.0, contextThreshold = 0.0;
  int partialStorage = 0;  // 0: one pass; n ≥ 1: base + supplemental pass
  std::string second;      // dual: the second modality's source; visibility: the functional one
  std::string focusTf = "auto", secondTf = "auto";
  bool swap = false;
  ProbeOptions probe;            // seed 001
  VisibilityOptions visibility;  // seed 003 (technique_visibility.h)
};

void addTechniqueOptions(CLI::App* sub, TechniqueOptions& o);
// The checked parameters (bad ones named by option; options the technique does not use are
// refused rather than ignored).
[[nodiscard]] Result<volume::TechniqueParams> techniqueParams(const TechniqueOptions& o);

// The technique of a stereo scene (render --stereo, view): plain or region in one pass, with
// the focus function raised from --tf; the options only a mono render has are refused. Where
// the region follows the cursor (view), --partial-storage is allowed: the two-stage n of its
// updates (0: chosen within the memory budget; the caller passes it on). twoVolumes: the scene
// also takes dual and visibility (view), with the second volume the caller opens.
[[nodiscard]] Result<volume::TechniqueParams> sceneTechnique(const TechniqueOptions& o,
                                                             bool followsCursor = false,
                                                             bool twoVolumes = false);

// A transfer function for a focus modality: a hot (red to yellow) ramp over the data's range.
[[nodiscard]] volume::TransferFunction hotRamp(const volume::Volume& v);

struct TechniqueImage {
  volume::Image image;
  std::string summary;  // what was rendered and how long it took
};
// One mono view with a region, dual or probe technique; `first` is the volume from `view`.
[[nodiscard]] Result<TechniqueImage> renderTechnique(const TechniqueOptions& o,
                                                     const volume::TechniqueParams& p,
                                                     const volume::Volume& first,
                                                     const std::string& source,
                                                     const RenderView& view, int threads);

}  // namespace dc::study::cli
