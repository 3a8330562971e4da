// puppetry: drive any creature with any other creature's motion, and check it could really happen.
#include <cstdio>
#include <exception>

#include "commands.h"
#include "motion/error.h"

int main(int argc, char** argv) {
  using namespace puppetry::app;
  CLI::App app{"Puppetry: retarget motion between any skeletons and validate it physically."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "puppetry 0.1.0");
  const Runner info = add_info_command(app);
  const Runner convert = add_convert_command(app);
  const Runner creature = add_creature_command(app);
  const Runner gait = add_gait_command(app);
  const Runner pairs = add_pairs_command(app);
  const Runner strip = add_strip_command(app);
  const Runner model = add_model_command(app);
  const Runner validate = add_validate_command(app);
  add_autoencoder_forwarders(app);
  // The autoencoder commands live in puppetry-ae beside this binary (libtorch loads slowly).
  if (argc > 1 && is_autoencoder_command(argv[1])) return run_autoencoder_binary(argc, argv);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }
  try {
    if (app.got_subcommand("info")) return info();
    if (app.got_subcommand("convert")) return convert();
    if (app.got_subcommand("creature")) return creature();
    if (app.got_subcommand("gait")) return gait();
    if (app.got_subcommand("pairs")) return pairs();
    if (app.got_subcommand("strip")) return strip();
    if (app.got_subcommand("model")) return model();
    if (app.got_subcommand("validate")) return validate();
  } catch (const puppetry::motion::Error& e) {
    std::fprintf(stderr, "puppetry: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "puppetry: %s\n", e.what());
    return kExitFailure;
  }
  return kExitBadInput;
}
