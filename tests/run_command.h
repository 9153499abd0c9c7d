// Runs a shell command for integration tests, capturing stdout, stderr and the exit status.
#pragma once

#include <string>

namespace dc {

struct CommandResult {
  int status = -1;  // exit status, or 128 + signal
  std::string out;
  std::string err;
};

CommandResult runCommand(const std::string& command);

}  // namespace dc
