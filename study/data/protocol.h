// A study protocol (JSON, protocols/*.json): systems, cue conditions, data sets with their
// feature points, trials, display profile, rendering settings and counterbalancing. Loading
// validates everything and reports every mistake at once, each with its file and line.
#pragma once

#include <array>
#include <cstdint>
#include <expected>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "volume/base/result.h"

namespace dc::study {

enum class StudySystem { kXray, kVolume };
enum class CueCondition { kStereo, kMotion, kStereoMotion };

[[nodiscard]] std::string_view toString(StudySystem s);   // "xray" | "volume"
[[nodiscard]] std::string_view toString(CueCondition c);  // "stereo" | "motion" | "stereo_motion"
[[nodiscard]] std::optional<StudySystem> parseSystem(std::string_view s);
[[nodiscard]] std::optional<CueCondition> parseCue(std::string_view s);

struct FeaturePoint {
  std::string id;
  std::array<double, 3> unit{};  // unit-cube coordinates of the data set (seed 004 Table 4)
};

struct DatasetSpec {
  std::string id;
  std::string source;  // "phantom:head[:N]" or a path (resolved against the protocol's folder)
  bool phantomFeatures = false;        // "features": "phantom": the phantom's beads, resolved later
  std::vector<FeaturePoint> features;  // empty until resolved when phantomFeatures
};

struct DisplayProfile {
  double screenWidthMm = 520.0;
  double screenHeightMm = 325.0;
  double viewingDistanceMm = 700.0;
  std::array<int, 2> resolutionPx{1920, 1200};
  double refreshHz = 60.0;
  double parallaxBudgetDeg = 1.5;              // seed 004: eye separation from a parallax budget
  std::string stereoOutput = "anaglyph";       // anaglyph | quad_buffer | side_by_side | interlaced
  int monitor = 0;                             // the study window's monitor (0: the primary)
  std::optional<std::array<int, 2>> windowPx;  // "window": [w, h]; absent: "fullscreen"
};

struct XraySettings {
  double stereoAngleDeg = 4.0;                  // scan-angle difference of the stereo pair
  bool stereoAngleAuto = false;                 // "auto": planned for the display's parallax budget
  double motionRangeDeg = 20.0;                 // gantry sweep shown as the motion cue
  int motionFrames = 24;                        // radiographs in the motion sequence
  std::optional<std::array<double, 2>> window;  // display window (lo, hi); auto when absent
};

struct VolumeSettings {
  std::string compositing = "dvr";  // dvr | mip | minip | wap
  std::string transferFunction = "bone";
  std::string stereoCamera = "off_axis";  // off_axis | on_axis | toe_in (seed 004 eq. 8–21)
  double motionAmplitudeDeg = 15.0;       // kinetic depth effect: rocking amplitude
  double motionPeriodS = 4.0;
  int imageSize = 512;
};

struct SystemSpec {
  StudySystem system = StudySystem::kVolume;
  std::string dataset;  // id into Protocol::datasets
  XraySettings xray;
  VolumeSettings volume;
};

struct TrialSettings {
  int perCondition = 8;
  int practicePerCondition = 1;
  double timeLimitS = 300.0;  // a trial still open then ends with the cursor where it is
  std::array<double, 3> cursorStart{0.5, 0.5, 0.5};
};

struct Counterbalancing {
  std::string cueOrder = "latin_square";  // latin_square | fixed
  std::string systemOrder = "alternate";  // alternate | fixed
  bool shuffleFeatures = true;
  std::uint64_t seed = 1;
};

struct Protocol {
  std::string file;  // as given
  std::string name;
  std::string description;
  std::vector<SystemSpec> systems;  // in the listed order
  std::vector<CueCondition> cues;
  std::vector<DatasetSpec> datasets;
  TrialSettings trials;
  DisplayProfile display;
  Counterbalancing counterbalancing;
  std::string feedbackPrompt = "Please use this space to make any general comments:";
  std::string text;    // the file's bytes, stored with each session
  std::string digest;  // of text: a resumed session must run the same protocol

  [[nodiscard]] const DatasetSpec* dataset(std::string_view id) const;
};

using ProtocolErrors = std::vector<Error>;

// Reads and validates; on failure every problem found, in file order.
[[nodiscard]] std::expected<Protocol, ProtocolErrors> loadProtocol(const std::string& path);
[[nodiscard]] std::expected<Protocol, ProtocolErrors> parseProtocol(std::string_view text,
                                                                    const std::string& file,
                                                                    const std::string& baseDir);

// 64-bit FNV-1a of the bytes, as 16 hex digits (identifies a protocol text; not security).
[[nodiscard]] std::string textDigest(std::string_view text);

}  // namespace dc::study
