// A focus+context region that follows a point (the 3D cursor) over a scene's precomputed
// frames. Each slot (one eye of one frame) keeps what its technique needs to redraw the region
// around a new point inside the region's screen footprint only; the rest of the slot's image
// is the image without the region. Seed 000's two-stage renderer implements it (base
// components per slot, supplemental pass per move); a technique confined to a sphere around a
// point (seed 001's probe) can implement the same interface.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "viewer/eye_renderer.h"
#include "volume/base/result.h"
#include "volume/camera.h"
#include "volume/focus_context.h"
#include "volume/image.h"
#include "volume/pixel_window.h"
#include "volume/raycaster.h"
#include "volume/render_settings.h"
#include "volume/roi_weight.h"
#include "volume/volume.h"

namespace dc::viewer {

// A region's shape beyond its centre, as a user turns and scales it (seed 001's probe: half-axes
// as fractions of the volume box's largest edge, rotation about x, then y, then z).
struct FocusShape {
  glm::dvec3 size{0.25, 0.25, 0.25};
  glm::dvec3 rotationDeg{0, 0, 0};
  bool operator==(const FocusShape&) const = default;
};

class FollowedRegion {
 public:
  virtual ~FollowedRegion() = default;
  // Renders slot `slot` for `camera` without the region and keeps what updates need.
  [[nodiscard]] virtual Result<volume::Image> prepare(int slot, const volume::Camera& camera) = 0;
  // The pixels of the slot's image that the region around `centreWorld` can change.
  [[nodiscard]] virtual volume::PixelRect footprint(const volume::Camera& camera,
                                                    const glm::dvec3& centreWorld) const = 0;
  // Writes the slot's image with the region around `centreWorld` into `out` over the footprint
  // (out holds the slot's image without the region elsewhere) and returns the footprint. A
  // repeated point reuses the slot's last update.
  [[nodiscard]] virtual Result<volume::PixelRect> update(int slot, const volume::Camera& camera,
                                                         const glm::dvec3& centreWorld,
                                                         volume::Image& out) = 0;
  // The same at reduced resolution (every stride-th ray each way, interpolated) for a point
  // still moving: never cached, and `out` is only an approximation over the footprint.
  [[nodiscard]] virtual Result<volume::PixelRect> updateCoarse(int slot,
                                                               const volume::Camera& camera,
                                                               const glm::dvec3& centreWorld,
                                                               int stride, volume::Image& out) = 0;
  // What lies in front of camera depth `depthLimit` over a window of the camera's pixels with
  // the region around `centreWorld` applied (the 3D cursor's layer, viewer/cursor.h).
  [[nodiscard]] virtual Result<FrontLayer> frontLayer(const volume::Camera& camera,
                                                      const glm::dvec3& centreWorld,
                                                      glm::ivec2 origin, glm::ivec2 size,
                                                      double depthLimit) const = 0;
  // Turns and scales the region (forgetting the slots' last updates); a region without a shape
  // of its own (seed 000's double cone, sized by r0 and a0) ignores it.
  virtual void reshape(const FocusShape& /*shape*/) {}
  [[nodiscard]] virtual std::size_t bytes() const = 0;
  // How updates are made, for the log ("two-stage, n = 8, ...").
  [[nodiscard]] virtual std::string describe() const = 0;
  // Updates that re-marched rays (not served from a slot's last update) and their wall time.
  [[nodiscard]] std::int64_t updates() const { return updates_; }
  [[nodiscard]] double updateMilliseconds() const { return updateMs_; }

 protected:
  std::int64_t updates_ = 0;
  double updateMs_ = 0;
};

// Memory allowed for the base components of all slots (frames × eyes).
inline constexpr double kRegionBudgetMiB = 1024;
// The partial storage factor the viewer starts from (0 given): the smallest n of 4, 8, 16, 32,
// 64 whose base components for `slots` cameras like `typical` fit the budget.
inline constexpr int kRegionFactors[] = {4, 8, 16, 32, 64};

struct RegionTechnique {
  const volume::RayCaster* caster = nullptr;  // marches the technique's volume
  const volume::FocusContext* technique = nullptr;
  volume::RenderSettings settings;
  volume::RoiParams roi;  // r0, a0, l, h; the centre follows the point
  const volume::Volume* volume = nullptr;
};

// Seed 000's region over `slots` cameras: two-stage (base components per slot, partial storage
// n, or chosen as above for 0) when they fit budgetMiB, else each move re-renders the
// footprint in one pass (no storage); `note` says which and why. All pointers must outlive it.
[[nodiscard]] Result<std::unique_ptr<FollowedRegion>> makeRegionFollower(
    const RegionTechnique& t, int slots, const volume::Camera& typical, int partialStorage,
    double budgetMiB, std::string& note);

}  // namespace dc::viewer
