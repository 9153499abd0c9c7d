// A pixel window of a camera's image re-rendered with a technique's hooks: exactly (the full
// camera's rays through the window's pixel centres) or coarsely for a point still moving
// (every stride-th ray each way, bilinearly interpolated over the window).
#pragma once

#include <cstdint>

#include "volume/base/result.h"
#include "volume/camera.h"
#include "volume/image.h"
#include "volume/pixel_window.h"
#include "volume/raycaster.h"
#include "volume/render_settings.h"

namespace dc::viewer {

// Renders `rect` of `camera`'s image into `out` (camera-sized RGBA; pixels outside rect are
// left alone). stride 1 casts the window's own rays; stride s > 1 casts about 1/s² of them
// and interpolates. Returns the rays cast.
[[nodiscard]] Result<std::int64_t> renderWindow(const volume::RayCaster& caster,
                                                const volume::Camera& camera,
                                                const volume::PixelRect& rect, int stride,
                                                const volume::RenderSettings& settings,
                                                const volume::SampleHooks& hooks,
                                                volume::Image& out);

// The same window copied from one camera-sized image into another.
void copyWindow(const volume::Image& from, const volume::PixelRect& rect, volume::Image& to);

}  // namespace dc::viewer
