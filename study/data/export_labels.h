// The words of the study export (table captions and headers, plot titles and axis labels),
// neutral by default and settable from the protocol's optional "export" key:
//   "export": {"title": "Marker placement", "labels": {"volume": "3D rendering"},
//              "latex_float": "table*"}
// "title" leads every caption and plot title; "labels" renames the systems (xray, volume),
// the cues (stereo, motion, stereo_motion) and the metrics (accuracy, time); "latex_float"
// is "table" (one-column pages, the default) or "table*" (spanning both columns).
#pragma once

#include <array>
#include <map>
#include <string>
#include <string_view>

#include "study/data/protocol_checker.h"
#include "volume/base/result.h"

namespace dc::study {

inline constexpr std::array<std::string_view, 7> kExportLabelKeys{
    "xray", "volume", "stereo", "motion", "stereo_motion", "accuracy", "time"};

struct ExportLabels {
  std::string title;  // empty: captions and titles start with what they show
  std::map<std::string, std::string, std::less<>> labels;  // overrides, by kExportLabelKeys
  std::string latexFloat = "table";                        // or "table*"

  // The display name of a system ("X-ray", "Volume"), a cue ("Stereo Only",
  // "Motion Only", "Stereo & Motion") or a metric ("Accuracy", "Time"); others as stored.
  [[nodiscard]] std::string label(const std::string& name) const;
  // "TITLE: what" with a title, else "What" (first letter raised).
  [[nodiscard]] std::string titled(const std::string& what) const;
};

// Reads the "export" member of a protocol (pointer "/export") into out; every problem goes
// to the checker (unknown keys and label names, wrong types, an unknown float).
void readExportLabels(JsonChecker& c, const nlohmann::json& exportKey, ExportLabels& out);

// The export words of a stored protocol text (a session's protocol_text): defaults when it
// has no "export" key; a bad one is a bad-input error naming `file` and the key.
[[nodiscard]] Result<ExportLabels> exportLabelsOfProtocolText(std::string_view text,
                                                              const std::string& file);

}  // namespace dc::study
