// Targets from 3D Slicer: a protocol data set whose features come from a markups file written
// for a real volume (CT_AVM, a NIfTI with an sform) lands each point on the voxel it was
// written for, from the LPS .mrk.json and the RAS .fcsv alike; a point outside the volume is
// refused naming the markups file and the point.
#include <unistd.h>
#include <filesystem>

#include <fstream>
#include <map>

#include <gtest/gtest.h>

#include "study/data/protocol.h"
#include "study/run/protocol_resources.h"
#include "study/run/volume_source.h"

namespace dc {
namespace {

namespace fs = std::filesystem;
const fs::path kVolume = fs::path(DEPTHCUE_SHARED_DIR) / "data" / "volumes" / "CT_AVM.nii.gz";
const fs::path kMarkups = fs::path(DEPTHCUE_SOURCE_DIR) / "tests" / "data" / "markups";

std::string protocolWith(const std::string& markups) {
  return R"({"format": "depthcue-protocol", "version": 1, "name": "markups",
    "datasets": [{"id": "avm", "source": ")" +
         kVolume.string() + R"(", "markups": ")" + markups + R"("}],
    "systems": [{"system": "volume", "dataset": "avm"}], "cues": ["stereo"],
    "trials": {"per_condition": 1, "target_cue": "text"}})";
}

TEST(Markups, PointsLandOnTheVoxelsTheyWereWrittenFor) {
  // Both markups files of CT_AVM map through the volume's world transform to unit coordinates that
  // go back to the voxels named in their descriptions.
  if (!fs::exists(kVolume)) GTEST_SKIP() << "no shared data at " << kVolume;
  auto vol = study::cli::openSource(kVolume.string(), std::nullopt, "", "orientation");
  ASSERT_TRUE(vol) << vol.error().str();
  const std::map<std::string, glm::dvec3> written = {{"centre", {128, 121, 77}},
                                                     {"anterior-left-low", {40.5, 200, 12}}};
  for (const char* file : {"ct_avm_targets.mrk.json", "ct_avm_targets.fcsv"}) {
    auto p = study::parseProtocol(protocolWith(file), "p.json", kMarkups.string());
    ASSERT_TRUE(p) << p.error()[0].str();
    auto errors = study::checkProtocolResources(*p);
    ASSERT_TRUE(errors.empty()) << errors[0].str();
    const auto& features = p->datasets[0].features;
    ASSERT_EQ(features.size(), 2u) << file;
    for (const auto& f : features) {
      ASSERT_TRUE(written.contains(f.id)) << f.id;
      EXPECT_TRUE(f.unitKnown);
      EXPECT_NE(f.instruction.find("voxel ("), std::string::npos) << "the description is shown";
      const glm::dvec3 voxel = vol->voxelFromUnit({f.unit[0], f.unit[1], f.unit[2]});
      for (int a = 0; a < 3; ++a)
        EXPECT_NEAR(voxel[a], written.at(f.id)[a], 1e-4) << file << " " << f.id << " axis " << a;
    }
  }
}

TEST(Markups, PointOutsideTheVolumeIsRefusedNamingFileAndLabel) {
  // A markups point beyond the volume's cells is an error naming the markups file and the point's
  // label.
  if (!fs::exists(kVolume)) GTEST_SKIP() << "no shared data at " << kVolume;
  const fs::path dir = fs::temp_directory_path() / ("depthcue_markups_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "far.fcsv";
  std::ofstream(file) << "# CoordinateSystem = LPS\n"
                         "a,0,0,0,0,0,0,1,1,1,0,inside,,\n"
                         "b,0,0,400,0,0,0,1,1,1,0,above-the-head,,\n";
  auto p = study::parseProtocol(protocolWith(file.string()), "p.json", dir.string());
  ASSERT_TRUE(p) << p.error()[0].str();
  auto errors = study::checkProtocolResources(*p);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].file, file.string());
  EXPECT_EQ(errors[0].line, 3);
  EXPECT_NE(errors[0].message.find("\"above-the-head\""), std::string::npos) << errors[0].message;
  EXPECT_NE(errors[0].message.find("outside data set \"avm\""), std::string::npos);
  fs::remove_all(dir);
}

TEST(Markups, ProtocolRefusesBothFeaturesAndMarkupsOrABadFile) {
  // A data set gives features or markups, not both; an unreadable markups file is an error of the
  // protocol naming it.
  const std::string both = R"({"format": "depthcue-protocol", "version": 1, "name": "m",
    "datasets": [{"id": "h", "source": "phantom:head:32", "features": "phantom",
                  "markups": "ct_avm_targets.fcsv"}],
    "systems": [{"system": "volume", "dataset": "h"}], "cues": ["stereo"],
    "trials": {"per_condition": 1}})";
  auto p = study::parseProtocol(both, "p.json", kMarkups.string());
  ASSERT_FALSE(p);
  EXPECT_NE(p.error()[0].message.find("not both"), std::string::npos) << p.error()[0].message;
  auto missing =
      study::parseProtocol(protocolWith("nothing.mrk.json"), "p.json", kMarkups.string());
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error()[0].message.find("nothing.mrk.json"), std::string::npos);
  EXPECT_EQ(missing.error()[0].file, "p.json");
}

}  // namespace
}  // namespace dc
