// The replication protocol built into the executable, so that `depthcue demo` runs anywhere.
// It is protocols/replication.json verbatim (a test keeps the two equal).
#pragma once

#include <string_view>

namespace dc {

[[nodiscard]] std::string_view builtinReplicationProtocol();

}  // namespace dc
