// puppetry: drive any creature with any other creature's motion, and check it could really happen.
#include "commands.h"
#include "synth/examples.h"

int main(int argc, char** argv) {
  using namespace puppetry::app;
  g_validate_runner = validate_in_process;
  puppetry::synth::register_examples_method();
  CLI::App app{"Puppetry: retarget motion between any skeletons and validate it physically."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "puppetry 0.1.0");
  std::vector<std::pair<std::string, Runner>> runners = {
      {"info", add_info_command(app)},         {"convert", add_convert_command(app)},
      {"creature", add_creature_command(app)}, {"gait", add_gait_command(app)},
      {"pairs", add_pairs_command(app)},       {"strip", add_strip_command(app)},
      {"model", add_model_command(app)},       {"validate", add_validate_command(app)},
      {"retarget", add_retarget_command(app)},        {"eval-retarget", add_eval_retarget_command(app)},
      {"view", add_view_command(app)},                {"render", add_render_command(app)},
      {"synthesize", add_synthesize_command(app)},      {"eval-synthesis", add_eval_synthesis_command(app)},
  };
  add_autoencoder_forwarders(app);
  // The autoencoder commands and the neural methods live in puppetry-ae beside this binary (libtorch loads slowly).
  if (needs_autoencoder_binary(argc, argv)) return run_autoencoder_binary(argc, argv);
  return run_cli(app, argc, argv, runners);
}
