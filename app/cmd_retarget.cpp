// puppetry retarget: a clip of one creature onto another (kinematic or gait method), written as
// BVH in the target's skeleton, optionally validated against its source.
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "motion/bvh.h"
#include "motion/edit.h"
#include "motion/error.h"
#include "motion/file_io.h"
#include "transfer/retarget.h"
#include "transfer/source.h"

namespace puppetry::app {

std::function<int(const StreamRequest&)> g_stream_runner;

namespace {

struct RetargetCommand {
  std::string input, target, map, roles, target_roles, output, validate_dir, summary, strip;
  std::string time = "froude";
  FrameOptions frame;
  transfer::RetargetOptions options;
  bool no_sim = false, stream = false;
};

nlohmann::json summary_json(const transfer::RetargetSummary& s, const std::string& source, const std::string& target) {
  nlohmann::json j = {{"version", 1}, {"source", source}, {"target", target}, {"method", s.method},
                      {"length_scale", s.length_scale}, {"time_scale", s.time_scale}, {"frames", s.frames},
                      {"fps", s.fps}, {"seconds", s.seconds}, {"source_froude", s.source_froude}, {"pattern", s.pattern},
                      {"ik_mean_miss_m", s.ik_mean_miss_m}, {"ik_max_miss_m", s.ik_max_miss_m}, {"spans", s.spans}};
  for (const transfer::FootReport& f : s.feet) {
    j["feet"].push_back({{"target", f.target}, {"driver", f.driver}, {"delay_cycles", f.delay_cycles},
                         {"stances", f.stances}, {"duty_factor", f.duty_factor}});
  }
  return j;
}

}  // namespace

Runner add_retarget_command(CLI::App& app) {
  auto o = std::make_shared<RetargetCommand>();
  CLI::App* cmd = app.add_subcommand("retarget", "Retarget a clip onto another creature: kinematic or gait method");
  cmd->add_option("input", o->input, "Source clip: BVH (any rig) or " + builtin_help())->required();
  cmd->add_option("--to", o->target, "Target: human, dog, hexapod, a body plan (.toml) or a BVH file of the species")->required();
  cmd->add_option("--method", o->options.method, "kinematic (chains, foot goals, locking, IK), gait (measured gait "
                                                 "transfer through the target's gait generator), examples (the kinematic result "
                                                 "re-made from the target's example clips), or a neural method: lst (latent "
                                                 "space transfer), fnn (the thesis's network) or an LST ablation")->capture_default_str();
  cmd->add_option("--root", o->options.neural_root, "Neural methods: the root travels as the source's, scaled (source), or as decoded (network)")
      ->check(CLI::IsMember({"source", "network"}))->capture_default_str();
  cmd->add_option("--contacts", o->options.contacts, "Neural methods: lock the feet on the source's stances (source) or the "
                                                     "network's own (own)")->capture_default_str();
  cmd->add_flag("--stream", o->stream, "Neural methods: read the source as a BVH stream (INPUT '-' for stdin), write target "
                                       "frames as they come (-o - for stdout); the source on its species' built-in skeleton");
  cmd->add_option("--examples", o->options.examples, "examples: the target species' example clips (BVH files or folders, on the "
                                                     "target's topology; SPECIES=PATH for one target); default: its built-in gaits");
  cmd->add_option("--models", o->options.models, "Neural methods: the models folder (default $PUPPETRY_MODELS, else ./models)");
  cmd->add_option("--map", o->map, "TOML with a [pairs] table SOURCE_JOINT = \"TARGET_JOINT\" overriding the pairing");
  cmd->add_option("--roles", o->roles, "Roles file (TOML) for the source");
  cmd->add_option("--target-roles", o->target_roles, "Roles file (TOML) for a BVH target");
  cmd->add_option("--time", o->time, "froude: durations scaled by √(Lt/Ls) (equal Froude number); keep: the source's timing")
      ->check(CLI::IsMember({"froude", "keep"}))->capture_default_str();
  cmd->add_option("--fps", o->options.fps, "Output frame rate (default: the source's)");
  cmd->add_option("--stride-warp", o->options.stride_warp, "kinematic: scales steps along the heading")->capture_default_str();
  cmd->add_option("--seed", o->options.seed, "gait: the generator's seed")->capture_default_str();
  cmd->add_option("--threads", o->options.threads, "IK threads (0: every core)")->capture_default_str();
  cmd->add_option("-o,--output", o->output, "Output BVH")->required();
  cmd->add_option("--validate", o->validate_dir, "Also validate the output against its source into this folder");
  cmd->add_flag("--no-sim", o->no_sim, "With --validate: skip the tracking rollouts");
  cmd->add_option("--summary", o->summary, "Write the run's summary (JSON)");
  cmd->add_option("--strip", o->strip, "Write a stick-figure strip of the output (SVG)");
  o->frame.add_to(*cmd);
  return [o]() {
    o->options.froude_time = o->time == "froude";
    o->options.models = models_dir(o->options.models);
    if (o->stream) {
      if (!g_stream_runner) throw motion::Error("--stream: this build has no neural methods (libtorch)");
      const std::vector<std::string>& neural = transfer::neural_method_names();
      if (std::find(neural.begin(), neural.end(), o->options.method) == neural.end())
        throw motion::Error("--stream: takes a neural method (--method lst), not " + o->options.method);
      o->options.validate();
      return g_stream_runner({o->input, o->target, o->output, o->options});
    }
    o->options.validate();
    const transfer::Source source =
        transfer::prepare_source(load_canonical(o->input, o->frame), o->input, o->roles, builtin_creature(o->input));
    const transfer::Body target = transfer::load_body(o->target, o->target_roles);
    transfer::PairMap map;
    if (!o->map.empty()) map = transfer::PairMap::read(o->map);
    const transfer::Correspondence c = transfer::correspond(source.body, target, o->map.empty() ? nullptr : &map);
    const transfer::RetargetResult r = transfer::retarget(source.motion, source.body, target, c, o->options);
    motion::write_bvh(r.motion, o->output);
    const transfer::RetargetSummary& s = r.summary;
    std::printf("%s -> %s (%s): %d frames, %.2f s at %.0f fps; lengths x%.3f, time x%.3f; source Froude %.3f\n", o->input.c_str(),
                target.name.c_str(), s.method.c_str(), s.frames, s.seconds, s.fps, s.length_scale, s.time_scale, s.source_froude);
    if (source.root_motion_added) std::printf("  the source steps in place: given the root motion its stance feet push for\n");
    if (source.dropped_frames) std::printf("  the source's first %d frames dropped (a jump cuts them off)\n", source.dropped_frames);
    if (s.method == "kinematic") std::printf("%s", transfer::describe(c, source.body, target).c_str());
    for (const std::string& span : s.spans) std::printf("  span %s\n", span.c_str());
    for (const transfer::FootReport& f : s.feet) {
      std::printf("  foot %-16s <- %-16s delay %.2f cycles, %d stances, duty %.2f\n", f.target.c_str(), f.driver.c_str(),
                  f.delay_cycles, f.stances, f.duty_factor);
    }
    if (!o->summary.empty()) motion::write_file_atomic(o->summary, summary_json(s, o->input, o->target).dump(2) + "\n");
    if (!o->strip.empty()) write_strip(o->strip, r.motion, target.roles, o->input + " -> " + target.name + " (" + s.method + ")");
    if (!o->validate_dir.empty()) {
      ValidateRequest v;
      v.source = o->input;
      v.source_creature = builtin_creature(o->input);
      v.creature = target.creature ? o->target : "";
      v.frame = o->frame;
      v.input_canonical = true;
      v.no_sim = o->no_sim;
      const ValidationOutcome a = g_validate_runner(v, o->output, o->validate_dir);
      std::printf("validation: %s (%s/report.html)\n", a.verdict.c_str(), o->validate_dir.c_str());
    }
    return kExitOk;
  };
}

}  // namespace puppetry::app
