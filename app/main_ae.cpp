// puppetry-ae: the commands that need libtorch: the autoencoders (train-ae, reconstruct, eval-ae),
// latent transfer (train-transfer), and retarget and eval-retarget with the neural methods. A binary
// of its own because libtorch takes about a second to load: `puppetry` runs this one only for them.
#include "commands.h"
#include "synth/examples.h"

int main(int argc, char** argv) {
  using namespace puppetry::app;
  register_neural_methods();
  puppetry::synth::register_examples_method();
  g_stream_runner = run_stream;
  g_validate_runner = validate_in_child;  // this binary does not link the simulator
  CLI::App app{"Puppetry's networks (run as `puppetry train-ae|reconstruct|eval-ae|train-transfer`, or retarget with a neural method)."};
  app.name("puppetry");
  app.require_subcommand(1);
  return run_cli(app, argc, argv,
                 {{"train-ae", add_train_ae_command(app)},
                  {"reconstruct", add_reconstruct_command(app)},
                  {"eval-ae", add_eval_ae_command(app)},
                  {"train-transfer", add_train_transfer_command(app)},
                  {"retarget", add_retarget_command(app)},
                  {"eval-retarget", add_eval_retarget_command(app)}});
}
