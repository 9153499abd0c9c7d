// Feature points from 3D Slicer markups files: the control points of a `.mrk.json` (Slicer
// 4.11 and later) or the rows of a legacy `.fcsv`, in the patient coordinates the file states
// (`coordinateSystem` of the markup, the `# CoordinateSystem` header line: LPS or RAS, in mm),
// returned in RAS, the patient frame of DepthCue's volumes (README "Volumes").
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "volume/base/result.h"

namespace dc::study {

struct MarkupPoint {
  std::string label;        // the point's name in Slicer ("F-1")
  std::string description;  // Slicer's description column, may be empty
  std::array<double, 3> rasMm{};
  int line = 0;  // of the .fcsv row; 0 in a .mrk.json
};

// By extension: .mrk.json (or any .json) as Slicer's JSON markups, .fcsv as the CSV format.
// Refused naming the file: another coordinate system (IJK) or none stated, units other than
// mm, a non-finite or absurd (beyond 1e6 mm) position, a point without a label, labels that
// repeat, a point whose position is not defined, no point at all.
[[nodiscard]] Result<std::vector<MarkupPoint>> parseMarkups(std::string_view text,
                                                            const std::string& file);
[[nodiscard]] Result<std::vector<MarkupPoint>> loadMarkups(const std::string& path);

}  // namespace dc::study
