// The JSON Schemas in protocols/ against the loaders they describe: every shipped protocol and
// every JSON example of protocols/README.md validates; and on a corpus of documents mutated key
// by key (unknown keys, missing required keys, wrong types, numbers just outside and on their
// ranges, bad enum values, short arrays) the loader refuses whatever the schema refuses, the
// loader's key lists and value lists equal the schema's, and the corpus uses every schema key.
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "study/data/protocol.h"
#include "tests/json_schema.h"
#include "viewer/display_profile.h"
#include "volume/transfer_function.h"
#include "xray/scanner_geometry.h"

namespace dc {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::describe;
using testing::JsonSchema;

const fs::path kProtocols = fs::path(DEPTHCUE_SOURCE_DIR) / "protocols";

std::string readText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

JsonSchema schemaFile(const std::string& name) {
  return JsonSchema(json::parse(readText(kProtocols / name)));
}

// A loader: the messages of its refusal, empty when it accepts the document.
using Loader = std::function<std::vector<std::string>(const json&)>;

std::vector<std::string> protocolLoader(const json& doc) {
  auto p = study::parseProtocol(doc.dump(2), "corpus.json", kProtocols.string());
  std::vector<std::string> out;
  if (!p)
    for (const Error& e : p.error()) out.push_back(e.message);
  return out;
}

template <class Parse>
std::vector<std::string> firstError(Parse parse) {
  auto r = parse();
  if (r) return {};
  return {r.error().message};
}

std::vector<std::string> displayLoader(const json& doc) {
  return firstError([&] { return viewer::displayProfileFromJson(doc.dump(), "corpus.json"); });
}
std::vector<std::string> geometryLoader(const json& doc) {
  return firstError([&] { return xray::geometryFromJson(doc, "corpus.json"); });
}
std::vector<std::string> transferFunctionLoader(const json& doc) {
  return firstError([&] { return volume::TransferFunction::fromJson(doc.dump(), "corpus.json"); });
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& m : v) s += (s.empty() ? "" : " | ") + m;
  return s;
}

// The comma-separated list after `lead` in a loader's message ("(known: a, b)"), or none.
std::optional<std::set<std::string>> listIn(const std::vector<std::string>& messages,
                                            const std::regex& lead) {
  for (const auto& m : messages) {
    std::smatch match;
    if (!std::regex_search(m, match, lead)) continue;
    std::set<std::string> out;
    std::stringstream in(match[1].str());
    for (std::string item; std::getline(in, item, ',');) {
      item.erase(0, item.find_first_not_of(" \""));
      item.erase(item.find_last_not_of(" \"") + 1);
      if (!item.empty()) out.insert(item);
    }
    return out;
  }
  return std::nullopt;
}

const json kNoBranches = json::array();
const std::regex kKeyList(R"(\((?:known|expected):? ([^)]*)\))");
const std::regex kValueList(R"(one of:? ([A-Za-z0-9_\-"*, ]+))");

// Where a value of the document sits in the schema: its subschema and the $defs entry
// (or "#") that holds it, for messages an integrator can act on.
struct Site {
  std::string pointer;  // into the document
  const json* schema = nullptr;
  std::string def;
  // The same key's subschemas in the other branches of the parent's oneOf (systems[]: the
  // xray and volume systems), whose enums together make the loader's list of values.
  std::vector<const json*> siblings;
};

class Agreement {
 public:
  Agreement(std::string format, JsonSchema schema, Loader loader)
      : format_(std::move(format)), schema_(std::move(schema)), loader_(std::move(loader)) {}

  // Runs every mutation of every corpus document; failures name the format, pointer and key.
  void run(const std::vector<json>& corpus, const std::set<std::string>& acceptExceptions = {}) {
    acceptExceptions_ = acceptExceptions;
    for (const json& doc : corpus) {
      ASSERT_TRUE(schema_.validate(doc).empty())
          << format_ << " corpus document invalid: " << describe(schema_.validate(doc));
      ASSERT_TRUE(loader_(doc).empty())
          << format_ << " corpus document refused: " << joined(loader_(doc)) << "\n"
          << doc.dump();
      std::vector<Site> sites;
      collect(doc, schema_.at("#"), "", "#", sites);
      for (const Site& s : sites) mutate(doc, s);
    }
    // Every key the schema knows is used by the corpus, so every key is tried above.
    for (const auto& [def, keys] : schemaKeys_) {
      for (const auto& k : keys) {
        EXPECT_TRUE(usedKeys_[def].contains(k))
            << format_ << ": the corpus never uses key \"" << k << "\" of " << def
            << ": add it to a corpus document so that the loader is tried on it";
      }
    }
  }

 private:
  const json& deref(const json& s, std::string& def) const {
    const json* p = &s;
    while (p->is_object() && p->contains("$ref")) {
      def = (*p)["$ref"].get<std::string>();
      p = &schema_.at(def);
    }
    return *p;
  }

  // The subschema of `v` below schema `s`: through $ref, and into the one branch of a
  // oneOf/anyOf that validates v and says more about it.
  const json& resolve(const json& s, const json& v, std::string& def) const {
    const json& d = deref(s, def);
    if (d.contains("properties") || d.contains("items") || d.contains("prefixItems") ||
        d.contains("type"))
      return d;
    for (const char* k : {"oneOf", "anyOf"}) {
      if (!d.contains(k)) continue;
      for (const auto& branch : d[k]) {  // by reference: sites point into the schema
        std::string bdef = def;
        const json& b = deref(branch, bdef);
        if (!validAgainst(b, v)) continue;
        def = bdef;
        return resolve(b, v, def);
      }
    }
    return d;
  }

  bool validAgainst(const json& sub, const json& v) const {
    json wrapped = schema_.root();
    wrapped["$defs"]["__probe"] = sub;
    return JsonSchema(wrapped).validate(v, "#/$defs/__probe").empty();
  }

  void collect(const json& v, const json& s, const std::string& ptr, std::string def,
               std::vector<Site>& out, std::vector<const json*> siblings = {}) {
    const std::string outer = def;
    const json& d = resolve(s, v, def);
    out.push_back({ptr, &d, def, std::move(siblings)});
    if (v.is_object() && d.contains("properties")) {
      // The other branches of the oneOf that d was chosen from, if any.
      std::vector<const json*> branches;
      std::string ignored = outer;
      const json& o = deref(s, ignored);
      for (const auto& b : o.contains("oneOf") ? o["oneOf"] : kNoBranches) {
        std::string bdef;
        const json& bd = deref(b, bdef);
        if (&bd != &d && bd.contains("properties")) branches.push_back(&bd);
      }
      for (const auto& [k, _] : d["properties"].items()) schemaKeys_[def].insert(k);
      for (const auto& [k, child] : v.items()) {
        usedKeys_[def].insert(k);
        std::vector<const json*> same;
        for (const json* b : branches)
          if ((*b)["properties"].contains(k)) same.push_back(&(*b)["properties"][k]);
        if (d["properties"].contains(k))
          collect(child, d["properties"][k], ptr + "/" + k, def + "." + k, out, same);
      }
    }
    if (v.is_array()) {
      // References into the schema: the sites keep pointers to these subschemas.
      static const json kNone = json::array();
      const json& prefix = d.contains("prefixItems") ? d["prefixItems"] : kNone;
      for (std::size_t i = 0; i < v.size(); ++i) {
        if (i < prefix.size())
          collect(v[i], prefix[i], ptr + "/" + std::to_string(i),
                  def + "[" + std::to_string(i) + "]", out);
        else if (d.contains("items"))
          collect(v[i], d["items"], ptr + "/" + std::to_string(i), def + "[]", out);
      }
    }
  }

  // The loader must refuse what the schema refuses; what the schema accepts it must accept
  // too, except for the cross-field rules listed as exceptions (by pointer).
  void expectAgree(const json& doc, const std::string& what, const std::string& pointer,
                   bool schemaMustRefuse) {
    const auto violations = schema_.validate(doc);
    const auto refusal = loader_(doc);
    if (schemaMustRefuse) {
      EXPECT_FALSE(violations.empty()) << format_ << ": the schema accepts " << what;
    }
    if (!violations.empty()) {
      EXPECT_FALSE(refusal.empty()) << format_ << ": the schema refuses " << what << " ("
                                    << describe(violations) << ") but the loader accepts it";
    } else if (!refusal.empty() && !acceptExceptions_.contains(pointer)) {
      ADD_FAILURE() << format_ << ": the schema accepts " << what
                    << " but the loader refuses it: " << joined(refusal);
    }
  }

  void mutate(const json& doc, const Site& site) {
    const json::json_pointer jp(site.pointer);
    const json& v = doc.at(jp);
    const json& s = *site.schema;
    auto with = [&](const json& value) {
      json d = doc;
      d[jp] = value;
      return d;
    };
    const std::string at = site.pointer.empty() ? "the top level" : site.pointer;
    if (v.is_object() && s.contains("properties")) {
      // An unknown key: refused by both, and the loader's list of keys equals the schema's.
      json probe = v;
      probe["zz_unknown_key"] = 1;
      EXPECT_EQ(s.value("additionalProperties", json(true)), json(false))
          << format_ << ": schema " << site.def << " allows unknown keys";
      expectAgree(with(probe), "an unknown key at " + at, site.pointer, true);
      if (auto known = listIn(loader_(with(probe)), kKeyList)) {
        std::set<std::string> keys;
        for (const auto& [k, _] : s["properties"].items()) keys.insert(k);
        for (const auto& k : *known)
          EXPECT_TRUE(keys.contains(k)) << format_ << ": the loader accepts key \"" << k << "\" at "
                                        << at << " but the schema's " << site.def << " lacks it";
        for (const auto& k : keys)
          EXPECT_TRUE(known->contains(k))
              << format_ << ": the schema's " << site.def << " has key \"" << k
              << "\" but the loader refuses it at " << at;
      }
      for (const auto& r : s.value("required", json::array())) {
        json d = doc;
        d[jp].erase(r.get<std::string>());
        expectAgree(d, at + " without required key " + r.dump(), site.pointer, true);
      }
    }
    if (site.pointer.empty()) return;
    // A value of another type.
    const json wrong = v.is_string() ? json(12.5) : v.is_number() ? json("12") : json("x");
    expectAgree(with(wrong), at + " = " + wrong.dump(), site.pointer, false);
    if (v.is_array() && s.contains("minItems") && s["minItems"].get<std::size_t>() > 0) {
      json shorter = v;
      shorter.erase(shorter.size() - 1);
      if (shorter.size() < s["minItems"].get<std::size_t>())
        expectAgree(with(shorter), at + " with too few items", site.pointer, true);
    }
    if (v.is_string() && s.contains("enum")) {
      const json bad = "zz_not_a_value";
      expectAgree(with(bad), at + " = \"zz_not_a_value\"", site.pointer, true);
      if (auto listed = listIn(loader_(with(bad)), kValueList)) {
        std::set<std::string> values;
        for (const auto& e : s["enum"]) values.insert(e.get<std::string>());
        for (const json* sib : site.siblings) {
          std::string ignored;
          for (const auto& e : deref(*sib, ignored).value("enum", json::array()))
            values.insert(e.get<std::string>());
        }
        EXPECT_EQ(*listed, values) << format_ << ": the values of " << at << " (" << site.def
                                   << ") differ between the loader and the schema";
      }
    }
    if (v.is_number()) {
      const bool integer = s.value("type", json("")) == "integer";
      auto outside = [&](double bound, double dir) {
        const double delta = integer ? 1.0 : std::max(0.5, std::abs(bound) * 0.5);
        const double x = bound + dir * delta;
        expectAgree(with(integer ? json(static_cast<long long>(x)) : json(x)),
                    at + " = " + json(x).dump(), site.pointer, true);
      };
      auto inside = [&](double bound) {
        const json x = integer ? json(static_cast<long long>(bound)) : json(bound);
        expectAgree(with(x), at + " = " + x.dump() + " (a bound)", site.pointer, false);
      };
      if (s.contains("minimum")) {
        outside(s["minimum"].get<double>(), -1);
        inside(s["minimum"].get<double>());
      }
      if (s.contains("maximum")) {
        outside(s["maximum"].get<double>(), +1);
        inside(s["maximum"].get<double>());
      }
      if (s.contains("exclusiveMinimum"))
        expectAgree(with(s["exclusiveMinimum"]), at + " on its exclusive minimum", site.pointer,
                    true);
      if (integer) expectAgree(with(v.get<double>() + 0.5), at + " not whole", site.pointer, true);
    }
  }

  std::string format_;
  JsonSchema schema_;
  Loader loader_;
  std::set<std::string> acceptExceptions_;
  std::map<std::string, std::set<std::string>> schemaKeys_, usedKeys_;
};

// A protocol using every key of the schema (three data sets: features given in unit and in
// voxel coordinates, with and without dims, and from a Slicer markups file).
json fullProtocol() {
  return json::parse(R"({
    "format": "depthcue-protocol", "version": 1, "name": "corpus", "description": "every key",
    "datasets": [
      { "id": "a", "source": "phantom:head:64", "dims": [64, 64, 64], "spacing": [1, 1, 1],
        "orientation": "LPS", "view": "anterior",
        "features": [{ "id": "f1", "name": "one", "instruction": "the first", "unit": [0.5, 0.5, 0.5] }] },
      { "id": "b", "source": "phantom:head:64", "second": "phantom:tumour",
        "features": [{ "id": "f2", "voxel": [10, 20, 30] }] },
      { "id": "c", "source": "phantom:head:64", "markups": "../tests/data/markups/ct_avm_targets.fcsv" }
    ],
    "systems": [
      { "system": "xray", "dataset": "a",
        "settings": { "stereo_angle_deg": 4, "motion_range_deg": 20, "motion_frames": 24,
                      "window": [0, 1], "attenuation": "hu" } },
      { "system": "volume", "dataset": "b",
        "settings": { "compositing": "dvr", "transfer_function": "bone", "stereo_camera": "off_axis",
                      "motion_amplitude_deg": 15, "motion_period_s": 4, "image_size": 256,
                      "renderer": "auto",
                      "technique": { "name": "region", "roi": [0.5, 0.5, 0.5], "r0": 0.25, "a0": 0.25,
                                     "l": 0.5, "h": 0.5, "context_threshold": 0.1, "partial_storage": 4,
                                     "probe_centre": [0.5, 0.5, 0.5], "probe_size": [0.2, 0.2, 0.3],
                                     "probe_rotation": [0, 10, 0], "p": 2, "q": 4, "rho": 0.5,
                                     "beta": -2 } } }
    ],
    "cues": ["stereo", "motion", "stereo_motion"],
    "trials": { "per_condition": 2, "practice_per_condition": 1, "time_limit_s": 60,
                "cursor_start": [0.5, 0.5, 0.5], "target_cue": "text" },
    "display": { "screen_width_mm": 520, "screen_height_mm": 325, "viewing_distance_mm": 700,
                 "resolution": [1920, 1200], "refresh_hz": 60, "parallax_budget_deg": 1.5,
                 "stereo_output": "anaglyph", "monitor": 1, "window": [800, 600] },
    "counterbalancing": { "cue_order": "fixed", "system_order": "fixed", "shuffle_features": false, "seed": 3 },
    "feedback_prompt": "Comments?",
    "export": { "title": "Depth study", "latex_float": "table*",
                "labels": { "xray": "Radiographs", "volume": "Renderings", "stereo": "Stereo",
                            "motion": "Motion", "stereo_motion": "Both", "accuracy": "Error",
                            "time": "Time" } }
  })");
}

TEST(SchemaAgreement, ProtocolLoaderAndSchemaAgreeKeyByKey) {
  // The protocol loader refuses every mutation the schema refuses, knows exactly the schema's keys
  // and values, and accepts values on the schema's bounds.
  Agreement a("protocol", schemaFile("depthcue-protocol.schema.json"), protocolLoader);
  json auto_angle = fullProtocol();
  auto_angle["systems"][0]["settings"]["stereo_angle_deg"] = "auto";
  auto_angle["display"]["window"] = "fullscreen";
  // The techniques with the data set's second volume: dual, and visibility with a functional
  // window or a geometric ROI.
  const std::string tp = "/systems/1/settings/technique";
  json dual = fullProtocol(), window = fullProtocol(), ellipsoid = fullProtocol();
  dual[json::json_pointer(tp)] = json::parse(R"({"name": "dual", "focus": "first",
      "roi": [0.5, 0.5, 0.5], "r0": 0.3, "a0": 0.3, "l": 0.2, "h": 0.2, "context_threshold": 0.1})");
  window[json::json_pointer(tp)] = json::parse(R"({"name": "visibility", "window": [100, 200, 10],
      "visibility": 0.7, "iterations": 2, "exponent": 1.5, "discard_below": 0.1, "bins": 8})");
  ellipsoid[json::json_pointer(tp)] = json::parse(R"({"name": "visibility",
      "roi": [0.5, 0.5, 0.5], "roi_radii": [0.1, 0.2, 0.1]})");
  // On a bound, dims of 1 put the other features' voxel outside them; l and h bound each other,
  // and so do the window's lo and hi (its ramp must not be negative).
  a.run({fullProtocol(), auto_angle, dual, window, ellipsoid},
        {"/datasets/0/dims/0", "/datasets/0/dims/1", "/datasets/0/dims/2", tp + "/l", tp + "/h",
         tp + "/window/0", tp + "/window/1", tp + "/window/2"});
}

TEST(SchemaAgreement, DisplayProfileLoaderAndSchemaAgree) {
  // The display-profile reader refuses every mutation its schema refuses and knows exactly its keys
  // and output modes.
  Agreement a("display profile", schemaFile("display-profile.schema.json"), displayLoader);
  a.run({json::parse(R"({"name": "lab", "screen_mm": [531, 299], "resolution_px": [1920, 1080],
                         "viewing_distance_mm": 650, "interpupillary_mm": 63,
                         "output_mode": "anaglyph-dubois"})")});
}

TEST(SchemaAgreement, ScannerGeometryLoaderAndSchemaAgree) {
  // The geometry reader refuses every mutation its schema refuses and knows exactly its keys.
  Agreement a("scanner geometry", schemaFile("scanner-geometry.schema.json"), geometryLoader);
  a.run({json::parse(R"({"comment": "c", "source_to_detector_mm": 1300, "detector_width_mm": 680,
                         "scan_length_mm": 1800, "pixel_pitch_mm": 0.06,
                         "centre_of_rotation_mm": [0, 800], "gantry_range_deg": [0, 90]})"),
         json::parse(R"({"pixel_pitch_x_mm": 0.1, "pixel_pitch_y_mm": 0.2})"),
         json::parse(R"({"image_width_px": 1000, "image_height_px": 2000})")},
        // On a bound the distances and pitches meet the cross-field rules: the centre lies
        // between source and detector, each axis's pixel count stays within [1, 2^20], and
        // the gantry range's min is not above its max.
        {"/source_to_detector_mm", "/detector_width_mm", "/scan_length_mm", "/pixel_pitch_mm",
         "/pixel_pitch_x_mm", "/pixel_pitch_y_mm", "/gantry_range_deg/0", "/gantry_range_deg/1"});
}

TEST(SchemaAgreement, TransferFunctionLoaderAndSchemaAgree) {
  // The transfer-function reader refuses every mutation its schema refuses and knows exactly its
  // keys.
  Agreement a("transfer function", schemaFile("transfer-function.schema.json"),
              transferFunctionLoader);
  a.run({json::parse(R"({"colour": [[-1000, 0, 0, 0], [300, 1, 0.9, 0.8]],
                         "opacity": [[150, 0], [400, 0.6]], "reference_spacing": 1})")});
}

TEST(SchemaAgreement, ShippedProtocolsValidate) {
  // Every protocol in protocols/ validates against the schema and loads.
  const JsonSchema schema = schemaFile("depthcue-protocol.schema.json");
  int n = 0;
  for (const auto& e : fs::directory_iterator(kProtocols)) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() != ".json" || name.ends_with(".schema.json")) continue;
    const json doc = json::parse(readText(e.path()));
    EXPECT_EQ(describe(schema.validate(doc)), "") << name;
    EXPECT_EQ(joined(protocolLoader(doc)), "") << name;
    ++n;
  }
  EXPECT_GE(n, 2);
  const JsonSchema geometry = schemaFile("scanner-geometry.schema.json");
  for (const auto& e : fs::directory_iterator(kProtocols / "geometry")) {
    const json doc = json::parse(readText(e.path()));
    EXPECT_EQ(describe(geometry.validate(doc)), "") << e.path().filename();
    EXPECT_EQ(joined(geometryLoader(doc)), "") << e.path().filename();
  }
}

struct Fenced {
  std::string info;  // after the backticks: "json depthcue-protocol.schema.json#/$defs/x"
  std::string body;
  int line = 0;
};

std::vector<Fenced> fencedBlocks(const std::string& text) {
  std::vector<Fenced> out;
  std::istringstream in(text);
  std::optional<Fenced> open;
  int n = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    if (line.starts_with("```")) {
      if (open) {
        out.push_back(*open);
        open.reset();
      } else {
        open = Fenced{line.substr(3), "", n};
      }
    } else if (open) {
      open->body += line + "\n";
    }
  }
  return out;
}

TEST(SchemaAgreement, ReadmeJsonExamplesValidate) {
  // Every JSON example in protocols/README.md validates against the schema its fence names, and
  // every whole-file example also loads.
  const auto blocks = fencedBlocks(readText(kProtocols / "README.md"));
  std::map<std::string, Loader> loaders = {
      {"depthcue-protocol.schema.json", protocolLoader},
      {"display-profile.schema.json", displayLoader},
      {"scanner-geometry.schema.json", geometryLoader},
      {"transfer-function.schema.json", transferFunctionLoader}};
  std::set<std::string> seen;
  for (const Fenced& b : blocks) {
    if (!b.info.starts_with("json")) continue;
    const std::string ref = b.info.size() > 5 ? b.info.substr(5) : "";
    ASSERT_FALSE(ref.empty()) << "README.md:" << b.line << ": a json block must name its schema";
    const std::string file = ref.substr(0, ref.find('#'));
    const std::string pointer =
        ref.find('#') == std::string::npos ? "#" : ref.substr(ref.find('#'));
    ASSERT_TRUE(loaders.contains(file)) << "README.md:" << b.line << ": unknown schema " << file;
    const json doc = json::parse(b.body);
    EXPECT_EQ(describe(schemaFile(file).validate(doc, pointer)), "") << "README.md:" << b.line;
    if (pointer == "#") {
      EXPECT_EQ(joined(loaders[file](doc)), "") << "README.md:" << b.line;
    }
    seen.insert(file);
  }
  EXPECT_EQ(seen.size(), loaders.size()) << "every JSON format has an example";
}

TEST(SchemaAgreement, ValidatorRefusesWhatItShould) {
  // The test validator itself refuses each kind of violation the schemas rely on.
  const JsonSchema s(json::parse(R"({
    "type": "object", "required": ["a"], "additionalProperties": false,
    "properties": {
      "a": {"type": "integer", "minimum": 1, "maximum": 3},
      "b": {"type": "array", "items": {"$ref": "#/$defs/e"}, "minItems": 1, "uniqueItems": true},
      "c": {"oneOf": [{"type": "number", "exclusiveMinimum": 0}, {"type": "string", "pattern": "^x+$"}]}
    },
    "$defs": {"e": {"type": "string", "enum": ["p", "q"]}}
  })"));
  EXPECT_TRUE(s.validate(json::parse(R"({"a": 2, "b": ["p", "q"], "c": "xx"})")).empty());
  for (const char* bad :
       {R"({"b": ["p"]})", R"({"a": 4})", R"({"a": 1.5})", R"({"a": 1, "z": 0})",
        R"({"a": 1, "b": []})", R"({"a": 1, "b": ["p", "p"]})", R"({"a": 1, "b": ["r"]})",
        R"({"a": 1, "c": 0})", R"({"a": 1, "c": "y"})"})
    EXPECT_FALSE(s.validate(json::parse(bad)).empty()) << bad;
  EXPECT_TRUE(s.validate(json::parse(R"({"a": 2.0})")).empty())
      << "2.0 is an integer in JSON Schema";
}

}  // namespace
}  // namespace dc
