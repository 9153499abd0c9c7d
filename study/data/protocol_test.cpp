// Protocol files: the shipped ones load; every kind of mistake is reported, all at once, each
// with the line it is on; feature points are normalised to the unit cube.
#include "study/data/protocol.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "study/data/json_lines.h"
#include "study/data/session_plan.h"

namespace dc::study {
namespace {

const std::string kSource = DEPTHCUE_SOURCE_DIR;

std::string messages(const ProtocolErrors& errors) {
  std::string s;
  for (const auto& e : errors) s += e.str() + "\n";
  return s;
}

TEST(Protocol, ShippedProtocolsLoad) {
  // protocols/replication.json and demo.json validate: both systems, the three cues.
  for (const char* name : {"replication.json", "demo.json"}) {
    auto p = loadProtocol(kSource + "/protocols/" + name);
    ASSERT_TRUE(p) << messages(p.error());
    EXPECT_EQ(p->systems.size(), 2u);
    EXPECT_EQ(p->cues.size(), 3u);
    ASSERT_EQ(p->datasets.size(), 1u);
    EXPECT_TRUE(p->datasets[0].phantomFeatures);
    EXPECT_TRUE(p->datasets[0].source.starts_with("phantom:head"));
    EXPECT_EQ(p->digest.size(), 16u);
  }
  auto rep = loadProtocol(kSource + "/protocols/replication.json");
  ASSERT_TRUE(rep);
  EXPECT_EQ(rep->trials.perCondition, 6);
  EXPECT_EQ(rep->systems[1].volume.stereoCamera, StereoCamera::kOffAxis);
  // Both shipped protocols make the target unambiguous: the demo draws the target bead red in
  // the stimulus; the replication (36 highlighted scenes would hold 1.5 GB of frames) rings it
  // in a reference view before each trial.
  EXPECT_EQ(loadProtocol(kSource + "/protocols/demo.json")->trials.targetCue,
            TargetCue::kHighlight);
  EXPECT_EQ(rep->trials.targetCue, TargetCue::kReference);
}

TEST(Protocol, EveryMistakeIsListedWithItsLine) {
  // Unknown keys, wrong types, missing keys, bad values, a missing file and a dangling
  // reference all come back together, each on the right line.
  const std::string text = R"({
  "format": "depthcue-protocol",
  "version": 1,
  "colour": "red",
  "datasets": [
    { "id": "ct", "source": "no/such/file.nrrd", "features": [
      { "id": "a", "unit": [0.5, 1.5, 0.2] },
      { "id": "b", "unit": [0.1, "x", 0.2] },
      { "id": "c" }
    ] },
    { "id": "ph", "source": "phantom:head:32", "features": "beads" }
  ],
  "systems": [
    { "system": "xray", "dataset": "nowhere", "settings": { "stereo_angle_deg": "four" } },
    { "system": "hologram", "dataset": "ct" },
    { "system": "volume", "dataset": "ct", "settings": { "stereo_camera": "fish_eye", "zoom": 2 } }
  ],
  "cues": ["stereo", "smell", "stereo"],
  "trials": { "per_condition": 0, "practice_per_condition": 1.5 },
  "display": { "refresh_hz": -60, "resolution": [1920] },
  "counterbalancing": { "cue_order": "random", "shuffle_features": "yes" }
})";
  auto p = parseProtocol(text, "bad.json", kSource);
  ASSERT_FALSE(p);
  const auto& errors = p.error();
  const std::string all = messages(errors);
  struct Want {
    int line;
    const char* text;
  };
  const Want wants[] = {
      {1, "missing required key name"},
      {4, "unknown key \"colour\""},
      {6, "data set file does not exist"},
      {7, "datasets[0].features[0].unit[1] = 1.5 is outside [0, 1]"},
      {8, "datasets[0].features[1].unit[1] must be a number, not string"},
      {9, "needs exactly one of \"unit\" or \"voxel\""},
      {11, "must be \"phantom\" or an array"},
      {14, "systems[0].settings.stereo_angle_deg must be a number"},
      {14, "names data set \"nowhere\", which is not in datasets"},
      {15, "systems[1].system = \"hologram\" is not one of: xray, volume"},
      {16, "systems[2].settings.stereo_camera = \"fish_eye\""},
      {16, "unknown key \"zoom\""},
      {18, "cues[1] = \"smell\""},
      {18, "cue \"stereo\" is listed twice"},
      {19, "trials.per_condition = 0 is outside [1, 1000]"},
      {19, "trials.practice_per_condition must be an integer"},
      {20, "display.refresh_hz = -60 is outside"},
      {20, "display.resolution must be an array of 2 numbers"},
      {21, "counterbalancing.cue_order = \"random\""},
      {21, "counterbalancing.shuffle_features must be true or false"},
  };
  for (const Want& w : wants) {
    bool found = false;
    for (const Error& e : errors) {
      if (e.line == w.line && e.message.find(w.text) != std::string::npos) found = true;
    }
    EXPECT_TRUE(found) << "line " << w.line << ": " << w.text << "\n--- got:\n" << all;
  }
  EXPECT_EQ(errors.size(), std::size(wants)) << all;
  for (const Error& e : errors) {
    EXPECT_EQ(e.file, "bad.json");
    EXPECT_EQ(e.code, ErrorCode::kBadInput);
  }
  for (std::size_t i = 1; i < errors.size(); ++i) EXPECT_LE(errors[i - 1].line, errors[i].line);
}

TEST(Protocol, SyntaxErrorNamesItsLine) {
  // Broken JSON is one error at the line where the parser stopped.
  auto p =
      parseProtocol("{\n  \"name\": \"x\",\n  \"cues\": [\"stereo\",,]\n}\n", "syntax.json", ".");
  ASSERT_FALSE(p);
  ASSERT_EQ(p.error().size(), 1u);
  EXPECT_EQ(p.error()[0].line, 3);
  EXPECT_NE(p.error()[0].message.find("not valid JSON"), std::string::npos);
}

TEST(Protocol, NumberPastTheDoubleRangeNamesFileAndLine) {
  // 1e400 cannot become a double: one error naming the file, the line and the number.
  auto p = parseProtocol("{\n  \"name\": \"x\",\n  \"trials\": {\"time_limit_s\": 1e400}\n}\n",
                         "huge.json", ".");
  ASSERT_FALSE(p);
  ASSERT_EQ(p.error().size(), 1u);
  EXPECT_EQ(p.error()[0].str(),
            "huge.json:3: not valid JSON: number overflow parsing '1e400' (beyond the range of a "
            "double)");
  EXPECT_EQ(p.error()[0].exitStatus(), 2);
}

TEST(Protocol, MissingProtocolFile) {
  // A protocol path that does not exist says so.
  auto p = loadProtocol("/nonexistent/protocol.json");
  ASSERT_FALSE(p);
  EXPECT_EQ(p.error()[0].str(), "/nonexistent/protocol.json: file does not exist");
}

TEST(Protocol, VoxelFeaturesAreNormalisedToTheUnitCube) {
  // Voxel (i, j, k) of dims n maps to (i + ½)/n: the cell box [−½, n−½] is the unit cube.
  const std::string text = R"({"format": "depthcue-protocol", "version": 1, "name": "v",
    "datasets": [{"id": "d", "source": "phantom:head:10", "dims": [10, 20, 40],
                  "features": [{"id": "f", "voxel": [4.5, -0.5, 39.5]}]}],
    "systems": [{"system": "volume", "dataset": "d"}],
    "cues": ["motion"], "trials": {"per_condition": 1}})";
  auto p = parseProtocol(text, "v.json", ".");
  ASSERT_TRUE(p) << messages(p.error());
  const auto& u = p->datasets[0].features[0].unit;
  EXPECT_DOUBLE_EQ(u[0], 0.5);
  EXPECT_DOUBLE_EQ(u[1], 0.0);
  EXPECT_DOUBLE_EQ(u[2], 1.0);
}

TEST(Protocol, VoxelFeaturesWithoutDimsWaitForTheFile) {
  // Without "dims" a voxel feature is kept, with its line, for the file's dims to place it;
  // until then no session can be planned from it.
  const std::string text = R"({"format": "depthcue-protocol", "version": 1, "name": "v",
    "datasets": [{"id": "d", "source": "phantom:head:10",
                  "features": [
                    {"id": "f", "voxel": [4.5, 1, 2]}]}],
    "systems": [{"system": "volume", "dataset": "d"}],
    "cues": ["motion"], "trials": {"per_condition": 1}})";
  auto p = parseProtocol(text, "v.json", ".");
  ASSERT_TRUE(p) << messages(p.error());
  const FeaturePoint& f = p->datasets[0].features[0];
  EXPECT_FALSE(f.unitKnown);
  ASSERT_TRUE(f.voxel);
  EXPECT_EQ((*f.voxel)[0], 4.5);
  EXPECT_EQ(f.line, 4);
  EXPECT_FALSE(p->datasets[0].dims);
  auto plan = makeSessionPlan(*p, 1);
  ASSERT_FALSE(plan);
  EXPECT_NE(plan.error().message.find("not yet placed"), std::string::npos) << plan.error().str();
}

TEST(Protocol, XrayStereoAngleMayBePlanned) {
  // "auto": the pair's angle is planned for the display's parallax budget; a number is kept;
  // any other string is an error naming the key.
  auto parse = [](const std::string& angle) {
    return parseProtocol(R"({"format": "depthcue-protocol", "version": 1, "name": "x",
      "datasets": [{"id": "d", "source": "phantom:head:10", "features": "phantom"}],
      "systems": [{"system": "xray", "dataset": "d", "settings": {"stereo_angle_deg": )" +
                             angle + R"(}}], "cues": ["stereo"], "trials": {"per_condition": 1}})",
                         "x.json", ".");
  };
  auto planned = parse("\"auto\"");
  ASSERT_TRUE(planned) << messages(planned.error());
  EXPECT_TRUE(planned->systems[0].xray.stereoAngleAuto);
  auto fixed = parse("6.5");
  ASSERT_TRUE(fixed);
  EXPECT_FALSE(fixed->systems[0].xray.stereoAngleAuto);
  EXPECT_DOUBLE_EQ(fixed->systems[0].xray.stereoAngleDeg, 6.5);
  auto bad = parse("\"wide\"");
  ASSERT_FALSE(bad);
  EXPECT_NE(messages(bad.error()).find("stereo_angle_deg must be a number"), std::string::npos)
      << messages(bad.error());
}

TEST(Protocol, XrayAttenuationIsCheckedWhenRead) {
  // "attenuation" defaults to auto, keeps hu/linear with a coefficient, and refuses other words
  // and absurd coefficients with an error naming the key.
  auto parse = [](const std::string& settings) {
    return parseProtocol(R"({"format": "depthcue-protocol", "version": 1, "name": "x",
      "datasets": [{"id": "d", "source": "phantom:head:10", "features": "phantom"}],
      "systems": [{"system": "xray", "dataset": "d", "settings": )" +
                             settings +
                             R"(}], "cues": ["stereo"], "trials": {"per_condition": 1}})",
                         "x.json", ".");
  };
  auto none = parse("{}");
  ASSERT_TRUE(none) << messages(none.error());
  EXPECT_EQ(none->systems[0].xray.attenuation, "auto");
  auto hu = parse(R"({"attenuation": "hu:0.019"})");
  ASSERT_TRUE(hu) << messages(hu.error());
  EXPECT_EQ(hu->systems[0].xray.attenuation, "hu:0.019");
  for (const char* bad : {R"("density")", R"("linear:-1")", R"("hu:1e9")", "3"}) {
    auto r = parse(std::string(R"({"attenuation": )") + bad + "}");
    ASSERT_FALSE(r) << bad;
    EXPECT_NE(messages(r.error()).find("attenuation"), std::string::npos) << messages(r.error());
  }
}

TEST(Protocol, SettingsAreTypedWhenRead) {
  // Every word of the file becomes its enum when the file is read, in the file's spellings; a
  // transfer function that is no tissue preset is kept as a name or path; bad words are
  // reported with their line.
  auto parse = [](const std::string& display, const std::string& volume,
                  const std::string& counterbalancing) {
    return parseProtocol(R"({"format": "depthcue-protocol", "version": 1, "name": "t",
      "datasets": [{"id": "d", "source": "phantom:head:10", "features": "phantom"}],
      "systems": [{"system": "volume", "dataset": "d", "settings": )" +
                             volume + R"(}],
      "cues": ["stereo_motion", "motion"], "trials": {"per_condition": 1},
      "display": )" + display +
                             R"(,
      "counterbalancing": )" +
                             counterbalancing + "}",
                         "t.json", ".");
  };
  auto p = parse(R"({"stereo_output": "side_by_side"})",
                 R"({"compositing": "wap", "stereo_camera": "toe_in",
                     "transfer_function": "soft-tissue"})",
                 R"({"cue_order": "fixed", "system_order": "fixed"})");
  ASSERT_TRUE(p) << messages(p.error());
  EXPECT_EQ(p->display.stereoOutput, StereoOutput::kSideBySide);
  const VolumeSettings& v = p->systems[0].volume;
  EXPECT_EQ(v.compositing, Compositing::kWap);
  EXPECT_EQ(v.stereoCamera, StereoCamera::kToeIn);
  EXPECT_EQ(v.transferFunction.tissue, TissuePreset::kSoftTissue);
  EXPECT_EQ(p->counterbalancing.cueOrder, CueOrder::kFixed);
  EXPECT_EQ(p->counterbalancing.systemOrder, SystemOrder::kFixed);
  EXPECT_EQ(p->cues, (std::vector<Cue>{Cue::kStereoMotion, Cue::kMotion}));

  auto defaults = parse("{}", "{}", "{}");
  ASSERT_TRUE(defaults) << messages(defaults.error());
  EXPECT_EQ(defaults->display.stereoOutput, StereoOutput::kAnaglyph);
  EXPECT_EQ(defaults->systems[0].volume.compositing, Compositing::kDvr);
  EXPECT_EQ(defaults->systems[0].volume.transferFunction.tissue, TissuePreset::kBone);
  EXPECT_EQ(defaults->counterbalancing.cueOrder, CueOrder::kLatinSquare);

  auto named = parse("{}", R"({"transfer_function": "tf/lungs.json"})", "{}");
  ASSERT_TRUE(named) << messages(named.error());
  EXPECT_FALSE(named->systems[0].volume.transferFunction.tissue);
  EXPECT_EQ(named->systems[0].volume.transferFunction.nameOrPath, "tf/lungs.json");

  auto bad = parse(R"({"stereo_output": "anaglyph-dubois"})", R"({"compositing": "additive"})",
                   R"({"cue_order": "random"})");
  ASSERT_FALSE(bad);
  const std::string m = messages(bad.error());
  EXPECT_NE(m.find("t.json:3: systems[0].settings.compositing = \"additive\" is not one of: "
                   "dvr, mip, minip, wap"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("t.json:5: display.stereo_output = \"anaglyph-dubois\" is not one of: "
                   "anaglyph, quad_buffer, side_by_side, interlaced"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("counterbalancing.cue_order = \"random\" is not one of: latin_square, fixed"),
            std::string::npos)
      << m;
}

TEST(Protocol, VolumeTechniqueIsReadAndChecked) {
  // volume.settings.technique: plain by default; region with its ROI parameters; bad names,
  // ranges and l > h reported on their line; parameters stored as JSON for each trial.
  auto parse = [](const std::string& technique) {
    return parseProtocol(R"({"format": "depthcue-protocol", "version": 1, "name": "t",
      "datasets": [{"id": "d", "source": "phantom:head:10", "features": "phantom"}],
      "systems": [{"system": "volume", "dataset": "d", "settings": {"technique": )" +
                             technique + R"(}}],
      "cues": ["stereo"], "trials": {"per_condition": 1}})",
                         "t.json", ".");
  };
  auto plain = parse(R"({"name": "plain"})");
  ASSERT_TRUE(plain) << messages(plain.error());
  EXPECT_EQ(plain->systems[0].volume.technique, TechniqueSetting{});
  EXPECT_EQ(plain->systems[0].volume.technique.paramsJson(), "");
  auto region = parse(R"({"name": "region", "roi": [0.4, 0.5, 0.6], "r0": 0.2, "a0": 0.15,
                          "l": 0.016, "h": 0.5, "context_threshold": 0.01, "partial_storage": 8})");
  ASSERT_TRUE(region) << messages(region.error());
  const TechniqueSetting& t = region->systems[0].volume.technique;
  EXPECT_EQ(t.name, VolumeTechnique::kRegion);
  EXPECT_EQ(t.roi, (std::array<double, 3>{0.4, 0.5, 0.6}));
  EXPECT_DOUBLE_EQ(t.a0, 0.15);
  EXPECT_DOUBLE_EQ(t.l, 0.016);
  EXPECT_EQ(t.partialStorage, 8);
  EXPECT_NE(t.paramsJson().find("\"r0\":0.2"), std::string::npos) << t.paramsJson();
  for (const auto& [bad, says] : std::vector<std::pair<std::string, std::string>>{
           {R"({"name": "blur"})", "is not one of: plain, region, probe, dual, visibility"},
           {R"({"name": "region", "r0": -1})", "r0"},
           {R"({"name": "region", "l": 0.8, "h": 0.2})", "l must not exceed h"},
           {R"({"name": "region", "radius": 3})", "radius"},
           {R"({"r0": 0.3})", "name"}}) {
    auto p = parse(bad);
    ASSERT_FALSE(p) << bad;
    const std::string m = messages(p.error());
    EXPECT_NE(m.find("t.json:"), std::string::npos) << m;
    EXPECT_NE(m.find(says), std::string::npos) << bad << ": " << m;
  }
}

TEST(Protocol, VolumeRendererIsReadAndChecked) {
  // volume.settings.renderer: auto by default, raycast and stack read; an unknown name, or the
  // stack with a focus+context technique it cannot draw, reported on the key's line.
  auto parse = [](const std::string& settings) {
    return parseProtocol(R"({"format": "depthcue-protocol", "version": 1, "name": "t",
      "datasets": [{"id": "d", "source": "phantom:head:10", "features": "phantom"}],
      "systems": [{"system": "volume", "dataset": "d", "settings": )" +
                             settings + R"(}],
      "cues": ["stereo"], "trials": {"per_condition": 1}})",
                         "t.json", ".");
  };
  auto byDefault = parse("{}");
  ASSERT_TRUE(byDefault) << messages(byDefault.error());
  EXPECT_EQ(byDefault->systems[0].volume.renderer, VolumeRendererSetting::kAuto);
  auto stack = parse(R"({"renderer": "stack"})");
  ASSERT_TRUE(stack) << messages(stack.error());
  EXPECT_EQ(stack->systems[0].volume.renderer, VolumeRendererSetting::kStack);
  auto raycast = parse(R"({"renderer": "raycast", "technique": {"name": "region"}})");
  ASSERT_TRUE(raycast) << messages(raycast.error());
  EXPECT_EQ(raycast->systems[0].volume.renderer, VolumeRendererSetting::kRaycast);
  for (const auto& [bad, says] : std::vector<std::pair<std::string, std::string>>{
           {R"({"renderer": "gpu"})", "is not one of: auto, raycast, stack"},
           {R"({"renderer": "stack", "technique": {"name": "probe"}})",
            "renderer \"stack\" draws no focus+context technique (technique \"probe\")"}}) {
    auto p = parse(bad);
    ASSERT_FALSE(p) << bad;
    const std::string m = messages(p.error());
    EXPECT_NE(m.find("t.json:"), std::string::npos) << m;
    EXPECT_NE(m.find(says), std::string::npos) << bad << ": " << m;
  }
}

TEST(Protocol, ProbeTechniqueIsReadAndChecked) {
  // Seed 001's probe: its keys with the paper's defaults, one number or three for the size,
  // out-of-range values reported on their line, the parameters stored as JSON.
  auto parse = [](const std::string& technique) {
    return parseProtocol(R"({"format": "depthcue-protocol", "version": 1, "name": "t",
      "datasets": [{"id": "d", "source": "phantom:head:10", "features": "phantom"}],
      "systems": [{"system": "volume", "dataset": "d", "settings": {"technique": )" +
                             technique + R"(}}],
      "cues": ["stereo"], "trials": {"per_condition": 1}})",
                         "t.json", ".");
  };
  auto defaults = parse(R"({"name": "probe"})");
  ASSERT_TRUE(defaults) << messages(defaults.error());
  EXPECT_EQ(defaults->systems[0].volume.technique.name, VolumeTechnique::kProbe);
  EXPECT_EQ(defaults->systems[0].volume.technique.probe, ProbeSetting{});
  auto probe = parse(R"({"name": "probe", "probe_centre": [0.4, 0.5, 0.6], "probe_size": 0.1,
                         "probe_rotation": [0, 30, 0], "p": 4, "q": 8, "rho": 0.4,
                         "beta": -3})");
  ASSERT_TRUE(probe) << messages(probe.error());
  const TechniqueSetting& t = probe->systems[0].volume.technique;
  EXPECT_EQ(t.probe.centre, (std::array<double, 3>{0.4, 0.5, 0.6}));
  EXPECT_EQ(t.probe.size, (std::array<double, 3>{0.1, 0.1, 0.1}));
  EXPECT_EQ(t.probe.rotationDeg, (std::array<double, 3>{0, 30, 0}));
  EXPECT_DOUBLE_EQ(t.probe.q, 8.0);
  EXPECT_DOUBLE_EQ(t.probe.beta, -3.0);
  const auto j = nlohmann::json::parse(t.paramsJson());
  EXPECT_DOUBLE_EQ(j.at("rho").get<double>(), 0.4);
  EXPECT_DOUBLE_EQ(j.at("p").get<double>(), 4.0);
  EXPECT_EQ(j.at("probe_size").size(), 3u);
  EXPECT_FALSE(j.contains("r0"));
  auto sized = parse(R"({"name": "probe", "probe_size": [0.1, 0.2, 0.3]})");
  ASSERT_TRUE(sized) << messages(sized.error());
  EXPECT_EQ(sized->systems[0].volume.technique.probe.size, (std::array<double, 3>{0.1, 0.2, 0.3}));
  for (const auto& [bad, says] : std::vector<std::pair<std::string, std::string>>{
           {R"({"name": "probe", "p": 0.5})", "p"},
           {R"({"name": "probe", "rho": 1.5})", "rho"},
           {R"({"name": "probe", "beta": -1000})", "beta"},
           {R"({"name": "probe", "probe_size": 0})", "probe_size"},
           {R"({"name": "probe", "probe_centre": [0.5, 0.5]})", "probe_centre"}}) {
    auto p = parse(bad);
    ASSERT_FALSE(p) << bad;
    const std::string m = messages(p.error());
    EXPECT_NE(m.find("t.json:"), std::string::npos) << m;
    EXPECT_NE(m.find(says), std::string::npos) << bad << ": " << m;
  }
}

TEST(Protocol, FeaturesCarryNamesAndInstructionsAndTheTargetCue) {
  // A feature's name and instruction are read (the name defaults to the id); target_cue is
  // "reference" unless the protocol chooses "highlight" or "text"; anything else is an error on
  // its line.
  const std::string text = R"({"format": "depthcue-protocol", "version": 1, "name": "n",
    "datasets": [{"id": "ct", "source": "phantom:head:10", "features": [
      {"id": "nasal", "name": "nasal bone", "instruction": "the tip of the nasal bone",
       "unit": [0.5, 0.2, 0.5]},
      {"id": "sella", "unit": [0.5, 0.5, 0.5]}]}],
    "systems": [{"system": "volume", "dataset": "ct"}],
    "cues": ["stereo"], "trials": {"per_condition": 1}})";
  auto p = parseProtocol(text, "n.json", ".");
  ASSERT_TRUE(p) << messages(p.error());
  EXPECT_EQ(p->trials.targetCue, TargetCue::kReference);
  const auto& f = p->datasets[0].features;
  EXPECT_EQ(f[0].name, "nasal bone");
  EXPECT_EQ(f[0].instruction, "the tip of the nasal bone");
  EXPECT_EQ(f[1].name, "sella");
  EXPECT_EQ(f[1].instruction, "");
  std::string glow = text;
  glow.replace(glow.find(R"("per_condition": 1})"), 19,
               "\"per_condition\": 1,\n \"target_cue\": \"glow\"}");
  auto bad = parseProtocol(glow, "n.json", ".");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error()[0].str(),
            "n.json:8: trials.target_cue = \"glow\" is not one of: reference, highlight, text");
}

TEST(Protocol, HighlightNeedsFeaturesWithAnExtent) {
  // target_cue "highlight" is accepted for the phantom's beads and refused, on the features'
  // line, for a data set that lists bare points.
  auto parse = [](const std::string& features) {
    return parseProtocol(R"({"format": "depthcue-protocol", "version": 1, "name": "h",
      "datasets": [{"id": "d", "source": "phantom:head:10",
        "features": )" + features +
                             R"(}],
      "systems": [{"system": "xray", "dataset": "d"}], "cues": ["stereo"],
      "trials": {"per_condition": 1, "target_cue": "highlight"}})",
                         "h.json", ".");
  };
  auto beads = parse("\"phantom\"");
  ASSERT_TRUE(beads) << messages(beads.error());
  EXPECT_EQ(beads->trials.targetCue, TargetCue::kHighlight);
  auto points = parse(R"([{"id": "a", "unit": [0.5, 0.5, 0.5]}])");
  ASSERT_FALSE(points);
  EXPECT_EQ(points.error()[0].file, "h.json");
  EXPECT_EQ(points.error()[0].line, 3);
  EXPECT_NE(points.error()[0].message.find("target_cue \"highlight\" needs features"),
            std::string::npos)
      << messages(points.error());
}

TEST(Protocol, DigestChangesWithTheText) {
  // Any edit to the protocol changes its digest (a resumed session checks it).
  EXPECT_NE(textDigest("{\"a\": 1}"), textDigest("{\"a\": 2}"));
  EXPECT_EQ(textDigest(""), "cbf29ce484222325");  // FNV-1a 64 offset basis
}

TEST(JsonLines, PointersMapToLines) {
  // Keys, array elements and nested values get their own lines; absent keys their parent's.
  auto j = parseJsonWithLines("{\n \"a\": [\n  1,\n  {\"b\": true}\n ],\n \"c~/d\": null\n}", "f");
  ASSERT_TRUE(j);
  EXPECT_EQ(j->lines.lineOf("/a"), 2);
  EXPECT_EQ(j->lines.lineOf("/a/0"), 3);
  EXPECT_EQ(j->lines.lineOf("/a/1"), 4);
  EXPECT_EQ(j->lines.lineOf("/a/1/b"), 4);
  EXPECT_EQ(j->lines.lineOf("/a/1/missing"), 4);
  EXPECT_EQ(j->lines.lineOf(childPointer("", "c~/d")), 6);
  EXPECT_EQ(j->lines.lineOf(""), 1);
}

TEST(Protocol, NestingDepthIsCapped) {
  // 20 000 nested arrays (a 40 kB file) are refused at once, on the line where the nesting
  // passes the cap, before any parsing; 64 levels still parse (and fail for what they say).
  std::string deep = "{\"format\":\n";
  deep += std::string(20000, '[') + std::string(20000, ']') + "}";
  auto bad = parseProtocol(deep, "deep.json", ".");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error()[0].str(), "deep.json:2: arrays and objects nested deeper than 64 levels");
  std::string ok = "{\"format\": " + std::string(63, '[') + std::string(63, ']') + "}";
  auto shallow = parseProtocol(ok, "ok.json", ".");
  ASSERT_FALSE(shallow);
  EXPECT_EQ(messages(shallow.error()).find("nested deeper"), std::string::npos)
      << messages(shallow.error());
}

}  // namespace
}  // namespace dc::study
