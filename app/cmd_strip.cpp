// puppetry strip IN -o OUT.svg: a stick-figure strip with foot heights and contacts, for any clip.
#include "commands.h"
#include "motion/error.h"
#include "motion/roles.h"

namespace puppetry::app {

namespace {

struct StripCommand {
  std::string input, output, roles_file;
  FrameOptions frame;
  int panels = 6;
};

}  // namespace

Runner add_strip_command(CLI::App& app) {
  auto o = std::make_shared<StripCommand>();
  CLI::App* cmd = app.add_subcommand("strip", "Draw a stick-figure strip (SVG): frames side by side, foot heights, contacts");
  cmd->add_option("input", o->input, "BVH file, or " + builtin_help())->required();
  cmd->add_option("-o,--output", o->output, "Output SVG file")->required();
  cmd->add_option("--panels", o->panels, "Frames shown side by side")->capture_default_str()->check(CLI::Range(1, 40));
  cmd->add_option("--roles", o->roles_file, "TOML file overriding the detected feet and effectors");
  o->frame.add_to(*cmd);
  return [o]() {
    if (o->output.size() < 4 || o->output.substr(o->output.size() - 4) != ".svg") {
      throw motion::Error("-o " + o->output + ": the output must end in .svg");
    }
    const motion::Motion m = load_canonical(o->input, o->frame);
    motion::RoleOverrides overrides;
    if (!o->roles_file.empty()) overrides = motion::RoleOverrides::read(o->roles_file);
    const motion::Roles roles = motion::detect_roles(m, o->roles_file.empty() ? nullptr : &overrides);
    write_strip(o->output, m, roles, o->input, o->panels);
    return kExitOk;
  };
}

}  // namespace puppetry::app
