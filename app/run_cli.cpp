#include <cstdio>
#include <exception>

#include "commands.h"
#include "motion/error.h"

namespace puppetry::app {

int run_cli(CLI::App& app, int argc, char** argv, const std::vector<std::pair<std::string, Runner>>& runners) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }
  try {
    for (const auto& [name, run] : runners)
      if (app.got_subcommand(name)) return run();
  } catch (const motion::Error& e) {
    std::fprintf(stderr, "puppetry: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "puppetry: %s\n", e.what());
    return kExitFailure;
  }
  return kExitBadInput;
}

}  // namespace puppetry::app
