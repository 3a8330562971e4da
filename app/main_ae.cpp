// puppetry-ae: the autoencoder commands (train-ae, reconstruct, eval-ae). A binary of their own
// because libtorch takes about a second to load: `puppetry` runs this one only for them.
#include "commands.h"

int main(int argc, char** argv) {
  using namespace puppetry::app;
  CLI::App app{"Puppetry's skeleton-aware autoencoders (run as `puppetry train-ae|reconstruct|eval-ae`)."};
  app.name("puppetry");
  app.require_subcommand(1);
  return run_cli(app, argc, argv,
                 {{"train-ae", add_train_ae_command(app)},
                  {"reconstruct", add_reconstruct_command(app)},
                  {"eval-ae", add_eval_ae_command(app)}});
}
