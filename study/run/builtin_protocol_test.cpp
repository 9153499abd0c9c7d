// The protocol built into the executable is protocols/replication.json, byte for byte, and
// it validates.
#include "study/run/builtin_protocol.h"

#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "study/data/protocol.h"

namespace dc {
namespace {

TEST(BuiltinProtocol, EqualsTheShippedFile) {
  // A change to protocols/replication.json must be copied into builtin_protocol.cpp.
  std::ifstream f(std::string(DEPTHCUE_SOURCE_DIR) + "/protocols/replication.json",
                  std::ios::binary);
  ASSERT_TRUE(f);
  std::stringstream ss;
  ss << f.rdbuf();
  EXPECT_EQ(std::string(builtinReplicationProtocol()), ss.str());
  auto p = parseProtocol(builtinReplicationProtocol(), "builtin", ".");
  ASSERT_TRUE(p);
  EXPECT_EQ(p->systems.size(), 2u);
  EXPECT_EQ(p->cues.size(), 3u);
}

}  // namespace
}  // namespace dc
