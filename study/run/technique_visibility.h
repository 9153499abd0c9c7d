// `depthcue render --technique visibility` (seed 003): the functional volume's window, the
// requested visibility, iterations, exponent, bins and histogram scope, or a geometric ROI, and
// the rendered image with its visibility report.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "study/run/render_view.h"
#include "volume/base/result.h"
#include "volume/focus_context.h"
#include "volume/image.h"
#include "volume/volume.h"

namespace dc::study::cli {

// Unset options take VisibilityParams' defaults; given to another technique they are refused.
struct VisibilityOptions {
  std::vector<double> window;    // LO,HI[,RAMP] on the functional volume's values
  std::vector<double> roiRadii;  // a geometric ROI instead: RX,RY,RZ in the unit cube
  std::optional<double> visibility, exponent, discardBelow;
  std::optional<int> iterations, bins;
  std::optional<std::string> histogram;
};

// withWindow false: the command has its own --window (view), which the caller passes on.
void addVisibilityOptions(CLI::App* sub, VisibilityOptions& o, bool withWindow = true);

// The checked parameters; `functional` is the --functional (--second) source, `roiCentre` --roi.
[[nodiscard]] Result<volume::VisibilityParams> visibilityParams(
    const VisibilityOptions& o, volume::Technique technique, const std::string& functional,
    const std::vector<double>& roiCentre);

struct VisibilityImage {
  volume::Image image;
  std::string summary;  // the iterations' visibility, context kept, discarded parts, times
};
// One mono view: `first` is the anatomical volume from `source`; `functional` is opened (or
// phantom:tumour built on first's grid) and paired with it.
[[nodiscard]] Result<VisibilityImage> renderVisibility(const volume::VisibilityParams& p,
                                                       const std::string& functional,
                                                       const std::string& functionalTf,
                                                       const volume::Volume& first,
                                                       const std::string& source,
                                                       const RenderView& view, int threads);

}  // namespace dc::study::cli
