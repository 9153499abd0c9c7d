// The study database's schema as an explicit list of migrations, applied in order.
#pragma once

#include <span>

namespace dc::study {

struct Migration {
  int toVersion;    // schema_version after this step
  const char* sql;  // run inside one transaction
};

// Migration i takes the schema from version i to i + 1 (version 0: an empty file).
[[nodiscard]] std::span<const Migration> studyMigrations();

}  // namespace dc::study
