// Image error on a [0, 1] scale between a rendering and its reference: what every render
// benchmark prints beside its run time.
#pragma once

#include "volume/base/result.h"
#include "volume/image.h"

namespace dc::volume {

struct ImageError {
  double rmse = 0;  // root mean square over the pixels' colour channels
  double max = 0;   // largest absolute difference in any colour channel
};

// Compares the first three channels (colour; alpha is not image content over an opaque
// background). Images must have the same size and at least three channels.
[[nodiscard]] Result<ImageError> compareRgb(const Image& image, const Image& reference);

}  // namespace dc::volume
