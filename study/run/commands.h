// Each module's subcommands register themselves on the depthcue command line here.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

#include "volume/base/result.h"

namespace dc::study::cli {

// The action a parsed subcommand runs; it returns the process exit status.
using Action = std::function<int()>;

struct Registry {
  CLI::App& app;    // top level: depthcue
  CLI::App& bench;  // depthcue bench: each benchmark is a subcommand of it
  Action& selected;
};

// Prints "depthcue: <file:line: message>" on stderr and returns the error's exit status.
int report(const Error& error);

void registerInfo(Registry& r);         // depthcue info
void registerDemo(Registry& r);         // depthcue demo
void registerRender(Registry& r);       // depthcue render, bench render
void registerBenchRender(Registry& r);  // depthcue bench render (texture stack vs ray caster)
void registerView(Registry& r);         // depthcue view
void registerXray(Registry& r);         // depthcue xray ..., bench drr
void registerStudy(Registry& r);        // depthcue study run|export
void registerStats(Registry& r);        // depthcue stats anova|pearson, bench stats

}  // namespace dc::study::cli
