#include "tests/run_command.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace dc {

CommandResult runCommand(const std::string& command) {
  char errTemplate[] = "/tmp/depthcue_err_XXXXXX";
  const int fd = mkstemp(errTemplate);
  if (fd >= 0) close(fd);
  CommandResult r;
  const std::string full = command + " 2>" + errTemplate;
  FILE* p = popen(full.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  std::ifstream e(errTemplate);
  std::stringstream ss;
  ss << e.rdbuf();
  r.err = ss.str();
  std::remove(errTemplate);
  return r;
}

}  // namespace dc
