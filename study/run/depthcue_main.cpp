// depthcue: one executable, one subcommand per job. Exit 0 ok, 2 bad usage or input, 1 other.
#include <cstdio>
#include <exception>

#include "study/run/commands.h"

int main(int argc, char** argv) {
  CLI::App app{"DepthCue: depth-perception studies on stereo X-ray and volume rendering"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "depthcue 0.1.0");
  dc::study::cli::Action selected;
  dc::study::cli::Registry registry{app, selected};
  dc::study::cli::registerCommands(registry);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "depthcue: %s (try --help)\n", e.what());
    return 2;
  }
  if (!selected) {
    std::fprintf(stderr, "depthcue: no command given (try --help)\n");
    return 2;
  }
  try {
    const int status = selected();
    if (status == 0) dc::study::cli::printSuccessNotes();
    return status;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "depthcue: internal error: %s\n", e.what());
    return 1;
  }
}
