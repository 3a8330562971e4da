// puppetry view and puppetry render: the creature's MuJoCo body playing a clip, its simulated twin
// with the clip as a ghost over it, the source beside, and the validation's findings; in a window
// or offscreen to PNG, a contact sheet or an mp4.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "commands.h"
#include "motion/error.h"
#include "validate/plausibility.h"
#include "validate/report.h"
#include "view/gl_context.h"
#include "view/render.h"
#include "view/viewer.h"

namespace puppetry::app {

namespace {

namespace fs = std::filesystem;

// What both commands read: the clip (or the source and a method to retarget it with), its body,
// the findings, and how to show them.
struct ShowRequest {
  std::string input, source, creature, source_creature, report, method;
  FrameOptions frame;
  bool canonical = false;
  std::string rollout, camera = "follow", size;
  std::vector<std::string> show, hide;

  void add_to(CLI::App& cmd, const std::string& default_size) {
    size = default_size;
    cmd.add_option("input", input, "BVH clip (or " + builtin_help() + "); with --method, the source to retarget")->required();
    cmd.add_option("--source", source, "The clip this one was retargeted from, shown beside it on its own body");
    cmd.add_option("--creature", creature, "The clip's creature (human, dog, hexapod or a .toml); default: derived from the clip");
    cmd.add_option("--source-creature", source_creature, "The source's creature; default: derived from the source");
    cmd.add_option("--report", report, "A validation's folder (or its report.json): its findings on the timeline and panel");
    cmd.add_option("--method", method, "Retarget INPUT onto --creature with this method first (as `puppetry retarget`), "
                                       "and show INPUT beside the result as its source");
    cmd.add_flag("--canonical", canonical, "The clip is Puppetry's own output (meters, Y-up, its floor at zero): read as it is");
    cmd.add_option("--rollout", rollout, "The simulated body: plain tracking, assisted (a harness on the root), or the "
                                         "report's search (validate --search); default: the search when the report has one, else plain")
        ->check(CLI::IsMember({"plain", "assisted", "search"}));
    cmd.add_option("--camera", camera, "follow (beside the body), side (the whole path), top, or free")
        ->check(CLI::IsMember({"follow", "side", "top", "free"}))->capture_default_str();
    cmd.add_option("--size", size, "WIDTHxHEIGHT in pixels")->capture_default_str();
    cmd.add_option("--show", show, "Overlays to turn on: body, ghost, source, labels, forces, com, support, trails, limits, all")
        ->delimiter(',');
    cmd.add_option("--hide", hide, "Overlays to turn off (the same names)")->delimiter(',');
    frame.add_to(cmd);
  }

  // Throws motion::Error for the search without a report that has one.
  view::RolloutMode rollout_mode(const view::Figure& target) const {
    if (rollout.empty()) return target.has_search() ? view::RolloutMode::Search : view::RolloutMode::Plain;
    if (rollout == "search" && !target.has_search()) throw motion::Error("--rollout search: give --report, the folder of a validate --search run");
    return rollout == "assisted" ? view::RolloutMode::Assisted : rollout == "search" ? view::RolloutMode::Search : view::RolloutMode::Plain;
  }

  std::pair<int, int> pixels() const {
    int w = 0, h = 0;
    char x = 0;
    if (std::sscanf(size.c_str(), "%d%c%d", &w, &x, &h) != 3 || (x != 'x' && x != 'X') || w < 16 || h < 16 || w > 8192 || h > 8192) {
      throw motion::Error("--size: \"" + size + "\" is not WIDTHxHEIGHT with each side from 16 to 8192 pixels");
    }
    return {w, h};
  }

  view::Overlays overlays() const {
    view::Overlays o;
    auto set = [&o](const std::string& name, bool on) {
      bool* flags[] = {&o.simulated, &o.ghost, &o.source, &o.contact_labels, &o.contact_forces, &o.com, &o.support, &o.trails, &o.limits};
      const char* names[] = {"body", "ghost", "source", "labels", "forces", "com", "support", "trails", "limits"};
      for (int i = 0; i < 9; ++i) {
        if (name == names[i] || name == "all") *flags[i] = on;
      }
      if (name != "all" && std::find(std::begin(names), std::end(names), name) == std::end(names)) {
        throw motion::Error("--show/--hide: \"" + name + "\" is not one of body, ghost, source, labels, forces, com, support, trails, limits, all");
      }
    };
    for (const std::string& s : show) set(s, true);
    for (const std::string& s : hide) set(s, false);
    return o;
  }
};

// `--method`: the input retargeted by `puppetry retarget` beside this binary, into a temp file.
std::string retarget_first(const ShowRequest& r, const std::string& input) {
  if (r.creature.empty()) throw motion::Error("--method: give --creature, the creature to retarget onto");
  const fs::path out = fs::temp_directory_path() / ("puppetry-view-" + std::to_string(::getpid()) + "-" + r.method + ".bvh");
  const int status = run_child({sibling_binary("puppetry"), "retarget", input, "--to", r.creature, "--method", r.method, "-o", out.string()});
  if (status != kExitOk) {
    throw motion::Error("--method " + r.method + ": retargeting " + input + " onto " + r.creature + " failed (exit " +
                        std::to_string(status) + "; its message is above)");
  }
  return out.string();
}

std::unique_ptr<view::Show> make_show(const ShowRequest& r, const std::string& input) {
  std::string target_input = input, source_input = r.source;
  bool canonical = r.canonical;
  if (!r.method.empty()) {
    target_input = retarget_first(r, input);
    source_input = input;
    canonical = true;
  }
  motion::NormaliseReport frame;
  // The retargeted temp file goes whether or not it loads.
  struct Remove {
    std::string path;
    ~Remove() {
      std::error_code ignored;
      if (!path.empty()) fs::remove(path, ignored);
    }
  } temp{r.method.empty() ? "" : target_input};
  validate::Subject target = load_subject(target_input, r.creature, r.frame, canonical, false, frame);
  std::unique_ptr<validate::Subject> source;
  if (!source_input.empty()) {
    motion::NormaliseReport source_frame;
    source = std::make_unique<validate::Subject>(load_subject(source_input, r.source_creature, r.frame, false, true, source_frame));
  }
  view::Findings findings;
  fs::path search_file;
  if (!r.report.empty()) {
    const fs::path p = fs::is_directory(r.report) ? fs::path(r.report) / "report.json" : fs::path(r.report);
    findings = view::read_findings(p.string(), target.motion.frame_time_s);
    if (fs::exists(p.parent_path() / "search_offsets.bin")) search_file = p.parent_path() / "search_offsets.bin";
  } else {
    // Without a report: the kinematic and dynamic checks (a second or less); the rollout is the viewer's own.
    validate::AnalysisOptions ao;
    ao.simulate = false;
    ao.froude_leg_m = target.leg_m;
    findings = view::findings_of(validate::analyse_clip(target.motion, target.spec, target.roles, ao),
                                 "kinematic and dynamic checks; the rollout is live");
  }
  std::string title = input + " on " + target.creature;
  if (!r.method.empty()) title += " (" + r.method + ")";
  if (source) title += ", beside its source";
  auto show = std::make_unique<view::Show>();
  show->stage = view::make_stage(std::move(target), std::move(source), title);
  show->findings = std::move(findings);
  if (!search_file.empty()) {
    int frames = 0;
    validate::SearchOutcome s = validate::read_search_offsets(search_file.string(), &frames);
    view::add_search(*show->stage.target, std::move(s.target_offset_rad), frames, s.nu, search_file.string());
  }
  return show;
}

template <typename Run>
int or_no_render(Run run) {
  try {
    return run();
  } catch (const view::Unavailable& e) {
    std::fprintf(stderr, "puppetry: %s\n", e.what());
    return kExitNoRender;
  }
}

struct ViewCommand {
  ShowRequest show;
  int frames = 0;
  bool quit = false, no_panels = false, no_loop = false;
  double speed = 1;
  std::string screenshot;
};

struct RenderCommand {
  ShowRequest show;
  std::string output;
  double fps = 30, at_s = 0, begin_s = 0, end_s = -1;
  int sheet = 0, columns = 0;
  bool no_label = false;
};

// OUT.png: one moment, or a sheet of them.
void write_still(const view::Show& show, view::RenderOptions ro, const RenderCommand& c, const std::string& out) {
  const view::Figure& t = *show.stage.target;
  view::Image image;
  if (c.sheet > 0) {
    image = view::render_sheet(show.stage, ro, c.sheet, c.columns > 0 ? c.columns : std::min(c.sheet, 4));
  } else {
    const double clip_s = t.frames() * t.frame_time_s();
    if (!(c.at_s >= 0) || c.at_s >= clip_s) {
      throw motion::Error("--at: " + std::to_string(c.at_s) + " s is outside the clip (0 to " + std::to_string(clip_s) + " s)");
    }
    ro.begin_s = c.at_s, ro.end_s = c.at_s + 1e-3, ro.fps = 1000;
    view::render_frames(show.stage, ro, [&](int, const view::Image& i) { return image = i, false; });
  }
  view::write_png(out, image);
  std::fprintf(stderr, "render: %s (%dx%d)\n", out.c_str(), image.width, image.height);
}

// DIR/ (a PNG a frame) or OUT.mp4, with progress every tenth.
void render_sequence(const view::Show& show, const view::RenderOptions& ro, const std::string& out, bool to_dir) {
  const view::Figure& t = *show.stage.target;
  const double clip_s = t.frames() * t.frame_time_s();
  const double end_s = ro.end_s < 0 ? clip_s : std::min(ro.end_s, clip_s);
  const double fps = ro.fps > 0 ? ro.fps : 1 / t.frame_time_s();
  const int expected = std::max(1, static_cast<int>(std::ceil((end_s - ro.begin_s) * fps - 1e-9)));
  std::unique_ptr<view::Mp4Writer> mp4;
  if (to_dir) fs::create_directories(out);
  else mp4 = std::make_unique<view::Mp4Writer>(out, ro.width, ro.height, fps);
  const auto start = std::chrono::steady_clock::now();
  int last_tenth = -1;
  const int drawn = view::render_frames(show.stage, ro, [&](int i, const view::Image& image) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", i);
    if (mp4) mp4->add(image);
    else view::write_png((fs::path(out) / name).string(), image);
    const int tenth = 10 * (i + 1) / expected;
    if (tenth != last_tenth) std::fprintf(stderr, "render: %d/%d frames\n", i + 1, expected), last_tenth = tenth;
    return true;
  });
  if (mp4) mp4->finish();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::fprintf(stderr, "render: %d frames of %dx%d to %s in %.2f s (%.1f frames/s)\n", drawn, ro.width, ro.height, out.c_str(), seconds,
               drawn / std::max(seconds, 1e-9));
}

}  // namespace

Runner add_view_command(CLI::App& app) {
  auto o = std::make_shared<ViewCommand>();
  CLI::App* cmd = app.add_subcommand("view", "Watch a clip on its creature's body, simulated, with its ghost, source and findings");
  o->show.add_to(*cmd, "1280x720");
  cmd->add_option("--frames", o->frames, "Draw this many frames (with --quit: then close)");
  cmd->add_flag("--quit", o->quit, "Close after --frames (for scripts and tests)")->needs("--frames");
  cmd->add_option("--speed", o->speed, "Playback speed, × real time")->check(CLI::Range(1.0 / 16, 8.0))->capture_default_str();
  cmd->add_flag("--no-loop", o->no_loop, "Stop at the end instead of looping");
  cmd->add_flag("--no-panels", o->no_panels, "The scene alone, without the panels and the timeline (H toggles them)");
  cmd->add_option("--screenshot", o->screenshot, "On closing, write the window's last frame here (PNG)");
  return [o]() {
    return or_no_render([&] {
      const auto [w, h] = o->show.pixels();
      view::ViewerOptions vo;
      vo.width = w, vo.height = h;
      vo.quit_after_frames = o->quit ? o->frames : 0;
      vo.speed = o->speed;
      vo.loop = !o->no_loop;
      vo.panels = !o->no_panels;
      vo.camera = view::camera_mode_of(o->show.camera);
      vo.overlays = o->show.overlays();
      vo.screenshot = o->screenshot;
      ShowRequest dropped = o->show;  // a dropped file: its own body, no source or report
      dropped.source.clear(), dropped.report.clear(), dropped.method.clear(), dropped.creature.clear(), dropped.canonical = false;
      vo.open = [dropped](const std::string& path) { return make_show(dropped, path); };
      std::unique_ptr<view::Show> show = make_show(o->show, o->show.input);
      vo.rollout = o->show.rollout_mode(*show->stage.target);
      const view::ViewerSummary s = view::run_viewer(std::move(show), vo);
      std::fprintf(stderr, "view: %d frames in %.2f s (%.1f frames/s) at %dx%d on %s; simulated %d clip frames at %.0f steps/s%s\n",
                   s.frames_drawn, s.seconds, s.frames_per_second, w, h, s.gl.c_str(), s.clip_frames_simulated,
                   s.simulation_steps_per_second, s.kept_real_time ? ", in real time" : ", behind real time");
      return kExitOk;
    });
  };
}

Runner add_render_command(CLI::App& app) {
  auto o = std::make_shared<RenderCommand>();
  CLI::App* cmd = app.add_subcommand("render", "Draw the view offscreen (no display needed): a PNG, a contact sheet, frames or an mp4");
  o->show.add_to(*cmd, "640x480");
  cmd->add_option("-o,--output", o->output, "OUT.png (one frame, or a sheet with --sheet), DIR/ (every frame) or OUT.mp4 (ffmpeg)")
      ->required();
  cmd->add_option("--fps", o->fps, "Frames per second of DIR/ and mp4 output; 0: the clip's own")->capture_default_str();
  cmd->add_option("--at", o->at_s, "OUT.png: the moment to draw, in seconds")->capture_default_str();
  cmd->add_option("--begin", o->begin_s, "DIR/ and mp4: from this many seconds in")->capture_default_str();
  cmd->add_option("--end", o->end_s, "DIR/ and mp4: up to this many seconds in (default: the end)");
  cmd->add_option("--sheet", o->sheet, "OUT.png: a contact sheet of this many moments spread over the clip");
  cmd->add_option("--columns", o->columns, "Columns of the sheet (default: up to 4)");
  cmd->add_flag("--no-label", o->no_label, "No time in the frames' corner");
  return [o]() {
    return or_no_render([&] {
      const auto [w, h] = o->show.pixels();
      view::RenderOptions ro;
      ro.width = w, ro.height = h;
      ro.fps = o->fps;
      ro.camera = view::camera_mode_of(o->show.camera);
      ro.overlays = o->show.overlays();
      ro.label = !o->no_label;
      const std::string& out = o->output;
      const bool to_dir = !out.empty() && (out.back() == '/' || fs::is_directory(out));
      const std::string ext = fs::path(out).extension().string();
      if (!to_dir && ext != ".png" && ext != ".mp4") throw motion::Error("-o: " + out + " is not OUT.png, OUT.mp4 or a folder DIR/");
      if (o->sheet != 0 && ext != ".png") throw motion::Error("--sheet: write the sheet to a .png");
      std::string why;
      ro.begin_s = o->begin_s, ro.end_s = o->end_s;
      if (!ro.Validate(&why)) throw motion::Error(why);
      const std::unique_ptr<view::Show> show = make_show(o->show, o->show.input);
      ro.rollout = o->show.rollout_mode(*show->stage.target);
      view::OffscreenGl gl;
      if (to_dir || ext == ".mp4") render_sequence(*show, ro, out, to_dir);
      else write_still(*show, ro, *o, out);
      std::fprintf(stderr, "render: drawn with %s\n", gl.description().c_str());
      return kExitOk;
    });
  };
}

}  // namespace puppetry::app
