// Seed 001's focal probe as a FollowedRegion (issue 18 item 5): each slot's base is the plain
// shaded frame (outside its screen footprint the probe's render is that frame bit for bit), and
// an update re-renders only the footprint with the probe centred on the new point, so the
// probe follows the 3D cursor over precomputed motion frames in both eyes.
#pragma once

#include <memory>
#include <string>

#include "viewer/followed_region.h"
#include "volume/focal_probe.h"

namespace dc::viewer {

struct ProbeTechnique {
  const volume::RayCaster* caster = nullptr;  // marches the probe's volume
  // The probe as configured (size, rotation, styles); its centre follows the point. Only read
  // while making the follower (the follower keeps its own copy).
  const volume::FocalProbe* probe = nullptr;
  volume::RenderSettings settings;  // shading on (the probe's styles are shaded)
};

// The probe over `slots` cameras; nothing is stored beyond each slot's last update. `note`
// says how updates are made. The caster must outlive the result.
[[nodiscard]] Result<std::unique_ptr<FollowedRegion>> makeProbeFollower(const ProbeTechnique& t,
                                                                        int slots,
                                                                        std::string& note);

}  // namespace dc::viewer
