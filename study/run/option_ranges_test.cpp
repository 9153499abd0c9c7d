// Every numeric option of every depthcue command has a checked range: --help shows it beside
// the option, and an absurd value (far beyond any sensible size, step, count or strength, or
// negative) is refused as a usage error before the command runs.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "study/run/commands.h"

namespace dc::study::cli {
namespace {

struct NumericOption {
  std::string command;  // "render", "bench stats"
  std::string name;     // "--step"
  std::string type;     // as --help shows it: "FLOAT:in (0, 100]"
  int items = 1;        // values the option takes at once (--roi X,Y,Z: 3)
};

bool isNumeric(const std::string& type) {
  return type.starts_with("FLOAT") || type.starts_with("INT") || type.starts_with("UINT") ||
         type.starts_with("NUMBER");
}

void collect(CLI::App* app, const std::string& command, std::vector<NumericOption>& out) {
  for (const CLI::Option* o : app->get_options()) {
    if (o->get_items_expected_max() == 0) continue;  // a flag
    const std::string type = o->get_type_name();
    if (!isNumeric(type)) continue;
    out.push_back({command, o->get_name(), type, std::max(1, o->get_items_expected_min())});
  }
  for (CLI::App* sub : app->get_subcommands({}))
    collect(sub, command.empty() ? sub->get_name() : command + " " + sub->get_name(), out);
}

// The whole depthcue command line, as main builds it (the callbacks' `selected` outlives it).
struct CommandLine {
  CLI::App app{"depthcue"};
  Action selected;
  std::vector<NumericOption> options;
  CommandLine() {
    Registry r{app, selected};
    registerCommands(r);
    collect(&app, "", options);
  }
};

// The option's value repeated for each item it takes ("1e300,1e300,1e300").
std::string repeated(const std::string& v, int n) {
  std::string s = v;
  for (int i = 1; i < n; ++i) s += "," + v;
  return s;
}

TEST(OptionRanges, EveryNumericOptionShowsItsRange) {
  // Each numeric option of every command carries a range validator (shown by --help as "in [lo,
  // hi]").
  const CommandLine cli;
  EXPECT_GT(cli.options.size(), 40u);
  for (const auto& o : cli.options) {
    EXPECT_NE(o.type.find("in "), std::string::npos)
        << "depthcue " << o.command << " " << o.name << " (" << o.type << ") has no checked range";
  }
}

TEST(OptionRanges, AbsurdValuesAreRefused) {
  // A huge, a hugely negative and a not-a-number value of each numeric option is a validation error
  // naming the option.
  for (const char* absurd : {"1e300", "-1e300", "nan", "99999999999999999"}) {
    CommandLine cli;
    for (const auto& o : cli.options) {
      // 10^17 is absurd for a count or a size; a seed may be any 64-bit number, and a real
      // option's range may be wider (data values up to 1e30).
      const bool integer = o.type.starts_with("INT") || o.type.starts_with("UINT");
      if (std::string(absurd) == "99999999999999999" && (!integer || o.name == "--seed")) continue;
      cli.app.clear();
      const std::string line = o.command + " " + o.name + " " + repeated(absurd, o.items);
      try {
        cli.app.parse(line, false);
        ADD_FAILURE() << "depthcue " << line << " was accepted";
      } catch (const CLI::ParseError& e) {
        EXPECT_EQ(e.get_name(), "ValidationError") << "depthcue " << line << ": " << e.what();
        EXPECT_NE(std::string(e.what()).find(o.name), std::string::npos)
            << "depthcue " << line << ": " << e.what();
      }
    }
  }
}

}  // namespace
}  // namespace dc::study::cli
