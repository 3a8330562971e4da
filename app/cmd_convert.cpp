// puppetry convert IN -o OUT: edits in a fixed order, then BVH or a CSV of world positions.
#include <cstdio>
#include <memory>

#include "commands.h"
#include "motion/bvh.h"
#include "motion/edit.h"
#include "motion/error.h"
#include "motion/file_io.h"
#include "motion/positions_csv.h"

namespace puppetry::app {

namespace {

using namespace puppetry::motion;

struct ConvertOptions {
  std::string input, output, crop;
  FrameOptions frame;
  double fps = 0, rotate_deg = 0;
  bool mirror = false, normalise = false;
  std::vector<std::string> remove;
};

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// "A:B", "A:" or ":B" in frames of the input; B is exclusive.
std::pair<int, int> parse_crop(const std::string& text, int frames) {
  const size_t colon = text.find(':');
  if (colon == std::string::npos) throw Error("--crop '" + text + "': expected A:B (frames, B exclusive)");
  auto number = [&](const std::string& s, int fallback) {
    if (s.empty()) return fallback;
    size_t used = 0;
    int v = 0;
    try {
      v = std::stoi(s, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != s.size()) throw Error("--crop '" + text + "': '" + s + "' is not a frame number");
    return v;
  };
  return {number(text.substr(0, colon), 0), number(text.substr(colon + 1), frames)};
}

int run(const ConvertOptions& o) {
  const bool csv = ends_with(o.output, ".csv");
  if (!csv && !ends_with(o.output, ".bvh")) throw Error("-o " + o.output + ": the output must end in .bvh or .csv");
  Motion m = load_input(o.input);
  if (!o.remove.empty()) m = remove_joints(m, o.remove);
  if (!o.crop.empty()) {
    const auto [a, b] = parse_crop(o.crop, m.frame_count());
    m = crop(m, a, b);
  }
  if (o.normalise || csv) {
    NormaliseReport r;
    m = normalise(m, o.frame.normalise_options(), &r);
    std::fprintf(stderr, "normalised: %s (%s), up %s (%s), ground offset %+.4f m\n", unit_name(r.unit),
                 r.unit_reason.c_str(), r.up.name().c_str(), r.up_reason.c_str(), r.ground_offset_m);
  }
  if (o.fps != 0) m = resample(m, o.fps);
  if (o.mirror) {
    const std::vector<int> map = mirror_map_from_names(m.skeleton);
    bool paired = false;
    for (int j = 0; j < m.joint_count(); ++j) paired |= map[j] != j;
    if (!paired) throw Error(o.input + ": --mirror found no left/right joint pairs in the names");
    m = mirror(m, map, lateral_axis(m.skeleton, map));
  }
  if (o.rotate_deg != 0) m = rotate_about_up(m, o.rotate_deg * kDegToRad);
  if (csv) write_file_atomic(o.output, format_positions_csv(m));
  else write_bvh(m, o.output);
  return kExitOk;
}

}  // namespace

Runner add_convert_command(CLI::App& app) {
  auto o = std::make_shared<ConvertOptions>();
  CLI::App* cmd = app.add_subcommand(
      "convert",
      "Edit a motion and write BVH, or (-o X.csv) the world position of every joint and end site per frame in "
      "meters, canonical frame. Edits apply in this order: remove joints, crop, normalise, fps, mirror, rotate.");
  cmd->add_option("input", o->input, "BVH file, or " + builtin_help())->required();
  cmd->add_option("-o,--output", o->output, "Output .bvh or .csv (columns frame,joint,x,y,z)")->required();
  cmd->add_option("--remove-joints", o->remove, "Joints to remove; their transforms fold into their children")
      ->delimiter(',');
  cmd->add_option("--crop", o->crop, "Keep frames A:B of the input (B exclusive; A: or :B)");
  cmd->add_flag("--normalise,--normalize", o->normalise, "Bring to meters, Y-up, on the floor (always on for CSV)");
  o->frame.add_to(*cmd);
  cmd->add_option("--fps", o->fps, "Resample to this frame rate")->check(CLI::PositiveNumber);
  cmd->add_flag("--mirror", o->mirror, "Mirror left and right (pairs found from joint names)");
  cmd->add_option("--rotate", o->rotate_deg, "Rotate about the vertical axis by DEG degrees")->check(CLI::Number);
  return [o] { return run(*o); };
}

}  // namespace puppetry::app
