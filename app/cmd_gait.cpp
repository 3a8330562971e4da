// puppetry gait: one procedural clip. puppetry pairs: matched clips of two creatures + manifest.
#include <cstdio>
#include <filesystem>

#include "commands.h"
#include "metrics/gait_timing.h"
#include "metrics/strip.h"
#include "models/creature.h"
#include "models/gait.h"
#include "models/pairs.h"
#include "motion/bvh.h"
#include "motion/contacts.h"
#include "motion/error.h"
#include "motion/file_io.h"

namespace puppetry::app {

namespace {

struct GaitCommand {
  std::string creature = "human", output, strip, summary;
  models::GaitOptions gait;
  double yaw_rate_deg_s = 0;
};

void add_gait_options(CLI::App* cmd, models::GaitOptions& g) {
  cmd->add_option("--froude", g.froude, "Froude number v²/(g·leg length) (default: the gait's)");
  cmd->add_option("--speed", g.speed_m_s, "Speed in m/s, instead of --froude");
  cmd->add_option("--stride-hz", g.stride_hz, "Stride frequency (default: from the Froude relation)");
  cmd->add_option("--duty", g.duty_factor, "Duty factor: fraction of a stride each foot is down (default: the gait's)");
  cmd->add_option("--step-height", g.step_height_m, "Swing height of the feet in meters (default: the gait's)");
  cmd->add_option("--fps", g.fps, "Frames per second")->capture_default_str();
  cmd->add_option("--seed", g.seed, "Seed of the small natural variation")->capture_default_str();
}

// Commanded against measured: stride frequency and duty factor as the motion core's contact
// labels see them in the written files, averaged over the feet.
void print_pair_summary(const models::PairSet& set, const models::PairOptions& o) {
  const models::Creature a = models::load_creature(o.creature_a), b = models::load_creature(o.creature_b);
  std::printf("%-6s %5s %5s  %-8s %-7s %6s %13s %13s\n", "class", "Fr", "phase", "creature", "gait", "m/s",
              "stride Hz", "duty");
  std::printf("%-6s %5s %5s  %-8s %-7s %6s %13s %13s\n", "", "", "", "", "", "", "asked  seen", "asked  seen");
  for (const models::Pair& p : set.pairs) {
    for (int k = 0; k < 2; ++k) {
      const models::PairClip& clip = k == 0 ? p.a : p.b;
      const models::Creature& c = k == 0 ? a : b;
      const motion::Motion m = motion::read_bvh((std::filesystem::path(o.out_dir) / clip.file).string());
      const metrics::GaitTiming timing = metrics::gait_timing(motion::label_contacts(m, c.roles()), m.frame_time_s);
      double hz = 0, duty = 0;
      for (const metrics::LimbTiming& limb : timing.limbs) {
        hz += limb.stride_hz / timing.limbs.size();
        duty += limb.duty_factor / timing.limbs.size();
      }
      const models::GaitSummary& s = clip.summary;
      std::printf("%-6s %5.2f %5.2f  %-8s %-7s %6.2f %6.2f %6.2f %6.2f %6.2f\n", k == 0 ? p.gait_class.c_str() : "",
                  p.froude, p.phase, clip.creature.c_str(), clip.gait.c_str(), s.speed_m_s, s.stride_hz, hz, s.duty_factor, duty);
    }
  }
}

}  // namespace

void write_strip(const std::string& path, const motion::Motion& m, const motion::Roles& roles, const std::string& title,
                 int panels) {
  const motion::ContactLabels contacts = motion::label_contacts(m, roles);
  metrics::StripOptions so;
  so.title = title;
  so.panels = panels;
  motion::write_file_atomic(path, metrics::stick_strip_svg(m, roles, &contacts, so));
}

Runner add_gait_command(CLI::App& app) {
  auto o = std::make_shared<GaitCommand>();
  CLI::App* cmd = app.add_subcommand("gait", "Generate a procedural gait clip for a creature (BVH, meters, Y-up)");
  cmd->add_option("--creature", o->creature, "human, dog, hexapod or a body plan .toml")->capture_default_str();
  cmd->add_option("--gait", o->gait.gait, "Gait name or class (see `puppetry creature show NAME`)")->capture_default_str();
  add_gait_options(cmd, o->gait);
  cmd->add_option("--phase", o->gait.phase, "Gait phase at t = 0 in cycles (0: left hind/left foot touchdown)");
  cmd->add_option("--seconds", o->gait.seconds, "Duration")->capture_default_str();
  cmd->add_option("--yaw-rate", o->yaw_rate_deg_s, "Turning rate in degrees per second (positive: left)");
  cmd->add_flag("--start", o->gait.start, "Start from standing still");
  cmd->add_flag("--stop", o->gait.stop, "Come to rest before the end");
  cmd->add_option("-o,--output", o->output, "Output BVH file")->required();
  cmd->add_option("--strip", o->strip, "Also write a stick-figure strip (SVG) of the clip");
  cmd->add_option("--summary", o->summary, "Also write the gait summary (JSON): speed, stride, phases, stances");
  return [o]() {
    if (o->output.size() < 4 || o->output.substr(o->output.size() - 4) != ".bvh") {
      throw motion::Error("-o " + o->output + ": the output must end in .bvh");
    }
    o->gait.yaw_rate_rad_s = o->yaw_rate_deg_s * motion::kDegToRad;
    const models::Creature c = models::load_creature(o->creature);
    const models::GaitResult r = models::generate_gait(c, o->gait);
    motion::write_bvh(r.motion, o->output);
    const models::GaitSummary& s = r.summary;
    std::printf("%s %s: %.1f s at %g fps, %.2f m/s (Fr %.2f, leg %.3f m), stride %.2f Hz, duty %.2f -> %s\n",
                s.creature.c_str(), s.gait.c_str(), s.seconds, s.fps, s.speed_m_s, s.froude, s.leg_length_m, s.stride_hz,
                s.duty_factor, o->output.c_str());
    if (s.unreachable_frames > 0) {
      std::fprintf(stderr, "warning: %d frames had a planted foot out of reach (the foot may slide there)\n",
                   s.unreachable_frames);
    }
    if (!o->strip.empty()) write_strip(o->strip, r.motion, c.roles(), s.creature + " " + s.gait);
    if (!o->summary.empty()) motion::write_file_atomic(o->summary, models::summary_json(s, 2) + "\n");
    return kExitOk;
  };
}

Runner add_pairs_command(CLI::App& app) {
  auto o = std::make_shared<models::PairOptions>();
  auto strips = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand("pairs", "Matched gait clips of two creatures and a manifest of the pairs");
  cmd->add_option("--a", o->creature_a, "First creature")->capture_default_str();
  cmd->add_option("--b", o->creature_b, "Second creature")->capture_default_str();
  cmd->add_option("--gaits", o->gaits, "Gait names or classes, resolved per creature by class")->delimiter(',')->capture_default_str();
  cmd->add_option("--froude", o->froudes, "Froude numbers (default: each gait's)")->delimiter(',');
  cmd->add_option("--phase", o->phases, "Phases at t = 0, in cycles")->delimiter(',')->capture_default_str();
  cmd->add_option("--seconds", o->seconds, "Duration of every clip")->capture_default_str();
  cmd->add_option("--fps", o->fps, "Frames per second")->capture_default_str();
  cmd->add_option("--seed", o->seed, "Seed of the small natural variation")->capture_default_str();
  cmd->add_option("-o,--output", o->out_dir, "Output folder (BVH files and manifest.json)")->required();
  cmd->add_flag("--strips", *strips, "Also write a stick-figure strip (SVG) beside every clip");
  return [o, strips]() {
    const models::PairSet set = models::write_pairs(*o, [](const std::string& line) {
      std::fprintf(stderr, "  wrote %s\n", line.c_str());
    });
    if (*strips) {
      const models::Creature a = models::load_creature(o->creature_a), b = models::load_creature(o->creature_b);
      for (const models::Pair& p : set.pairs) {
        for (int k = 0; k < 2; ++k) {
          const models::PairClip& clip = k == 0 ? p.a : p.b;
          const std::filesystem::path bvh = std::filesystem::path(o->out_dir) / clip.file;
          std::filesystem::path svg = bvh;
          svg.replace_extension(".svg");
          write_strip(svg.string(), motion::read_bvh(bvh.string()), (k == 0 ? a : b).roles(), clip.file);
        }
      }
    }
    print_pair_summary(set, *o);
    std::printf("%zu pairs -> %s\n", set.pairs.size(), set.manifest_path.c_str());
    return kExitOk;
  };
}

}  // namespace puppetry::app
