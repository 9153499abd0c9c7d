// The pictures of `depthcue demo`: a stereo pair of radiographs (LODOX DRR at two gantry
// angles) and an off-axis stereo pair of volume renderings (CPU ray caster).
#pragma once

#include <string>

#include "study/data/protocol.h"
#include "volume/volume.h"

namespace dc::study {

// Writes DIR/xray_left.png and DIR/xray_right.png: radiographs at θ = 0 and the protocol's
// stereo angle, widthPx detector columns.
[[nodiscard]] Result<void> writeXrayStereoPair(const volume::Volume& volume,
                                               const XraySettings& xray, int widthPx,
                                               const std::string& dir);

// Writes DIR/volume_left.png and DIR/volume_right.png: parallel cameras ±t/2 apart with
// frusta shifted so that the volume's centre has zero parallax (seed 004's off-axis model,
// eq. 8–9), t = 0.028·d (DESIGN.md fallback eye separation), sizePx square.
[[nodiscard]] Result<void> writeVolumeStereoPair(const volume::Volume& volume,
                                                 const std::string& source, int sizePx,
                                                 const std::string& dir);

}  // namespace dc::study
