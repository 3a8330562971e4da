// puppetry validate: could this motion really happen? Metrics with verdicts, report.json and
// report.html, for one clip (against its source when given) or a whole folder.
#include <algorithm>
#include <atomic>
#include <mutex>
#include <thread>
#include <cstdio>
#include <filesystem>

#include "commands.h"
#include "metrics/plausibility.h"
#include "metrics/report.h"
#include "models/creature.h"
#include "models/mjcf.h"
#include "motion/bvh.h"
#include "motion/contacts.h"
#include "motion/edit.h"
#include "motion/error.h"
#include "motion/file_io.h"
#include "motion/fk.h"
#include "motion/roles.h"
#include "transfer/body.h"
#include "transfer/source.h"

namespace puppetry::app {

namespace {

namespace fs = std::filesystem;

struct Subject {
  motion::Motion motion;
  int dropped_frames = 0;  // leading frames cut off by a jump (CMU's synthetic T-pose)
  motion::Roles roles;
  models::BodySpec spec;
  std::string creature;
  double leg_m = 0;
  motion::NormaliseReport frame;  // how the file was brought to meters, Y-up and the floor
};

// A clip with its body: the named creature's, or one derived from the clip itself, resting in
// its frame with the most feet down (BVH rest poses are often not standing poses).
// `as_source`: an in-place clip (a game loop) is given the root motion its feet push for, as
// retarget gives it, so the target's speed is compared with the speed the source implies.
Subject subject_of(const std::string& input, const std::string& given_creature, const FrameOptions& frame, bool canonical = false,
                   bool as_source = false) {
  Subject s;
  motion::Motion m = canonical ? motion::read_bvh(input) : load_canonical(input, frame, &s.frame);
  if (canonical) {  // Puppetry's own output, read as it is: its floor is its zero
    s.frame.floor.mode = motion::FloorMode::File;
    if (m.frame_count() > 0) s.frame.detected_floor_m = motion::floor_height(motion::forward_kinematics(m));
  }
  s.dropped_frames = motion::leading_jump_frames(m);
  if (s.dropped_frames > 0) m = motion::crop(m, s.dropped_frames, m.frame_count());
  const std::string creature = given_creature.empty() ? builtin_creature(input) : given_creature;
  if (!creature.empty()) {
    const models::Creature c = models::load_creature(creature);
    s.spec = models::body_spec(c);
    s.roles = c.roles();
    s.creature = c.plan.name;
    s.leg_m = c.leg_length_m;
    s.motion = m;
    return s;
  }
  s.roles = motion::detect_roles(m);
  if (s.roles.feet().empty()) throw motion::Error(input + ": no feet found; give --creature or a roles file");
  // The standing rest, facing +Z: foot places read front and back from it.
  m = transfer::on_standing_skeleton(m, s.roles);
  const transfer::Body body = transfer::body_of_standing(m, s.roles, fs::path(input).stem().string());
  if (as_source) m = transfer::add_root_motion(m, s.roles, body.leg_length_m);
  s.spec = models::body_spec(body.skeleton, s.roles);
  s.spec.name = body.name;
  s.creature = "derived from the clip (" + std::to_string(s.roles.feet().size()) + " feet, " +
               std::to_string(static_cast<int>(std::lround(s.spec.mass_kg))) + " kg at 1000 kg/m³)";
  s.leg_m = body.leg_length_m;
  s.motion = m;
  return s;
}

std::string summary_line(const std::string& name, const metrics::ClipAnalysis& a) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%-40s %s", name.c_str(), metrics::verdict_name(a.verdict));
  std::string line = buf;
  for (const metrics::Metric& m : a.metrics) {
    if (m.verdict == metrics::Verdict::Pass) continue;
    std::snprintf(buf, sizeof buf, "  %s=%.3g (%s)", m.id.c_str(), m.value, metrics::verdict_name(m.verdict));
    line += buf;
  }
  return line;
}

}  // namespace

metrics::ClipAnalysis validate_clip(const ValidateRequest& o, const std::string& input, const std::string& out_dir) {
  const Subject target = subject_of(input, o.creature, o.frame, o.input_canonical);
  metrics::AnalysisOptions ao;
  ao.simulate = !o.no_sim;
  ao.search = o.search;
  ao.search_options.seed = o.search_seed;
  if (o.batch_mode) {
    ao.search_options.threads = 1;
  } else {
    // A line every tenth of the clip: the search takes minutes on a long one.
    ao.search_progress = [input, last = -1](int done, int frames) mutable {
      const int tenth = 10 * done / std::max(1, frames);
      if (tenth != last) std::fprintf(stderr, "%s: search %d/%d frames\n", input.c_str(), done, frames), last = tenth;
      return true;
    };
  }
  ao.froude_leg_m = target.leg_m;
  metrics::ClipAnalysis a = metrics::analyse_clip(target.motion, target.spec, target.roles, ao);
  if (a.search) {
    std::fprintf(stderr, "%s: search kept it up %d/%d frames (plain tracking %d) in %.1f s: %ld trials, %d backtracks, %.0f steps/s\n",
                 input.c_str(), a.search->frames, a.frames, a.search->plain_frames, a.search->seconds, a.search->trials,
                 a.search->backtracks, a.search->steps_per_second);
  }
  metrics::ReportInfo info{input, target.creature, o.source, target.dropped_frames};
  info.floor = target.frame.floor.name();
  info.detected_floor_m = target.frame.detected_floor_m;
  if (target.frame.unit_unsure) {
    info.unit_doubt = target.frame.unit_reason;
    std::fprintf(stderr, "%s: unit %s\n", input.c_str(), target.frame.unit_reason.c_str());
  }
  if (!o.source.empty()) {
    const Subject source = subject_of(o.source, o.source_creature, o.frame, false, true);
    ao.froude_leg_m = source.leg_m;
    const metrics::ClipAnalysis s = metrics::analyse_clip(source.motion, source.spec, source.roles, ao);
    metrics::compare_with_source(a, s, target.leg_m, source.leg_m);
  }
  fs::create_directories(out_dir);
  motion::write_file_atomic((fs::path(out_dir) / "report.json").string(), metrics::report_json(a, info));
  motion::write_file_atomic((fs::path(out_dir) / "report.html").string(), metrics::report_html(a, info, target.motion, target.roles));
  return a;
}

Runner add_validate_command(CLI::App& app) {
  auto o = std::make_shared<ValidateRequest>();
  CLI::App* cmd = app.add_subcommand("validate", "Score a motion's physical plausibility: report.json and report.html");
  cmd->add_option("input", o->input, "BVH clip (or " + builtin_help() + ")");
  cmd->add_option("--batch", o->batch, "Validate every .bvh below this folder instead (one report each, plus index.html)");
  cmd->add_option("--source", o->source, "The motion this one was retargeted from: compared metric by metric");
  cmd->add_option("--creature", o->creature, "The clip's creature (human, dog, hexapod or a .toml); default: derived from the clip");
  cmd->add_option("--source-creature", o->source_creature, "The source's creature; default: derived from the source");
  cmd->add_option("-o,--output", o->output, "Output folder")->required();
  cmd->add_flag("--no-sim", o->no_sim, "Skip the forward tracking rollouts (kinematic and inverse-dynamics metrics only)");
  cmd->add_flag("--search", o->search,
                "Where plain tracking falls, search for corrections to the servo targets that keep the creature up "
                "(survival is then the search's; minutes for a long clip)");
  cmd->add_option("--search-seed", o->search_seed, "Seed of the search's random trials")->needs("--search");
  o->frame.add_to(*cmd);
  return [o]() {
    if (o->input.empty() == o->batch.empty()) throw motion::Error("give a clip or --batch FOLDER");
    if (o->input.empty()) {
      o->batch_mode = true;
      std::vector<std::string> files;
      for (const auto& e : fs::recursive_directory_iterator(o->batch)) {
        if (e.is_regular_file() && e.path().extension() == ".bvh") files.push_back(e.path().string());
      }
      std::sort(files.begin(), files.end());
      // Clips in parallel, one per core; results are printed and listed in file order.
      std::vector<std::string> lines(files.size());
      std::vector<metrics::ClipAnalysis> analyses(files.size());
      std::vector<metrics::IndexRow> rows(files.size());
      std::atomic<size_t> next{0}, done{0};
      std::atomic<int> failed{0};
      std::mutex progress;
      auto worker = [&]() {
        for (size_t i = next++; i < files.size(); i = next++) {
          const std::string name = fs::relative(files[i], o->batch).replace_extension("").string();
          try {
            analyses[i] = validate_clip(*o, files[i], (fs::path(o->output) / name).string());
            lines[i] = summary_line(name, analyses[i]);
            rows[i] = {name, name + "/report.html", "", &analyses[i]};
          } catch (const std::exception& e) {
            ++failed;
            lines[i] = name + "  error: " + e.what();
            rows[i] = {name, "", e.what(), nullptr};
          }
          const std::lock_guard<std::mutex> lock(progress);
          std::fprintf(stderr, "[%zu/%zu] %s\n", ++done, files.size(), name.c_str());
        }
      };
      std::vector<std::thread> threads;
      const unsigned cores = std::max(1u, std::min<unsigned>(std::thread::hardware_concurrency(), files.size()));
      for (unsigned k = 0; k < cores; ++k) threads.emplace_back(worker);
      for (std::thread& t : threads) t.join();
      for (const std::string& line : lines) std::printf("%s\n", line.c_str());
      fs::create_directories(o->output);
      motion::write_file_atomic((fs::path(o->output) / "index.html").string(), metrics::index_html(o->batch, rows));
      return failed ? kExitFailure : kExitOk;
    }
    const metrics::ClipAnalysis a = validate_clip(*o, o->input, o->output);
    std::printf("%s\n", summary_line(o->input, a).c_str());
    return kExitOk;
  };
}

}  // namespace puppetry::app
