// puppetry synthesize: more motion from a few clips of one skeleton, without training (GenMM-style
// patch matching), feet locked afterwards.
#include <cstdio>
#include <filesystem>

#include "commands.h"
#include "motion/bvh.h"
#include "motion/edit.h"
#include "motion/error.h"
#include "motion/file_io.h"
#include "synth/feet.h"
#include "synth/genmm.h"
#include "synth/quality.h"

namespace puppetry::app {

namespace {
std::string fmt_cm(double m) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f cm", 100 * m);
  return buf;
}

struct SynthesizeCommand {
  std::vector<std::string> exemplars;
  std::string output, root_path;
  synth::SynthesisOptions options;
  bool no_lock = false;
  FrameOptions frame;
};
}  // namespace

Runner add_synthesize_command(CLI::App& app) {
  auto o = std::make_shared<SynthesizeCommand>();
  CLI::App* cmd = app.add_subcommand("synthesize", "New motion from a few clips of one skeleton: patch matching, no training");
  cmd->add_option("exemplars", o->exemplars, "BVH clips of one skeleton (or " + builtin_help() + ")")->required();
  cmd->add_option("--seconds", o->options.seconds, "Length of the output")->capture_default_str();
  cmd->add_option("--seed", o->options.seed, "Seed of the coarsest level's start")->capture_default_str();
  cmd->add_flag("--loop", o->options.loop, "Make a loop: the output's end runs on into its start");
  cmd->add_option("--patch", o->options.patch_frames, "Patch length in frames (odd)")->capture_default_str();
  cmd->add_option("--fps", o->options.fps, "Frame rate the patches are matched at (faster exemplars are resampled to it and "
                                          "the output back); 0: the exemplars' own")->capture_default_str();
  cmd->add_option("--iterations", o->options.iterations, "Match-and-vote rounds per level")->capture_default_str();
  cmd->add_option("--threads", o->options.threads, "Threads (0: every core)")->capture_default_str();
  cmd->add_option("--keep-root-path", o->root_path, "Follow this clip's root path (x, z; any skeleton): the output is as long "
                                                  "as it and faces where it goes; --seconds and --loop do not apply");
  cmd->add_flag("--vote", [o](int64_t) { o->options.copy_runs = false; },
                "Each frame the mean of the patches over it (GenMM's vote) instead of the runs of exemplar frames the matches "
                "point at, copied and cross-faded at their seams (the default: planted feet stay planted)");
  cmd->add_option("--seam-cost", o->options.seam_cost, "What a seam between runs of exemplar patches costs each match, in median "
                                                      "nearest distances: higher, longer runs; 0: each patch its nearest (GenMM)")->capture_default_str();
  cmd->add_flag("--no-lock", o->no_lock, "Leave the feet as the patches put them (no foot locking)");
  cmd->add_option("-o,--output", o->output, "Output BVH (meters, Y-up)")->required();
  o->frame.add_to(*cmd);
  return [o]() {
    std::string why;
    if (!o->options.Validate(&why)) throw motion::Error(why);
    std::vector<motion::Motion> exemplars;
    for (const std::string& e : o->exemplars) {
      try {
        motion::Motion m = load_canonical(e, o->frame);
        // Another frame rate is resampled to the first exemplar's: patches are frames.
        if (!exemplars.empty() && std::abs(m.frame_time_s - exemplars[0].frame_time_s) > 1e-9) m = motion::resample(m, exemplars[0].fps());
        exemplars.push_back(std::move(m));
      } catch (const motion::Error& err) {
        throw motion::Error(std::string(err.what()).find(e) == std::string::npos ? e + ": " + err.what() : err.what());
      }
    }
    synth::Synthesis s;
    try {
      if (o->root_path.empty()) {
        s = synth::synthesize(exemplars, o->options);
      } else {
        if (o->options.loop) throw motion::Error("--keep-root-path: a path to follow does not loop (drop --loop)");
        motion::Motion path;
        try {
          path = load_canonical(o->root_path, o->frame);
        } catch (const motion::Error& err) {
          throw motion::Error("--keep-root-path " + o->root_path + ": " + err.what());
        }
        synth::GuideOptions g;
        g.hold_height = g.hold_contacts = false;  // a path only: the exemplars' own height and steps
        s = synth::synthesize_guided(exemplars, synth::path_guide(path, exemplars), o->options, g);
      }
    } catch (const motion::Error& err) {
      // The library numbers the exemplars; the user knows them by file.
      std::string what = err.what();
      for (size_t i = 0; i < o->exemplars.size(); ++i) {
        const std::string tag = "exemplar " + std::to_string(i + 1) + ":";
        if (what.rfind(tag, 0) == 0) what = o->exemplars[i] + what.substr(tag.size() - 1);
      }
      throw motion::Error(what);
    }
    motion::IkSummary ik;
    if (!o->no_lock) ik = synth::lock_feet(s.motion, exemplars[0], s.contact, o->options.threads > 0 ? o->options.threads : 2);
    motion::write_file_atomic(o->output, motion::format_bvh(s.motion));
    const std::string runs = o->options.copy_runs ? ", " + std::to_string(s.summary.seams) + " seams" : "";
    std::fprintf(stderr, "synthesize: %d frames (%.1f s) from %zu exemplar(s), %d frames, in %.3f s (%d levels), coverage %.2f%s%s -> %s\n",
                 s.summary.frames, s.summary.frames * s.motion.frame_time_s, exemplars.size(), s.summary.exemplar_frames,
                 s.summary.seconds, s.summary.levels, s.summary.coverage, runs.c_str(),
                 o->no_lock ? "" : (", feet locked (IK misses " + fmt_cm(ik.mean_miss_m) + " mean)").c_str(),
                 o->output.c_str());
    return kExitOk;
  };
}

Runner add_eval_synthesis_command(CLI::App& app) {
  struct EvalSynthesis {
    std::string synthesis, json;
    std::vector<std::string> exemplars;
    synth::QualityOptions options;
    FrameOptions frame;
    bool canonical = false;
  };
  auto o = std::make_shared<EvalSynthesis>();
  CLI::App* cmd = app.add_subcommand("eval-synthesis", "GANimator's coverage and diversity of a synthesis against its exemplars");
  cmd->add_option("synthesis", o->synthesis, "The synthesised clip (BVH)")->required();
  cmd->add_option("--exemplars", o->exemplars, "The clips it was made from")->required();
  cmd->add_flag("--canonical", o->canonical, "The synthesis is Puppetry's own output (meters, Y-up): read as it is");
  cmd->add_option("--json", o->json, "Also write the figures here (JSON)");
  o->frame.add_to(*cmd);
  return [o]() {
    const motion::Motion s = o->canonical ? motion::read_bvh(o->synthesis) : load_canonical(o->synthesis, o->frame);
    std::vector<motion::Motion> exemplars;
    for (const std::string& e : o->exemplars) {
      exemplars.push_back(load_canonical(e, o->frame));
      if (exemplars.back().joint_count() != s.joint_count()) throw motion::Error(e + ": another skeleton than " + o->synthesis + "'s");
    }
    const synth::Quality q = synth::synthesis_quality(s, exemplars, o->options);
    std::printf("coverage %.3f   global diversity %.3f   local diversity %.3f\n", q.coverage, q.global_diversity, q.local_diversity);
    if (!o->json.empty()) {
      const nlohmann::json j = {{"synthesis", o->synthesis}, {"exemplars", o->exemplars}, {"coverage", q.coverage},
                                {"global_diversity", q.global_diversity}, {"local_diversity", q.local_diversity},
                                {"windows", {{"coverage_frames", o->options.coverage_frames}, {"coverage_threshold", o->options.coverage_threshold},
                                             {"local_frames", o->options.local_frames}, {"global_min_frames", o->options.global_min_frames},
                                             {"fps", o->options.fps}}}};
      motion::write_file_atomic(o->json, j.dump(2) + "\n");
    }
    return kExitOk;
  };
}

}  // namespace puppetry::app
