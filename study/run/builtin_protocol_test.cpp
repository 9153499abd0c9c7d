// The protocols built into the executable are the shipped files, byte for byte, and validate.
#include "study/run/builtin_protocol.h"

#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "study/data/protocol.h"

namespace dc::study {
namespace {

std::string shipped(const std::string& name) {
  std::ifstream f(std::string(DEPTHCUE_SOURCE_DIR) + "/protocols/" + name, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

TEST(BuiltinProtocol, EqualsTheShippedFile) {
  EXPECT_EQ(std::string(builtinReplicationProtocol()), shipped("replication.json"));
  auto p = parseProtocol(builtinReplicationProtocol(), "builtin", ".");
  ASSERT_TRUE(p);
  EXPECT_EQ(p->systems.size(), 2u);
  EXPECT_EQ(p->cues.size(), 3u);
}

TEST(BuiltinProtocol, DemoEqualsTheShippedFile) {
  EXPECT_EQ(std::string(builtinDemoProtocol()), shipped("demo.json"));
  auto p = parseProtocol(builtinDemoProtocol(), "builtin demo", ".");
  ASSERT_TRUE(p);
  EXPECT_EQ(p->name, "demo");
  EXPECT_EQ(p->trials.perCondition, 2);
}

}  // namespace
}  // namespace dc::study
