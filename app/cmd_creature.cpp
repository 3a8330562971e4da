// puppetry creature list | show NAME: the built-in creatures and any body plan file.
#include <cstdio>

#include "commands.h"
#include "models/creature.h"
#include "models/gait.h"
#include "motion/error.h"
#include "motion/roles.h"

namespace puppetry::app {

namespace {

std::string gait_names(models::BodyKind kind) {
  std::string names;
  for (const models::GaitSpec& g : models::gaits_for(kind)) names += (names.empty() ? "" : ", ") + g.name;
  return names;
}

void show(const std::string& name, bool toml) {
  if (toml) {
    std::fputs(models::builtin_body_plan_text(name).c_str(), stdout);
    return;
  }
  const models::Creature c = models::load_creature(name);
  const models::BodyPlan& p = c.plan;
  std::printf("%s: %s\n", p.name.c_str(), p.description.c_str());
  std::printf("  kind        %s\n", models::body_kind_name(p.kind));
  std::printf("  skeleton    %s: %d joints, %zu end sites\n", p.skeleton.c_str(), c.skeleton.joint_count(),
              c.skeleton.end_sites.size());
  std::printf("  mass        %.1f kg\n", p.mass_kg);
  std::printf("  leg length  %.3f m (mean hip height at rest: the Froude scale)\n", c.leg_length_m);
  std::printf("  legs\n");
  for (size_t i = 0; i < p.legs.size(); ++i) {
    const models::LegPlan& l = p.legs[i];
    std::printf("    %-11s %-9s %-6s %s, %s, %s  ik %s, bends %s\n", l.name.c_str(), motion::role_name(l.role),
                motion::side_name(l.side), l.joints[0].c_str(), l.joints[1].c_str(), l.joints[2].c_str(),
                models::leg_ik_name(l.ik), models::bend_name(l.bend));
  }
  std::printf("  gaits       %s\n", gait_names(p.kind).c_str());
  for (const models::GaitSpec& g : models::gaits_for(p.kind)) {
    if (g.stepping) {
      std::printf("    %-8s Fr %.2f, duty %.2f — %s\n", g.name.c_str(), g.froude, g.duty_factor, g.description.c_str());
    } else {
      std::printf("    %-8s %s\n", g.name.c_str(), g.description.c_str());
    }
  }
}

}  // namespace

Runner add_creature_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("creature", "List the built-in creatures or show one (or a body plan file)");
  cmd->require_subcommand(1);
  CLI::App* list = cmd->add_subcommand("list", "The built-in creatures, one line each");
  CLI::App* show_cmd = cmd->add_subcommand("show", "Body plan, legs and gaits of a creature");
  auto name = std::make_shared<std::string>();
  auto toml = std::make_shared<bool>(false);
  show_cmd->add_option("name", *name, "A built-in creature (human, dog, hexapod) or a body plan .toml")->required();
  show_cmd->add_flag("--toml", *toml, "Print the built-in creature's TOML body plan (a template for your own)");
  return [list, show_cmd, name, toml]() {
    if (list->parsed()) {
      for (const std::string& n : models::builtin_creature_names()) {
        const models::Creature c = models::load_creature(n);
        std::printf("%-8s %-9s %2d joints  %5.1f kg  %s\n", n.c_str(), models::body_kind_name(c.plan.kind),
                    c.skeleton.joint_count(), c.plan.mass_kg, gait_names(c.plan.kind).c_str());
      }
      return kExitOk;
    }
    if (*toml && name->find(".toml") != std::string::npos) {
      throw motion::Error("--toml prints a built-in creature's plan; " + *name + " is already a file");
    }
    show(*name, *toml);
    return show_cmd->parsed() ? kExitOk : kExitBadInput;
  };
}

}  // namespace puppetry::app
