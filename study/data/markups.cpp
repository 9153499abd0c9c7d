#include "study/data/markups.h"

#include <cmath>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "volume/base/format.h"
#include "volume/base/input_file.h"

namespace dc::study {
namespace {

using nlohmann::json;

// Positions past a kilometre are no anatomy: a unit mix-up or garbage.
constexpr double kMaxMm = 1e6;

enum class Frame { kRas, kLps };

// "LPS", "RAS" (Slicer 4.11+), or the older fcsv codes 0 (RAS) and 1 (LPS).
Result<Frame> frameNamed(std::string name, const std::string& file) {
  while (!name.empty() && std::isspace(static_cast<unsigned char>(name.back()))) name.pop_back();
  while (!name.empty() && std::isspace(static_cast<unsigned char>(name.front()))) name.erase(0, 1);
  if (name == "RAS" || name == "0") return Frame::kRas;
  if (name == "LPS" || name == "1") return Frame::kLps;
  return badInput(file, "coordinate system \"" + name +
                            "\" is not supported (markups must be in LPS or RAS millimetres)");
}

// LPS and RAS differ in the signs of x and y.
std::array<double, 3> toRas(const std::array<double, 3>& p, Frame f) {
  return f == Frame::kRas ? p : std::array<double, 3>{-p[0], -p[1], p[2]};
}

Result<void> checkPoint(const MarkupPoint& p, const std::string& file,
                        std::set<std::string>& labels) {
  if (p.label.empty()) return badInput(file, "a markups point has no label", p.line);
  if (!labels.insert(p.label).second)
    return badInput(file, "markups point label \"" + p.label + "\" is used twice", p.line);
  for (double v : p.rasMm) {
    if (!(std::isfinite(v) && std::abs(v) <= kMaxMm))
      return badInput(file, "markups point \"" + p.label + "\" has a position outside ±1e6 mm",
                      p.line);
  }
  return {};
}

Result<std::vector<MarkupPoint>> parseMrkJson(std::string_view text, const std::string& file) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    return badInput(file, std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object() || !j.contains("markups") || !j["markups"].is_array())
    return badInput(file, "not a Slicer markups file (no \"markups\" array)");
  std::vector<MarkupPoint> out;
  std::set<std::string> labels;
  for (const json& m : j["markups"]) {
    if (!m.is_object()) return badInput(file, "each of \"markups\" must be an object");
    if (!m.contains("coordinateSystem") || !m["coordinateSystem"].is_string())
      return badInput(file, "a markup states no \"coordinateSystem\" (LPS or RAS)");
    auto frame = frameNamed(m["coordinateSystem"].get<std::string>(), file);
    if (!frame) return std::unexpected(frame.error());
    if (m.contains("coordinateUnits") && m["coordinateUnits"] != "mm")
      return badInput(file, "coordinateUnits " + m["coordinateUnits"].dump() + " (only mm)");
    if (!m.contains("controlPoints")) continue;
    if (!m["controlPoints"].is_array()) return badInput(file, "\"controlPoints\" must be an array");
    for (const json& c : m["controlPoints"]) {
      MarkupPoint p;
      if (c.contains("label") && c["label"].is_string()) p.label = c["label"].get<std::string>();
      if (c.contains("description") && c["description"].is_string())
        p.description = c["description"].get<std::string>();
      if (c.value("positionStatus", std::string("defined")) != "defined")
        return badInput(file, "markups point \"" + p.label + "\" has no defined position");
      const json pos = c.value("position", json());
      if (!pos.is_array() || pos.size() != 3 || !pos[0].is_number() || !pos[1].is_number() ||
          !pos[2].is_number())
        return badInput(file, "markups point \"" + p.label + "\": position must be [x, y, z]");
      p.rasMm = toRas({pos[0].get<double>(), pos[1].get<double>(), pos[2].get<double>()}, *frame);
      if (auto ok = checkPoint(p, file, labels); !ok) return std::unexpected(ok.error());
      out.push_back(std::move(p));
    }
  }
  if (out.empty()) return badInput(file, "the markups file has no control points");
  return out;
}

// One CSV row; fields may be quoted ("a, b"), quotes doubled inside.
std::vector<std::string> csvFields(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      out.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      out.emplace_back();
    } else if (c != '\r') {
      out.back() += c;
    }
  }
  return out;
}

Result<std::vector<MarkupPoint>> parseFcsv(std::string_view text, const std::string& file) {
  std::optional<Frame> frame;
  // Slicer's column order, unless a "# columns =" line says otherwise.
  std::vector<std::string> columns = {
      "id", "x",   "y",   "z",    "ow",    "ox",   "oy",
      "oz", "vis", "sel", "lock", "label", "desc", "associatedNodeID"};
  std::vector<MarkupPoint> out;
  std::set<std::string> labels;
  std::istringstream in{std::string(text)};
  int n = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    if (line.starts_with("#")) {
      const auto eq = line.find('=');
      if (eq == std::string::npos) continue;
      std::string key = line.substr(1, eq - 1);
      std::erase_if(key, [](char c) { return std::isspace(static_cast<unsigned char>(c)); });
      if (key == "CoordinateSystem") {
        auto f = frameNamed(line.substr(eq + 1), file);
        if (!f) return badInput(file, f.error().message, n);
        frame = *f;
      } else if (key == "columns") {
        columns = csvFields(line.substr(eq + 1));
        for (auto& c : columns) std::erase_if(c, [](char ch) { return ch == ' '; });
      }
      continue;
    }
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (!frame)
      return badInput(file, "no \"# CoordinateSystem = LPS|RAS\" line before the first point", n);
    const auto fields = csvFields(line);
    auto column = [&](const std::string& name) -> std::optional<std::string> {
      for (std::size_t i = 0; i < columns.size() && i < fields.size(); ++i)
        if (columns[i] == name) return fields[i];
      return std::nullopt;
    };
    MarkupPoint p;
    p.line = n;
    p.label = column("label").value_or("");
    p.description = column("desc").value_or("");
    std::array<double, 3> xyz{};
    const char* axes[] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a) {
      const std::string v = column(axes[a]).value_or("");
      char* end = nullptr;
      xyz[a] = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0')
        return badInput(
            file,
            strf("point \"%s\": %s = \"%s\" is not a number", p.label.c_str(), axes[a], v.c_str()),
            n);
    }
    p.rasMm = toRas(xyz, *frame);
    if (auto ok = checkPoint(p, file, labels); !ok) return std::unexpected(ok.error());
    out.push_back(std::move(p));
  }
  if (out.empty()) return badInput(file, "the markups file has no points");
  return out;
}

}  // namespace

Result<std::vector<MarkupPoint>> parseMarkups(std::string_view text, const std::string& file) {
  if (file.ends_with(".fcsv")) return parseFcsv(text, file);
  if (file.ends_with(".json")) return parseMrkJson(text, file);
  return badInput(file, "a markups file must be a Slicer .mrk.json or .fcsv");
}

Result<std::vector<MarkupPoint>> loadMarkups(const std::string& path) {
  auto text = readTextFile(path);
  if (!text) return std::unexpected(text.error());
  return parseMarkups(*text, path);
}

}  // namespace dc::study
