// A study protocol (JSON, protocols/*.json): systems, cue conditions, data sets with their
// feature points, trials, display profile, rendering settings and counterbalancing. Loading
// validates everything and reports every mistake at once, each with its file and line, and
// turns every setting into its enum or number: nothing downstream parses the file's words.
// Each enum's table below holds the file's spellings; study/run maps them to the viewer's.
#pragma once

#include <array>
#include <cstdint>
#include <expected>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "study/data/export_labels.h"
#include "volume/base/conditions.h"
#include "volume/base/enum_names.h"
#include "volume/base/result.h"

namespace dc::study {

// The systems and cues ("systems"[].system, "cues") are dc::StudySystem and dc::Cue.

// display.stereo_output: how the pair reaches the eyes.
enum class StereoOutput { kAnaglyph, kQuadBuffer, kSideBySide, kInterlaced };
inline constexpr EnumNames<StereoOutput, 4> kStereoOutputNames{{
    {StereoOutput::kAnaglyph, "anaglyph"},
    {StereoOutput::kQuadBuffer, "quad_buffer"},
    {StereoOutput::kSideBySide, "side_by_side"},
    {StereoOutput::kInterlaced, "interlaced"},
}};

// settings.compositing of the volume system (seed 004 §5.2.1; wap: weighted additive).
enum class Compositing { kDvr, kMip, kMinip, kWap };
inline constexpr EnumNames<Compositing, 4> kCompositingNames{{
    {Compositing::kDvr, "dvr"},
    {Compositing::kMip, "mip"},
    {Compositing::kMinip, "minip"},
    {Compositing::kWap, "wap"},
}};

// settings.stereo_camera of the volume system (seed 004 eq. 8–21).
enum class StereoCamera { kOffAxis, kOnAxis, kToeIn };
inline constexpr EnumNames<StereoCamera, 3> kStereoCameraNames{{
    {StereoCamera::kOffAxis, "off_axis"},
    {StereoCamera::kOnAxis, "on_axis"},
    {StereoCamera::kToeIn, "toe_in"},
}};

// datasets[].view: the anatomical view the volume system shows (README "Orientation"); auto:
// anterior for a file, the volume's own axes for a phantom; volume: the volume's own axes.
enum class DatasetView {
  kAuto,
  kVolume,
  kAnterior,
  kPosterior,
  kLeft,
  kRight,
  kSuperior,
  kInferior
};
inline constexpr EnumNames<DatasetView, 8> kDatasetViewNames{{
    {DatasetView::kAuto, "auto"},
    {DatasetView::kVolume, "volume"},
    {DatasetView::kAnterior, "anterior"},
    {DatasetView::kPosterior, "posterior"},
    {DatasetView::kLeft, "left"},
    {DatasetView::kRight, "right"},
    {DatasetView::kSuperior, "superior"},
    {DatasetView::kInferior, "inferior"},
}};

// settings.transfer_function of the volume system: one of the CT tissue presets, or else the
// name of another preset or a JSON file (`TransferFunctionSetting::nameOrPath`).
enum class TissuePreset { kBone, kSoftTissue, kSkin };
inline constexpr EnumNames<TissuePreset, 3> kTissuePresetNames{{
    {TissuePreset::kBone, "bone"},
    {TissuePreset::kSoftTissue, "soft-tissue"},
    {TissuePreset::kSkin, "skin"},
}};
struct TransferFunctionSetting {
  std::optional<TissuePreset> tissue = TissuePreset::kBone;
  std::string nameOrPath;  // when tissue is empty
  bool operator==(const TransferFunctionSetting&) const = default;
};

// counterbalancing.cue_order and .system_order.
enum class CueOrder { kLatinSquare, kFixed };
inline constexpr EnumNames<CueOrder, 2> kCueOrderNames{{
    {CueOrder::kLatinSquare, "latin_square"},
    {CueOrder::kFixed, "fixed"},
}};
enum class SystemOrder { kAlternate, kFixed };
inline constexpr EnumNames<SystemOrder, 2> kSystemOrderNames{{
    {SystemOrder::kAlternate, "alternate"},
    {SystemOrder::kFixed, "fixed"},
}};

// trials.target_cue: how the participant is told which feature to mark: before the trial (and
// on request during it) a mono reference view with the target ringed; the target drawn distinct
// in the stimulus (both eyes, every motion frame); or the feature's instruction alone.
enum class TargetCue { kReference, kHighlight, kText };
inline constexpr EnumNames<TargetCue, 3> kTargetCueNames{{
    {TargetCue::kReference, "reference"},
    {TargetCue::kHighlight, "highlight"},
    {TargetCue::kText, "text"},
}};
[[nodiscard]] constexpr std::string_view toString(TargetCue c) {
  return toName(kTargetCueNames, c);
}

struct FeaturePoint {
  std::string id;
  std::array<double, 3> unit{};  // unit-cube coordinates of the data set (seed 004 Table 4)
  std::string name;              // shown to the researcher (defaults to the id)
  std::string instruction;       // shown to the participant: "the tip of the nasal bone"
  double radiusUnit = 0.0;       // the feature's extent (phantom beads); 0: a point
  // Given as "voxel": unit is filled from the data set's dims (the file's, once it is read).
  std::optional<std::array<double, 3>> voxel;
  bool unitKnown = true;  // false: voxel given, the data set's dims not yet known
  int line = 0;           // in the protocol file
  // From a markups file: the point in the patient's RAS frame (mm), placed in the unit cube
  // through the volume's world transform once the volume is read (as voxel features are).
  std::optional<std::array<double, 3>> rasMm;
  std::string markupsFile;  // and its line there (0 in a .mrk.json)
  int markupsLine = 0;
};

struct DatasetSpec {
  std::string id;
  std::string source;  // "phantom:head[:N]" or a path (resolved against the protocol's folder)
  [[nodiscard]] bool isPhantom() const { return source.starts_with("phantom:"); }
  bool phantomFeatures = false;        // "features": "phantom": the phantom's beads, resolved later
  std::vector<FeaturePoint> features;  // empty until resolved when phantomFeatures
  std::string markups;                 // "markups": the Slicer file the features came from
  std::optional<std::array<double, 3>> dims;   // as given; checked against the file's
  int line = 0, sourceLine = 0, dimsLine = 0;  // in the protocol file
  // "spacing": voxel size in mm (a raw slice series lacks it; overrides the file's).
  std::optional<std::array<double, 3>> spacingMm;
  // "orientation": the patient directions of voxel axes i, j, k ("LPI"); empty: the file's.
  std::string orientation;
  DatasetView view = DatasetView::kAuto;
  // "second": a co-registered volume (dual's other modality, visibility's functional one): a
  // path as source, or "phantom:tumour" (a synthetic PET tumour on the source's grid). Read only
  // when a volume system's technique needs it.
  std::string second;
  int secondLine = 0;
};

struct DisplayProfile {
  double screenWidthMm = 520.0;
  double screenHeightMm = 325.0;
  double viewingDistanceMm = 700.0;
  std::array<int, 2> resolutionPx{1920, 1200};
  double refreshHz = 60.0;
  double parallaxBudgetDeg = 1.5;  // seed 004: eye separation from a parallax budget
  StereoOutput stereoOutput = StereoOutput::kAnaglyph;
  int monitor = 0;                             // the study window's monitor (0: the primary)
  std::optional<std::array<int, 2>> windowPx;  // "window": [w, h]; absent: "fullscreen"
};

struct XraySettings {
  double stereoAngleDeg = 4.0;                  // scan-angle difference of the stereo pair
  bool stereoAngleAuto = false;                 // "auto": planned for the display's parallax budget
  double motionRangeDeg = 20.0;                 // gantry sweep shown as the motion cue
  int motionFrames = 24;                        // radiographs in the motion sequence
  std::optional<std::array<double, 2>> window;  // display window (lo, hi); auto when absent
  std::string attenuation = "auto";             // values to μ: auto, hu or linear[:COEFFICIENT]
};

// volume.settings.technique: the volume renderer's focus+context technique (seed 000's region
// enhancement and dual modality, seed 001's focal probe, seed 003's visibility guidance; dual
// and visibility with a functional window need the data set's "second" volume). Parameters as
// `depthcue render --technique`: the ROI centre in the data set's unit cube, r0 and a0 as fractions
// of its largest edge, ω' in [l, h]. "probe" (seed 001): probe_centre in the unit cube, probe_size
// (half-axes as fractions of the largest edge), probe_rotation (degrees about x, y, z), p, q, rho,
// beta. "dual": the region's keys and "focus" ("second", the default, or "first": which volume is
// the focus modality). "visibility": "window" [lo, hi] or [lo, hi, ramp] on the second volume's
// values, or "roi_radii" (an ellipsoid at "roi"); visibility, iterations, exponent,
// discard_below and bins (study/data/protocol_two_volume.h).
enum class VolumeTechnique { kPlain, kRegion, kProbe, kDual, kVisibility };
inline constexpr EnumNames<VolumeTechnique, 5> kVolumeTechniqueNames{{
    {VolumeTechnique::kPlain, "plain"},
    {VolumeTechnique::kRegion, "region"},
    {VolumeTechnique::kProbe, "probe"},
    {VolumeTechnique::kDual, "dual"},
    {VolumeTechnique::kVisibility, "visibility"},
}};
struct ProbeSetting {
  std::array<double, 3> centre{0.5, 0.5, 0.5}, size{0.25, 0.25, 0.25}, rotationDeg{0, 0, 0};
  double p = 2.0, q = 2.0, rho = 0.55, beta = -2.0;
  bool operator==(const ProbeSetting&) const = default;
};
// Seed 003's keys, with the ranges of `depthcue render --technique visibility`.
struct VisibilitySetting {
  std::optional<std::array<double, 3>> window;    // lo, hi, ramp (0: a box)
  std::optional<std::array<double, 3>> roiRadii;  // a geometric ROI at "roi" instead
  double visibility = 0.8, exponent = 1.0, discardBelow = 0.05;
  int iterations = 3, bins = 16;
  bool operator==(const VisibilitySetting&) const = default;
};
struct TechniqueSetting {
  VolumeTechnique name = VolumeTechnique::kPlain;
  std::array<double, 3> roi{0.5, 0.5, 0.5};
  double r0 = 0.25, a0 = 0.25, l = 0.0, h = 1.0;
  double contextThreshold = 0.0;
  int partialStorage = 4;
  ProbeSetting probe;
  bool focusIsFirst = false;  // dual: "focus": "first"
  VisibilitySetting visibility;
  bool operator==(const TechniqueSetting&) const = default;
  // Whether the technique reads the data set's "second" volume.
  [[nodiscard]] bool needsSecond() const {
    return name == VolumeTechnique::kDual ||
           (name == VolumeTechnique::kVisibility && !visibility.roiRadii);
  }
  // The parameters as stored with each trial (trials.technique_params); empty for plain.
  [[nodiscard]] std::string paramsJson() const;
};

// volume.settings.renderer: the texture stack drawn live (seed 004 §5.2.3) or the CPU ray caster
// with precomputed frames; auto takes the stack on hardware GL only (viewer/renderer_choice.h).
enum class VolumeRendererSetting { kAuto, kRaycast, kStack };
inline constexpr EnumNames<VolumeRendererSetting, 3> kVolumeRendererSettingNames{{
    {VolumeRendererSetting::kAuto, "auto"},
    {VolumeRendererSetting::kRaycast, "raycast"},
    {VolumeRendererSetting::kStack, "stack"},
}};

struct VolumeSettings {
  Compositing compositing = Compositing::kDvr;
  VolumeRendererSetting renderer = VolumeRendererSetting::kAuto;
  TechniqueSetting technique;  // "technique": {"name": "region", "roi": [x, y, z], ...}
  TransferFunctionSetting transferFunction;
  int transferFunctionLine = 0;  // in the protocol file
  StereoCamera stereoCamera = StereoCamera::kOffAxis;
  double motionAmplitudeDeg = 15.0;  // kinetic depth effect: rocking amplitude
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
  TargetCue targetCue = TargetCue::kReference;  // "target_cue"
};

struct Counterbalancing {
  CueOrder cueOrder = CueOrder::kLatinSquare;
  SystemOrder systemOrder = SystemOrder::kAlternate;
  bool shuffleFeatures = true;
  std::uint64_t seed = 1;
};

struct Protocol {
  std::string file;  // as given
  std::string name;
  std::string description;
  std::vector<SystemSpec> systems;  // in the listed order
  std::vector<Cue> cues;
  std::vector<DatasetSpec> datasets;
  TrialSettings trials;
  DisplayProfile display;
  Counterbalancing counterbalancing;
  std::string feedbackPrompt = "Please use this space to make any general comments:";
  ExportLabels exportLabels;  // "export": titles and labels of `study export` (export_labels.h)
  std::string text;           // the file's bytes, stored with each session
  std::string digest;         // of text: a resumed session must run the same protocol
  std::string hash;           // protocolHash(text): merged stations must share it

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

// The display profile of a stored protocol text (a session's protocol_text, validated when the
// session started): its "display" values, defaults where absent or unreadable.
[[nodiscard]] DisplayProfile storedDisplay(std::string_view protocolText);

// The protocol hash stored with every session (schema 6) and compared by `study merge`:
// textDigest of the canonical content, the JSON parsed and written back by nlohmann's dump()
// (object keys sorted, no whitespace, numbers in shortest round-trip form), so layout and key
// order do not change it but any value does. Text that is not JSON is hashed as it is.
[[nodiscard]] std::string protocolHash(std::string_view text);

}  // namespace dc::study
