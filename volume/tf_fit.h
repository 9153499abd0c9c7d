// Transfer functions fitted to a volume's data units (issue 13): presets stated in HU or on a
// relative scale mapped onto the volume's values, and an automatic one per compositing mode
// from the air/soft-tissue/bone (CT) or background/tissue (other data) levels of its histogram.
#pragma once

#include <string_view>

#include "volume/base/result.h"
#include "volume/data_units.h"
#include "volume/image.h"
#include "volume/render_settings.h"
#include "volume/transfer_function.h"

namespace dc::volume {

// The preset `name` with its values mapped onto the volume's physical values.
[[nodiscard]] Result<TransferFunction> fittedPreset(std::string_view name, const DataUnits& u);

// From the histogram levels, for one compositing mode:
//  DVR       CT: air clear, skin and soft tissue faint, bone from 300 HU opaque;
//            other data: background clear, tissue faint grey rising to white at the body's p98.
//  MIP       a grey ramp from the body threshold to p98 + (p98 − p50), background clear.
//  MinIP     a grey ramp from the body's p2 to p50 + (p98 − p50)/2, every value opaque (render
//            the body only: data_units.h bodyOnly).
//  A background inside the value range (a statistic map's zeros) is clear in every mode.
//  additive  density rising from the body threshold to its 98th percentile (white), for a
//            weighted additive image that autoExposure scales for display.
[[nodiscard]] TransferFunction autoTransferFunction(const DataUnits& u, CompositeMode mode);

// Display exposure of a weighted additive image (its mean-density normalisation leaves a thin
// object dark): the colour channels scaled by one factor so that the 99th percentile of the
// object's pixels (any channel > 0) shows at 0.9, clamped to 1. Returns the factor (1 if the
// image is black).
double autoExposure(Image& image);

}  // namespace dc::volume
