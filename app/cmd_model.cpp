// puppetry model: the MuJoCo model (MJCF) of a creature, or of the skeleton of any BVH clip.
#include <cstdio>

#include "commands.h"
#include "models/creature.h"
#include "models/mjcf.h"
#include "motion/contacts.h"
#include "motion/error.h"
#include "motion/file_io.h"
#include "sim/model.h"

namespace puppetry::app {

namespace {

struct ModelCommand {
  std::string creature, input, output, roles_file;
  FrameOptions frame;
  double density_kg_m3 = 1000;
  models::MjcfOptions mjcf;
};

}  // namespace

Runner add_model_command(CLI::App& app) {
  auto o = std::make_shared<ModelCommand>();
  CLI::App* cmd = app.add_subcommand("model", "Write the MuJoCo model (MJCF) of a creature or of a clip's skeleton");
  cmd->add_option("--creature", o->creature, "human, dog, hexapod or a body plan .toml");
  cmd->add_option("input", o->input, "Or a BVH clip (or " + builtin_help() + "): its skeleton, feet from its roles");
  cmd->add_option("-o,--output", o->output, "Output .xml")->required();
  cmd->add_option("--density", o->density_kg_m3, "Without a body plan: kg/m³ of the segments")->capture_default_str();
  cmd->add_option("--timestep", o->mjcf.timestep_s, "Simulation time step in seconds")->capture_default_str();
  cmd->add_option("--roles", o->roles_file, "TOML file overriding the detected feet and effectors");
  o->frame.add_to(*cmd);
  return [o]() {
    if (o->creature.empty() == o->input.empty()) throw motion::Error("give either --creature or an input clip");
    if (o->output.size() < 4 || o->output.substr(o->output.size() - 4) != ".xml") {
      throw motion::Error("-o " + o->output + ": the output must end in .xml");
    }
    if (!(o->density_kg_m3 > 0) || !(o->mjcf.timestep_s > 0 && o->mjcf.timestep_s <= 0.05)) {
      throw motion::Error("--density must be positive and --timestep in (0, 0.05] s");
    }
    models::BodySpec spec;
    motion::Motion clip;
    if (!o->creature.empty()) {
      const models::Creature c = models::load_creature(o->creature);
      spec = models::body_spec(c);
      clip = motion::rest_motion(c.skeleton, 1, 1.0 / 60);
    } else {
      clip = load_canonical(o->input, o->frame);
      motion::RoleOverrides overrides;
      if (!o->roles_file.empty()) overrides = motion::RoleOverrides::read(o->roles_file);
      const motion::Roles roles = motion::detect_roles(clip, o->roles_file.empty() ? nullptr : &overrides);
      spec = models::body_spec(clip.skeleton, roles, o->density_kg_m3);
      spec.sole_up = models::stance_sole_up(spec, clip, motion::label_contacts(clip, roles));
    }
    // Compile it and check it reproduces the clip before writing anything.
    const sim::Creature s = sim::Creature::build(spec, o->mjcf);
    sim::check_model_matches_motion(s, clip, 0);
    motion::write_file_atomic(o->output, s.mjcf.xml);
    std::printf("%s: %d bodies, %zu hinges, %zu feet, %.2f kg -> %s\n", spec.name.c_str(), s.model->nbody - 1,
                s.mjcf.hinges.size(), s.mjcf.sole_sites.size(), mj_getTotalmass(s.model.get()), o->output.c_str());
    return kExitOk;
  };
}

}  // namespace puppetry::app
