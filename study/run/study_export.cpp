#include "study/run/study_export.h"

#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>

#include <nlohmann/json.hpp>

#include "study/data/box_plot.h"
#include "study/data/study_store.h"
#include "study/data/study_summary.h"
#include "study/data/tables.h"
#include "study/data/trial_csv.h"
#include "study/data/two_way_analysis.h"
#include "volume/base/format.h"
#include "volume/base/progress.h"
#include "volume/image.h"
#include "volume/image_text.h"

namespace dc::study {
using namespace dc::volume;
namespace {

namespace fs = std::filesystem;

Result<void> writeText(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  if (!out) return ioError(path.string(), "cannot create file");
  out << text;
  out.close();
  if (!out) return ioError(path.string(), "write failed");
  return {};
}

// The system × cue two-way repeated-measures ANOVA of one metric over the counted trials
// (no practice, finite values), as `stats anova --within system,cue` computes it.
struct TwoWayResult {
  std::string metric;
  std::optional<TwoWayReport> report;
  std::string skipped;
};

std::vector<TwoWayResult> systemByCue(const std::vector<TrialRecord>& trials) {
  std::vector<TwoWayResult> out;
  for (const auto& [metric, column] : {std::pair{"accuracy", 0}, std::pair{"time", 1}}) {
    std::string csv = "participant,system,cue,value\n";
    for (const TrialRecord& t : trials) {
      if (t.isPractice || !std::isfinite(t.distance) || !std::isfinite(t.timeS)) continue;
      csv += csvField(t.subject()) + "," + csvField(t.system) + "," + csvField(t.cue) + "," +
             strf("%.17g", column == 0 ? t.distance : t.timeS) + "\n";
    }
    TwoWayResult r{metric, std::nullopt, ""};
    auto table = parseCsv(csv, "trials");
    auto report = table ? twoWayFromCsv(*table, "system", "cue", "participant", "value")
                        : Result<TwoWayReport>(std::unexpected(table.error()));
    if (report)
      r.report = std::move(*report);
    else
      r.skipped = report.error().message;
    out.push_back(std::move(r));
  }
  return out;
}

nlohmann::json twoWayJson(const std::vector<TwoWayResult>& results) {
  nlohmann::json out = nlohmann::json::array();
  for (const TwoWayResult& r : results)
    out.push_back({{"metric", r.metric},
                   {"anova", r.report ? toJson(*r.report) : nlohmann::json(nullptr)},
                   {"note", r.skipped}});
  return out;
}

std::string twoWayText(const std::vector<TwoWayResult>& results) {
  std::string t;
  for (const TwoWayResult& r : results) {
    t += "== system x cue, " + r.metric + " ==\n";
    t += r.report ? toText(*r.report) : "skipped: " + r.skipped + "\n";
    t += "\n";
  }
  return t;
}

nlohmann::json resultsJson(const StudySummary& s) {
  nlohmann::json j = {{"trials", s.trials},
                      {"practice_excluded", s.practiceExcluded},
                      {"non_finite_excluded", s.nonFiniteExcluded}};
  nlohmann::json anovas = nlohmann::json::array();
  for (const auto& a : s.anovas)
    anovas.push_back({{"system", a.system},
                      {"metric", a.metric},
                      {"anova", a.report ? toJson(*a.report) : nlohmann::json(nullptr)},
                      {"note", a.skipped}});
  j["anovas"] = anovas;
  nlohmann::json cells = nlohmann::json::array();
  for (const auto& c : s.cells) {
    nlohmann::json cell = {{"system", c.system}, {"cue", c.cue}, {"n", c.distance.size()}};
    for (auto [name, d] : {std::pair{"accuracy", &c.accuracy}, std::pair{"time", &c.time}})
      if (*d)
        cell[name] = {{"mean", (*d)->mean},     {"sd", jsonNumber((*d)->sd)},
                      {"median", (*d)->median}, {"q1", (*d)->q1},
                      {"q3", (*d)->q3},         {"min", (*d)->min},
                      {"max", (*d)->max}};
    cell["pearson_time_accuracy"] = c.correlation
                                        ? toJson(*c.correlation)
                                        : nlohmann::json({{"skipped", c.correlationSkipped}});
    cells.push_back(cell);
  }
  j["cells"] = cells;
  return j;
}

std::string resultsText(const StudySummary& s, const ExportLabels& l) {
  std::string t = anovaMarkdown(s, l) + "\n";
  for (const auto& a : s.anovas) {
    t += "== " + l.label(a.system) + ", " + a.metric + " across cues ==\n";
    if (a.report) t += toText(*a.report);
    if (!a.skipped.empty()) t += "note: " + a.skipped + "\n";
    t += "\n";
  }
  for (const auto& c : s.cells) {
    t += l.label(c.system) + ", " + l.label(c.cue) + ": ";
    t += c.correlation ? toText(*c.correlation) : "no correlation (" + c.correlationSkipped + ")\n";
  }
  return t;
}

// The PNG's text in DejaVu Sans (TrueType, antialiased, with descenders) at the SVG's sizes;
// the built-in pixel font, with one warning, where fonts-dejavu-core is not installed.
Result<void> writePlot(const fs::path& dir, const std::string& stem, const BoxPlot& plot) {
  auto svg = boxPlotSvg(plot);
  if (!svg) return std::unexpected(svg.error());
  if (auto ok = writeText(dir / (stem + ".svg"), *svg); !ok) return ok;
  auto canvas = boxPlotCanvas(plot);
  if (!canvas) return std::unexpected(canvas.error());
  const std::string font = plotFontPath();
  static std::atomic<bool> warned{false};
  if (font.empty() && !warned.exchange(true)) {
    std::fprintf(stderr,
                 "depthcue: warning: DejaVu Sans (package fonts-dejavu-core) is not installed; "
                 "PNG plots use the built-in pixel font\n");
  }
  const std::vector<std::uint8_t> rgb = canvas->raster(font.empty());
  Image img(canvas->width(), canvas->height(), 3);
  for (std::size_t i = 0; i < rgb.size(); ++i) img.pixels[i] = rgb[i] / 255.0f;
  for (const Shape& s : font.empty() ? std::vector<Shape>{} : canvas->shapes()) {
    if (s.kind != Shape::Kind::kText) continue;
    const TextAlign align = s.anchor == TextAnchor::kStart    ? TextAlign::kLeft
                            : s.anchor == TextAnchor::kMiddle ? TextAlign::kCenter
                                                              : TextAlign::kRight;
    const std::array<float, 3> ink{s.stroke.r / 255.0f, s.stroke.g / 255.0f, s.stroke.b / 255.0f};
    if (auto ok =
            drawText(img, static_cast<int>(std::lround(s.x0)), static_cast<int>(std::lround(s.y0)),
                     s.text, static_cast<int>(std::lround(s.fontPx)), ink, align, font);
        !ok)
      return ok;
  }
  return writeImage((dir / (stem + ".png")).string(), img, PixelDepth::kU8);
}

}  // namespace

Result<std::vector<TrialRecord>> readStudyTrials(const std::string& dbPath,
                                                 const std::string& source) {
  StoreOptions ro;
  ro.readOnly = true;  // analysis never writes to the study database
  auto store = StudyStore::open(dbPath, ro);
  if (!store) return std::unexpected(store.error());
  auto all = store->trialResults();
  if (!all) return std::unexpected(all.error());
  return trialsOfSource(*all, source);
}

Result<std::vector<TrialRecord>> trialsOfSource(const std::vector<TrialRecord>& all,
                                                const std::string& source) {
  if (!source.empty() && source != "human" && source != "scripted")
    return badUsage("the source must be human or scripted, not '" + source + "'");
  std::size_t human = 0, scripted = 0;
  for (const TrialRecord& t : all) (t.source == "human" ? human : scripted)++;
  std::string want = source;
  if (want.empty()) {
    if (human > 0 && scripted > 0)
      return badUsage(
          strf("the database holds %zu human and %zu scripted trials, never pooled: "
               "choose --source human or --source scripted",
               human, scripted));
    want = human > 0 ? "human" : "scripted";
  }
  std::vector<TrialRecord> out;
  for (const TrialRecord& t : all)
    if (t.source == want) out.push_back(t);
  return out;
}

Result<ExportLabels> readStudyExportLabels(const std::string& dbPath) {
  StoreOptions ro;
  ro.readOnly = true;
  auto store = StudyStore::open(dbPath, ro);
  if (!store) return std::unexpected(store.error());
  auto text =
      store->database().queryText("SELECT protocol_text FROM sessions ORDER BY session_id LIMIT 1");
  if (!text) return std::unexpected(Error{ErrorCode::kDatabase, text.error().str(), dbPath, 0});
  if (!*text) return ExportLabels{};
  return exportLabelsOfProtocolText(**text, dbPath + " (protocol of its first session)");
}

Result<void> exportStudy(const std::vector<TrialRecord>& trials, const std::string& outDir,
                         const ExportLabels& labels, bool progress) {
  Progress steps("study export", 4, progress);
  std::error_code ec;
  fs::create_directories(outDir, ec);
  if (ec) return ioError(outDir, "cannot create folder: " + ec.message());
  const fs::path dir(outDir);
  // The tidy per-trial CSV is the storage side's format (trial_csv.h), so both agree.
  if (auto ok = writeTrialCsvFile((dir / "trials.csv").string(), trials); !ok) return ok;
  steps.step("trials.csv");
  const StudySummary s = summarizeTrials(trials);
  const std::vector<TwoWayResult> twoWay = systemByCue(trials);
  nlohmann::json results = resultsJson(s);
  results["system_by_cue"] = twoWayJson(twoWay);
  const std::pair<const char*, std::string> files[] = {
      {"table4.md", table4Markdown(s, labels)},
      {"table4.tex", table4Latex(s, labels)},
      {"table5.md", table5Markdown(s, labels)},
      {"table5.tex", table5Latex(s, labels)},
      {"anova.json", dumpJson(results) + "\n"},
      {"anova.txt", resultsText(s, labels) + "\n" + twoWayText(twoWay)}};
  for (const auto& [name, text] : files)
    if (auto ok = writeText(dir / name, text); !ok) return ok;
  steps.step("tables 4 and 5, ANOVAs");
  if (auto ok = writePlot(dir, "accuracy_boxplot", accuracyBoxPlot(s, labels)); !ok) return ok;
  steps.step("accuracy box plot");
  if (auto ok = writePlot(dir, "time_boxplot", timeBoxPlot(s, labels)); !ok) return ok;
  steps.step("time box plot");
  return {};
}

}  // namespace dc::study
