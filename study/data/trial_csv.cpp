#include "study/data/trial_csv.h"

#include <array>
#include <fstream>
#include <string>

#include "volume/base/format.h"

namespace dc::study {
namespace {

// The first 19 as before schema 6; later columns are appended so readers by position keep
// working.
constexpr std::array<std::string_view, 31> kColumns{"participant_id",
                                                    "session_id",
                                                    "system",
                                                    "cue",
                                                    "trial_index",
                                                    "is_practice",
                                                    "target_x",
                                                    "target_y",
                                                    "target_z",
                                                    "placed_x",
                                                    "placed_y",
                                                    "placed_z",
                                                    "distance",
                                                    "time_s",
                                                    "source",
                                                    "completed_at",
                                                    "target_cue",
                                                    "technique",
                                                    "technique_params",
                                                    "dataset",
                                                    "feature",
                                                    "timed_out",
                                                    "frame_count",
                                                    "dropped_frames",
                                                    "screen_width_mm",
                                                    "viewing_distance_mm",
                                                    "parallax_budget_deg",
                                                    "stereo_output",
                                                    "station",
                                                    "eye_separation_mm",
                                                    "renderer"};

// Shortest text that reads back to the same double.
std::string number(double v) {
  for (int digits = 15; digits <= 17; ++digits) {
    std::string s = strf("%.*g", digits, v);
    if (std::strtod(s.c_str(), nullptr) == v) return s;
  }
  return strf("%.17g", v);
}

}  // namespace

std::span<const std::string_view> trialCsvColumns() {
  return kColumns;
}

std::string csvField(std::string_view s) {
  const bool quote = s.find_first_of(",\"\r\n") != std::string_view::npos ||
                     (!s.empty() && (s.front() == ' ' || s.back() == ' '));
  if (!quote) return std::string(s);
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

void writeTrialCsv(std::ostream& out, std::span<const TrialRecord> trials) {
  for (std::size_t i = 0; i < kColumns.size(); ++i) out << (i ? "," : "") << kColumns[i];
  out << "\n";
  for (const TrialRecord& t : trials) {
    out << csvField(t.participantId) << ',' << t.sessionId << ',' << csvField(t.system) << ','
        << csvField(t.cue) << ',' << t.trialIndex << ',' << (t.isPractice ? 1 : 0);
    for (double v : t.target) out << ',' << number(v);
    for (double v : t.placed) out << ',' << number(v);
    out << ',' << number(t.distance) << ',' << number(t.timeS) << ',' << csvField(t.source) << ','
        << csvField(t.completedAt) << ',' << csvField(t.targetCue) << ',' << csvField(t.technique)
        << ',' << csvField(t.techniqueParams) << ',' << csvField(t.dataset) << ','
        << csvField(t.feature) << ',' << (t.timedOut ? 1 : 0) << ','
        << (t.frameCount ? std::to_string(*t.frameCount) : "") << ','
        << (t.droppedFrames ? std::to_string(*t.droppedFrames) : "") << ','
        << number(t.screenWidthMm) << ',' << number(t.viewingDistanceMm) << ','
        << number(t.parallaxBudgetDeg) << ',' << csvField(t.stereoOutput) << ','
        << csvField(t.station) << ','
        << (t.eyeSeparationMm ? number(*t.eyeSeparationMm) : std::string()) << ','
        << csvField(t.renderer) << "\n";
  }
}

Result<void> writeTrialCsvFile(const std::string& path, std::span<const TrialRecord> trials) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) return ioError(path, "cannot create file");
  writeTrialCsv(f, trials);
  f.flush();
  if (!f) return ioError(path, "cannot write (disk full?)");
  return {};
}

}  // namespace dc::study
