// puppetry validate: could this motion really happen? Metrics with verdicts, report.json and
// report.html, for one clip (against its source when given) or a whole folder.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <thread>

#include "commands.h"
#include "validate/metric_table.h"
#include "validate/plausibility.h"
#include "validate/report.h"
#include "models/creature.h"
#include "models/mjcf.h"
#include "motion/bvh.h"
#include "motion/contacts.h"
#include "motion/edit.h"
#include "motion/error.h"
#include "motion/file_io.h"
#include "motion/fk.h"
#include "motion/roles.h"
#include "validate/subject.h"
#include "view/gl_context.h"
#include "view/render.h"

namespace puppetry::app {

namespace fs = std::filesystem;

validate::Subject load_subject(const std::string& input, const std::string& given_creature, const FrameOptions& frame,
                               bool canonical, bool as_source, motion::NormaliseReport& report) {
  motion::Motion m = canonical ? motion::read_bvh(input) : load_canonical(input, frame, &report);
  if (canonical) {  // Puppetry's own output, read as it is: its floor is its zero
    report.floor.mode = motion::FloorMode::File;
    if (m.frame_count() > 0) report.detected_floor_m = motion::floor_height(motion::forward_kinematics(m));
    report.floor_tilt = motion::fit_floor_tilt(m);
  }
  const std::string creature = given_creature.empty() ? builtin_creature(input) : given_creature;
  return validate::subject_of(std::move(m), creature, fs::path(input).stem().string(), as_source);
}

namespace {

// The report's contact sheet: eight moments of the simulated body with the clip as its ghost and
// the source beside; the clip alone on its body without the rollouts. The body is the unassisted
// rollout the verdict judged: with its corrections when plain tracking fell (a sheet of plain
// tracking showed a fall the report's survival did not have).
void add_sheet(validate::ReportInfo& info, const validate::Subject& target, std::unique_ptr<validate::Subject> source, bool simulate,
               const validate::SearchOutcome* search) {
  try {
    view::OffscreenGl gl;
    const bool beside = source != nullptr;
    view::Stage stage = view::make_stage(target, std::move(source), "");
    view::RenderOptions ro;
    ro.width = 320, ro.height = 240;
    ro.overlays.simulated = simulate;
    std::string body = "The simulated body (plain tracking, no help)";
    if (simulate && search && search->plain_frames < target.motion.frame_count()) {
      view::add_search(*stage.target, search->target_offset_rad, target.motion.frame_count(), search->nu, "the validation's " + search->controller);
      ro.rollout = view::RolloutMode::Search;
      char fell[32];
      std::snprintf(fell, sizeof fell, "%.2f", search->plain_frames * target.motion.frame_time_s);
      body = "The simulated body (its own actuators, with " + search->controller + "'s corrections; plain tracking fell at " + fell + " s)";
    }
    info.sheet_png = view::png_bytes(view::render_sheet(stage, ro, 8, 4));
    info.sheet_caption = std::string(simulate ? body + " with the clip as a blue ghost over it" : "The clip on its body (no rollouts: --no-sim)") +
                         (beside ? ", the source in green beside it" : "") +
                         "; orange discs: the feet its labels put down; eight moments from the first frame to the last.";
  } catch (const view::Unavailable& e) {
    info.sheet_missing = e.what();
  }
}

std::string summary_line(const std::string& name, const validate::ClipAnalysis& a) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%-40s %s", name.c_str(), validate::verdict_name(a.verdict));
  std::string line = buf;
  for (const validate::Metric& m : a.metrics) {
    if (m.verdict == validate::Verdict::Pass) continue;
    std::snprintf(buf, sizeof buf, "  %s=%.3g (%s)", m.id.c_str(), m.value, validate::verdict_name(m.verdict));
    line += buf;
  }
  return line;
}

}  // namespace

validate::ClipAnalysis validate_clip(const ValidateRequest& o, const std::string& input, const std::string& out_dir) {
  motion::NormaliseReport frame;
  const validate::Subject target = load_subject(input, o.creature, o.frame, o.input_canonical, false, frame);
  validate::AnalysisOptions ao;
  ao.simulate = !o.no_sim;
  ao.search = o.search || o.controller == "search";
  ao.predictive = o.controller == "predictive";
  ao.search_options.seed = ao.predictive_options.seed = o.search_seed;
  if (o.batch_mode) {
    ao.search_options.threads = ao.predictive_options.threads = 1;
  } else {
    // A line every tenth of the clip: the corrections take seconds to minutes on a long one.
    ao.search_progress = [input, last = -1](int done, int frames) mutable {
      const int tenth = 10 * done / std::max(1, frames);
      if (tenth != last) std::fprintf(stderr, "%s: corrected rollout %d/%d frames\n", input.c_str(), done, frames), last = tenth;
      return true;
    };
  }
  ao.froude_leg_m = target.leg_m;
  validate::ClipAnalysis a = validate::analyse_clip(target.motion, target.spec, target.roles, ao);
  if (a.search) {
    std::fprintf(stderr, "%s: %s kept it up %d/%d frames (plain tracking %d) in %.1f s: %ld %s, %d backtracks, %.0f steps/s\n",
                 input.c_str(), a.search->controller.c_str(), a.search->frames, a.frames, a.search->plain_frames, a.search->seconds,
                 a.search->trials, a.search->controller == "window search" ? "trial windows" : "rollouts", a.search->backtracks,
                 a.search->steps_per_second);
  }
  validate::ReportInfo info{input, target.creature, o.source, target.dropped_frames};
  info.floor = frame.floor.name();
  info.detected_floor_m = frame.detected_floor_m;
  info.floor_tilt = motion::floor_tilt_text(frame);
  info.floor_tilt_deg = frame.floor_tilt.fitted ? frame.floor_tilt.angle_rad * 180 / motion::kPi : -1;
  info.floor_levelled = frame.floor_levelled;
  if (frame.unit_unsure) {
    info.unit_doubt = frame.unit_reason;
    std::fprintf(stderr, "%s: unit %s\n", input.c_str(), frame.unit_reason.c_str());
  }
  std::unique_ptr<validate::Subject> source;
  if (!o.source.empty()) {
    motion::NormaliseReport source_frame;
    source = std::make_unique<validate::Subject>(load_subject(o.source, o.source_creature, o.frame, false, true, source_frame));
    ao.froude_leg_m = source->leg_m;
    const validate::ClipAnalysis s = validate::analyse_clip(source->motion, source->spec, source->roles, ao);
    validate::compare_with_source(a, s, target.leg_m, source->leg_m);
  }
  fs::create_directories(out_dir);
  if (a.search) {  // for `view --report`: the search's rollout replayed exactly
    motion::write_file_atomic((fs::path(out_dir) / "search_offsets.bin").string(), validate::search_offsets_file(*a.search));
  }
  if (!o.no_sheet) {
    add_sheet(info, target, std::move(source), !o.no_sim, a.search ? &*a.search : nullptr);
    if (!info.sheet_png.empty()) motion::write_file_atomic((fs::path(out_dir) / "sheet.png").string(), info.sheet_png);
    if (!info.sheet_missing.empty()) std::fprintf(stderr, "%s: no contact sheet: %s\n", input.c_str(), info.sheet_missing.c_str());
  }
  motion::write_file_atomic((fs::path(out_dir) / "report.json").string(), validate::report_json(a, info));
  motion::write_file_atomic((fs::path(out_dir) / "report.html").string(), validate::report_html(a, info, target.motion, target.roles));
  return a;
}

ValidationOutcome validate_in_process(const ValidateRequest& request, const std::string& input, const std::string& out_dir) {
  const validate::ClipAnalysis a = validate_clip(request, input, out_dir);
  ValidationOutcome o;
  o.verdict = validate::verdict_name(a.verdict);
  for (const validate::Metric& m : a.metrics) {
    o.metrics.push_back({m.id, m.applicable ? validate::verdict_name(m.verdict) : "n/a", m.applicable ? m.value : std::nan("")});
  }
  return o;
}

Runner add_validate_command(CLI::App& app) {
  auto o = std::make_shared<ValidateRequest>();
  CLI::App* cmd = app.add_subcommand("validate", "Score a motion's physical plausibility: report.json and report.html");
  cmd->add_option("input", o->input, "BVH clip (or " + builtin_help() + ")");
  cmd->add_option("--batch", o->batch, "Validate every .bvh below this folder instead (one report each, plus index.html)");
  cmd->add_option("--source", o->source, "The motion this one was retargeted from: compared metric by metric");
  cmd->add_option("--creature", o->creature, "The clip's creature (human, dog, hexapod or a .toml); default: derived from the clip");
  cmd->add_option("--source-creature", o->source_creature, "The source's creature; default: derived from the source");
  cmd->add_option("-o,--output", o->output, "Output folder (required to validate)");
  auto list = std::make_shared<bool>(false);
  cmd->add_flag("--list-metrics", *list, "Print every metric (id, unit, thresholds, what it measures) as a Markdown table");
  cmd->add_flag("--no-sheet", o->no_sheet, "No contact sheet of the body in the report (it needs OpenGL; about a second a clip)");
  cmd->add_flag("--no-sim", o->no_sim, "Skip the forward tracking rollouts (kinematic and inverse-dynamics metrics only)");
  cmd->add_option("--controller", o->controller,
                  "Where plain tracking falls, what corrects the servo targets to keep the creature up: predictive (sampled "
                  "plans rolled 0.3 s ahead; seconds), search (the window search; minutes for a long clip) or plain (none)")
      ->check(CLI::IsMember({"predictive", "search", "plain"}));
  cmd->add_flag("--search", o->search, "The same as --controller search");
  cmd->add_option("--search-seed", o->search_seed, "Seed of the corrections' random trials");
  cmd->add_flag("--canonical", o->input_canonical,
                "The clip is Puppetry's own output (meters, Y-up, its floor at zero): read as it is (the source is still detected)");
  o->frame.add_to(*cmd);
  return [o, list]() {
    if (*list) {
      std::printf("%s", validate::metric_table_markdown().c_str());
      return kExitOk;
    }
    if (o->input.empty() == o->batch.empty()) throw motion::Error("give a clip or --batch FOLDER");
    if (o->output.empty()) throw motion::Error("--output: give the folder for the report");
    if (o->input.empty()) {
      o->batch_mode = true;
      std::vector<std::string> files;
      for (const auto& e : fs::recursive_directory_iterator(o->batch)) {
        if (e.is_regular_file() && e.path().extension() == ".bvh") files.push_back(e.path().string());
      }
      std::sort(files.begin(), files.end());
      // Each report under -o by the clip's path below FOLDER as listed, not resolved: fs::relative
      // follows a symlinked clip to its target, and "../../elsewhere" put the report beside it.
      const std::string listed_root = fs::path(o->batch).string();
      auto name_of = [&](const std::string& file) {
        std::string name = fs::path(file.substr(listed_root.size())).replace_extension("").string();
        name.erase(0, name.find_first_not_of('/'));
        return name;
      };
      // Clips in parallel, one per core; results are printed and listed in file order.
      std::vector<std::string> lines(files.size());
      std::vector<validate::ClipAnalysis> analyses(files.size());
      std::vector<validate::IndexRow> rows(files.size());
      std::atomic<size_t> next{0}, done{0};
      std::atomic<int> failed{0};
      std::mutex progress;
      auto worker = [&]() {
        for (size_t i = next++; i < files.size(); i = next++) {
          const std::string name = name_of(files[i]);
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
      motion::write_file_atomic((fs::path(o->output) / "index.html").string(), validate::index_html(o->batch, rows));
      return failed ? kExitFailure : kExitOk;
    }
    const validate::ClipAnalysis a = validate_clip(*o, o->input, o->output);
    std::printf("%s\n", summary_line(o->input, a).c_str());
    return kExitOk;
  };
}

}  // namespace puppetry::app
