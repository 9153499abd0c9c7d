#include "volume/base/progress.h"

#include <algorithm>
#include <string>

#include <gtest/gtest.h>

namespace dc {
namespace {

std::string written(std::FILE* f) {
  std::rewind(f);
  std::string s;
  for (int c; (c = std::fgetc(f)) != EOF;) s += static_cast<char>(c);
  return s;
}

TEST(Progress, NotATerminalGetsOneLinePerStepWithElapsedAndEstimate) {
  // Off a terminal each step is its own line naming the task, the count, the step, the elapsed time
  // and, before the end, the time left.
  std::FILE* f = std::tmpfile();
  {
    Progress p("bench x", 3, true, f, false);
    p.step("first");
    p.step("second");
    p.step("third");
  }
  const std::string s = written(f);
  std::fclose(f);
  EXPECT_EQ(s.find('\r'), std::string::npos);
  EXPECT_NE(s.find("bench x: 1/3 first ("), std::string::npos) << s;
  EXPECT_NE(s.find("left)\nbench x: 2/3 second"), std::string::npos) << s;
  EXPECT_NE(s.find("bench x: 3/3 third ("), std::string::npos) << s;
  EXPECT_EQ(s.find("left", s.find("3/3")), std::string::npos) << "no estimate after the last step";
  EXPECT_EQ(std::count(s.begin(), s.end(), '\n'), 3);
}

TEST(Progress, TerminalRewritesOneLineInPlace) {
  // On a terminal the steps rewrite one line with \r, ended by a newline when the work is done.
  std::FILE* f = std::tmpfile();
  {
    Progress p("drr", 0, true, f, true);
    p.step("frame");
    p.step("frame");
  }
  const std::string s = written(f);
  std::fclose(f);
  EXPECT_EQ(std::count(s.begin(), s.end(), '\r'), 2) << s;
  EXPECT_EQ(std::count(s.begin(), s.end(), '\n'), 1) << s;
  EXPECT_EQ(s.find("left"), std::string::npos) << "no estimate without a total";
  EXPECT_NE(s.find("drr: 2 frame"), std::string::npos) << s;
}

TEST(Progress, DisabledWritesNothingButCounts) {
  // With --quiet nothing is written, and the steps are still counted.
  std::FILE* f = std::tmpfile();
  Progress p("x", 2, false, f, true);
  p.step("a");
  p.finish();
  EXPECT_EQ(p.done(), 1);
  EXPECT_EQ(written(f), "");
  std::fclose(f);
}

TEST(Progress, ShowAfterKeepsQuickWorkSilent) {
  // Steps before the delay are counted but not written; once it has passed each step is, with
  // its true count.
  std::FILE* f = std::tmpfile();
  {
    Progress p("read a.nii", 3, true, f, false);
    p.showAfter(3600);
    p.step("MiB");
    p.showAfter(0);
    p.step("MiB");
  }
  const std::string s = written(f);
  std::fclose(f);
  EXPECT_EQ(s.find("1/3"), std::string::npos) << s;
  EXPECT_NE(s.find("read a.nii: 2/3 MiB ("), std::string::npos) << s;
  EXPECT_EQ(std::count(s.begin(), s.end(), '\n'), 1) << s;
}

TEST(Progress, LoadProgressIsOneProcessWideSwitch) {
  // The readers' switch is on by default; --quiet turns it off and it can be turned back on.
  EXPECT_TRUE(loadProgress());
  setLoadProgress(false);
  EXPECT_FALSE(loadProgress());
  setLoadProgress(true);
  EXPECT_TRUE(loadProgress());
}

TEST(Progress, DurationsReadNaturally) {
  // Durations print as seconds, minutes or hours, and a non-finite one as "?".
  EXPECT_EQ(Progress::duration(0.84), "0.8 s");
  EXPECT_EQ(Progress::duration(42.2), "42 s");
  EXPECT_EQ(Progress::duration(200), "3 min 20 s");
  EXPECT_EQ(Progress::duration(3900), "1 h 05 min");
  EXPECT_EQ(Progress::duration(-1), "?");
}

}  // namespace
}  // namespace dc
