#include "study/run/builtin_protocol.h"

namespace dc {

std::string_view builtinReplicationProtocol() {
  return R"protocol({
  "format": "depthcue-protocol",
  "version": 1,
  "name": "seed-004-replication",
  "description": "Replication of the marker-placement experiment of seed 004 ch. 6: locate and mark feature points (the phantom's beads) in the stereo X-ray and the stereo volume-rendering system under three depth-cue cases (stereo only, motion only, stereo and motion). Accuracy is the Euclidean distance in the unit cube of the data set (Table 4).",
  "datasets": [
    { "id": "head", "source": "phantom:head:96", "features": "phantom" }
  ],
  "systems": [
    {
      "system": "xray",
      "dataset": "head",
      "settings": { "stereo_angle_deg": 4.0, "motion_range_deg": 20.0, "motion_frames": 24 }
    },
    {
      "system": "volume",
      "dataset": "head",
      "settings": {
        "compositing": "dvr",
        "transfer_function": "bone",
        "stereo_camera": "off_axis",
        "motion_amplitude_deg": 15.0,
        "motion_period_s": 4.0,
        "image_size": 512
      }
    }
  ],
  "cues": ["stereo", "motion", "stereo_motion"],
  "trials": {
    "per_condition": 6,
    "practice_per_condition": 1,
    "time_limit_s": 300,
    "cursor_start": [0.5, 0.5, 0.5]
  },
  "display": {
    "screen_width_mm": 520,
    "screen_height_mm": 325,
    "viewing_distance_mm": 700,
    "resolution": [1920, 1200],
    "refresh_hz": 60,
    "parallax_budget_deg": 1.5,
    "stereo_output": "anaglyph"
  },
  "counterbalancing": {
    "cue_order": "latin_square",
    "system_order": "alternate",
    "shuffle_features": true,
    "seed": 4
  },
  "feedback_prompt": "Please use this space to make any general comments:"
}
)protocol";
}

}  // namespace dc
