// puppetry-ae: the autoencoder commands (train-ae, reconstruct, eval-ae). A binary of their own
// because libtorch takes about a second to load: `puppetry` runs this one only for them.
#include <cstdio>
#include <exception>

#include "commands.h"
#include "motion/error.h"

int main(int argc, char** argv) {
  using namespace puppetry::app;
  CLI::App app{"Puppetry's skeleton-aware autoencoders (run as `puppetry train-ae|reconstruct|eval-ae`)."};
  app.name("puppetry");
  app.require_subcommand(1);
  const Runner train_ae = add_train_ae_command(app);
  const Runner reconstruct = add_reconstruct_command(app);
  const Runner eval_ae = add_eval_ae_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }
  try {
    if (app.got_subcommand("train-ae")) return train_ae();
    if (app.got_subcommand("reconstruct")) return reconstruct();
    if (app.got_subcommand("eval-ae")) return eval_ae();
  } catch (const puppetry::motion::Error& e) {
    std::fprintf(stderr, "puppetry: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "puppetry: %s\n", e.what());
    return kExitFailure;
  }
  return kExitBadInput;
}
