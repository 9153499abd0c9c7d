// The protocols built into the executable, so that `depthcue demo` runs anywhere: the
// replication (protocols/replication.json) and the short demo (protocols/demo.json), each the
// shipped file verbatim (generated at configure time).
#pragma once

#include <string_view>

namespace dc::study {

[[nodiscard]] std::string_view builtinReplicationProtocol();
[[nodiscard]] std::string_view builtinDemoProtocol();

}  // namespace dc::study
