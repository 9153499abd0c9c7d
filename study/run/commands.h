// Each module's subcommands register themselves on the depthcue command line here.
#pragma once

#include <string>

#include <functional>

#include <CLI/CLI.hpp>

#include "volume/base/result.h"

namespace dc::study::cli {

// The action a parsed subcommand runs; it returns the process exit status.
using Action = std::function<int()>;

struct Registry {
  CLI::App& app;  // top level: depthcue
  Action& selected;
};

// Prints "depthcue: <file:line: message>" on stderr and returns the error's exit status.
int report(const Error& error);
// A line for stderr that is printed only when the command succeeds (main prints them after a
// zero status, in order): notes on the data (units, assumed orientation) must not turn a
// failing command's one error line into two.
void noteOnSuccess(std::string line);
void printSuccessNotes();

// One function per subcommand family, each adding its subcommand (and theirs) to r.app.
void registerBenches(Registry& r);  // depthcue bench raycast|render|stereo|xray-view|drr|stats
void registerInfo(Registry& r);     // depthcue info
void registerDemo(Registry& r);     // depthcue demo
void registerRender(Registry& r);   // depthcue render
void registerView(Registry& r);     // depthcue view
void registerXray(Registry& r);     // depthcue xray project|triangulate|plan|prepare|drr
void registerStudy(Registry& r);    // depthcue study run|export
void registerStats(Registry& r);    // depthcue stats anova|pearson

// Every family above, in the order of `depthcue --help` (commands.cpp).
void registerCommands(Registry& r);

}  // namespace dc::study::cli
