#include "study/run/commands.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <string>
#include <vector>

namespace dc::study::cli {

int report(const Error& error) {
  std::fprintf(stderr, "depthcue: %s\n", error.str().c_str());
  return error.exitStatus();
}

namespace {
std::vector<std::string>& successNotes() {
  static std::vector<std::string> notes;
  return notes;
}
}  // namespace

void noteOnSuccess(std::string line) {
  auto& notes = successNotes();
  if (std::find(notes.begin(), notes.end(), line) == notes.end()) notes.push_back(std::move(line));
}

void printSuccessNotes() {
  for (const std::string& n : successNotes()) std::fprintf(stderr, "%s\n", n.c_str());
  successNotes().clear();
}

void registerCommands(Registry& r) {
  // A new family goes here; the order is the order of `depthcue --help`.
  constexpr std::array kFamilies{registerBenches, registerInfo, registerDemo,  registerRender,
                                 registerView,    registerXray, registerStudy, registerStats};
  for (auto add : kFamilies) add(r);
}

}  // namespace dc::study::cli
