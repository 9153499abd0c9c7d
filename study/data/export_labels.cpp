#include "study/data/export_labels.h"

#include <algorithm>
#include <cctype>

#include "study/data/json_lines.h"

namespace dc::study {
namespace {

constexpr std::array<std::pair<std::string_view, std::string_view>, 7> kDefaults{{
    {"xray", "X-ray"},
    {"volume", "Volume"},
    {"stereo", "Stereo Only"},
    {"motion", "Motion Only"},
    {"stereo_motion", "Stereo & Motion"},
    {"accuracy", "Accuracy"},
    {"time", "Time"},
}};

}  // namespace

std::string ExportLabels::label(const std::string& name) const {
  if (auto it = labels.find(name); it != labels.end()) return it->second;
  for (const auto& [key, text] : kDefaults)
    if (key == name) return std::string(text);
  return name;
}

std::string ExportLabels::titled(const std::string& what) const {
  if (!title.empty()) return title + ": " + what;
  std::string s = what;
  if (!s.empty()) s[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(s[0])));
  return s;
}

void readExportLabels(JsonChecker& c, const nlohmann::json& j, ExportLabels& out) {
  const std::string p = "/export";
  if (!c.object(j, p, {"title", "labels", "latex_float"})) return;
  c.text(j, p, "title", out.title);
  c.choice(j, p, "latex_float", out.latexFloat, {"table", "table*"});
  const nlohmann::json* labels = c.member(j, p, "labels", false);
  if (!labels) return;
  const std::string lp = childPointer(p, "labels");
  if (!c.object(*labels, lp,
                {kExportLabelKeys[0], kExportLabelKeys[1], kExportLabelKeys[2], kExportLabelKeys[3],
                 kExportLabelKeys[4], kExportLabelKeys[5], kExportLabelKeys[6]}))
    return;
  for (std::string_view key : kExportLabelKeys) {
    std::string text;
    c.text(*labels, lp, key, text);
    if (!text.empty()) out.labels[std::string(key)] = text;
  }
}

Result<ExportLabels> exportLabelsOfProtocolText(std::string_view text, const std::string& file) {
  ExportLabels out;
  auto parsed = parseJsonWithLines(text, file);
  if (!parsed) return std::unexpected(parsed.error());
  if (!parsed->value.is_object() || !parsed->value.contains("export")) return out;
  JsonChecker c(parsed->lines, file);
  readExportLabels(c, parsed->value["export"], out);
  auto errors = c.takeErrors();
  if (!errors.empty()) return std::unexpected(errors.front());
  return out;
}

}  // namespace dc::study
