#include "study/data/markups.h"

#include <gtest/gtest.h>

namespace dc::study {
namespace {

TEST(Markups, LpsPointsComeBackInRas) {
  // A .mrk.json in LPS gives its points in RAS (x and y negated), with label and description.
  const auto p = parseMarkups(R"({"markups": [{"type": "Fiducial", "coordinateSystem": "LPS",
      "coordinateUnits": "mm", "controlPoints": [
        {"label": "nasion", "description": "bridge of the nose", "position": [10, -20, 30]}]}]})",
                              "a.mrk.json");
  ASSERT_TRUE(p) << p.error().str();
  ASSERT_EQ(p->size(), 1u);
  EXPECT_EQ((*p)[0].label, "nasion");
  EXPECT_EQ((*p)[0].description, "bridge of the nose");
  EXPECT_EQ((*p)[0].rasMm, (std::array<double, 3>{-10, 20, 30}));
}

TEST(Markups, FcsvReadsItsHeaderAndColumns) {
  // A legacy .fcsv takes its frame from "# CoordinateSystem" (names or the old codes 0/1) and its
  // columns from "# columns", quoted fields included.
  const std::string rows =
      "# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID\n"
      "n0,1.5,-2,3,0,0,0,1,1,1,0,\"a, b\",\"said \"\"here\"\"\",\n";
  const auto ras = parseMarkups("# CoordinateSystem = RAS\n" + rows, "f.fcsv");
  ASSERT_TRUE(ras) << ras.error().str();
  EXPECT_EQ((*ras)[0].label, "a, b");
  EXPECT_EQ((*ras)[0].description, "said \"here\"");
  EXPECT_EQ((*ras)[0].rasMm, (std::array<double, 3>{1.5, -2, 3}));
  EXPECT_EQ((*ras)[0].line, 3);
  const auto lps = parseMarkups("# CoordinateSystem = 1\n" + rows, "f.fcsv");
  ASSERT_TRUE(lps) << lps.error().str();
  EXPECT_EQ((*lps)[0].rasMm, (std::array<double, 3>{-1.5, 2, 3}));
}

TEST(Markups, BadFilesAreRefusedNamingFileAndPoint) {
  // A markups file without a frame, in IJK, with repeated or missing labels, bad numbers or no
  // points is refused naming the file (and the point).
  struct Case {
    std::string file, text, says;
  };
  const std::vector<Case> cases = {
      {"a.fcsv", "x,1,2,3,0,0,0,1,1,1,0,p,,\n", "CoordinateSystem"},
      {"a.fcsv", "# CoordinateSystem = IJK\nx,1,2,3,0,0,0,1,1,1,0,p,,\n", "IJK"},
      {"a.fcsv", "# CoordinateSystem = RAS\nx,1,zz,3,0,0,0,1,1,1,0,p,,\n", "\"p\": y"},
      {"a.fcsv", "# CoordinateSystem = RAS\nx,1,2,3,0,0,0,1,1,1,0,p,,\ny,1,2,3,0,0,0,1,1,1,0,p,,\n",
       "\"p\" is used twice"},
      {"a.fcsv", "# CoordinateSystem = RAS\nx,1,2,1e9,0,0,0,1,1,1,0,far,,\n", "\"far\""},
      {"a.fcsv", "# CoordinateSystem = RAS\n", "no points"},
      {"a.mrk.json", R"({"markups": [{"controlPoints": []}]})", "coordinateSystem"},
      {"a.mrk.json", R"({"markups": [{"coordinateSystem": "LPS", "controlPoints": [
           {"label": "q", "position": [1, 2]}]}]})",
       "\"q\""},
      {"a.mrk.json", R"({"markups": [{"coordinateSystem": "LPS", "controlPoints": [
           {"label": "u", "position": [0, 0, 0], "positionStatus": "undefined"}]}]})",
       "\"u\""},
      {"a.mrk.json", R"({"markups": [{"coordinateSystem": "RAS", "coordinateUnits": "um",
           "controlPoints": [{"label": "v", "position": [0, 0, 0]}]}]})",
       "um"},
      {"a.mrk.json", "{\"markups\": 3}", "markups"},
      {"a.txt", "", ".mrk.json or .fcsv"},
  };
  for (const Case& c : cases) {
    const auto p = parseMarkups(c.text, c.file);
    ASSERT_FALSE(p) << c.text;
    EXPECT_EQ(p.error().file, c.file) << c.text;
    EXPECT_NE(p.error().message.find(c.says), std::string::npos) << p.error().message;
  }
}

}  // namespace
}  // namespace dc::study
