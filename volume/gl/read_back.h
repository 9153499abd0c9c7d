// Reading framebuffers back into images.
#pragma once

#include <vector>

#include "volume/image.h"

namespace dc::volume::gl {

// The colour attachment 0 of framebuffer fbo (0: the default framebuffer) as RGBA floats, row
// 0 at the top. Waits for rendering to finish. Leaves fbo bound for reading.
[[nodiscard]] Image readColour(unsigned fbo, int width, int height);
// Window-space depth in [0, 1] of framebuffer fbo, row 0 at the top.
[[nodiscard]] std::vector<float> readDepth(unsigned fbo, int width, int height);

}  // namespace dc::volume::gl
