// The study's two factors (seed 004 §6): which system shows the data set and under which
// depth-cue condition. Here in the base library because both the study's data layer and the
// viewer speak of them and neither may include the other.
#pragma once

#include <optional>
#include <string_view>

#include "volume/base/enum_names.h"

namespace dc {

enum class StudySystem { kXray, kVolume };
inline constexpr EnumNames<StudySystem, 2> kStudySystemNames{{
    {StudySystem::kXray, "xray"},
    {StudySystem::kVolume, "volume"},
}};

// Stereopsis alone, the kinetic depth effect alone, or both.
enum class Cue { kStereo, kMotion, kStereoMotion };
inline constexpr EnumNames<Cue, 3> kCueNames{{
    {Cue::kStereo, "stereo"},
    {Cue::kMotion, "motion"},
    {Cue::kStereoMotion, "stereo_motion"},
}};

[[nodiscard]] constexpr std::string_view toString(StudySystem s) {
  return toName(kStudySystemNames, s);
}
[[nodiscard]] constexpr std::string_view toString(Cue c) {
  return toName(kCueNames, c);
}
[[nodiscard]] constexpr std::optional<StudySystem> parseSystem(std::string_view s) {
  return parseName(kStudySystemNames, s);
}
[[nodiscard]] constexpr std::optional<Cue> parseCue(std::string_view s) {
  return parseName(kCueNames, s);
}

[[nodiscard]] constexpr bool needsSecondEye(Cue c) {
  return c != Cue::kMotion;
}
[[nodiscard]] constexpr bool needsSequence(Cue c) {
  return c != Cue::kStereo;
}

}  // namespace dc
