// A rectangle of a composed image that replaces what lies there (the cursor's window): the
// scenes make them, the presenter uploads them over a cached frame.
#pragma once

#include <glm/glm.hpp>

#include "volume/image.h"

namespace dc::viewer {

struct ImagePatch {
  glm::ivec2 origin{0};
  volume::Image image;
};

}  // namespace dc::viewer
