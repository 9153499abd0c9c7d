#include "study/run/commands.h"

#include <array>
#include <cstdio>

namespace dc::study::cli {

int report(const Error& error) {
  std::fprintf(stderr, "depthcue: %s\n", error.str().c_str());
  return error.exitStatus();
}

void registerCommands(Registry& r) {
  // A new family goes here; the order is the order of `depthcue --help`.
  constexpr std::array kFamilies{registerBenches, registerInfo, registerDemo,  registerRender,
                                 registerView,    registerXray, registerStudy, registerStats};
  for (auto add : kFamilies) add(r);
}

}  // namespace dc::study::cli
