#include <cstdlib>
#include "motion/bvh.h"
#include "motion/error.h"
#include "motion/normalise.h"
#include "models/creature.h"
#include "models/gait.h"
#include "commands.h"

namespace puppetry::app {

namespace {
// builtin:CREATURE-GAIT, 6 s of a procedural gait; builtin:walk is the human walk.
std::string builtin_name(const std::string& spec) { return spec == "builtin:walk" ? "human-walk" : spec.substr(8); }
}  // namespace

std::string builtin_creature(const std::string& spec) {
  if (spec.rfind("builtin:", 0) != 0) return "";
  const std::string name = builtin_name(spec);
  return name.substr(0, name.find('-'));
}

motion::Motion load_input(const std::string& spec) {
  if (spec.rfind("builtin:", 0) == 0) {
    const std::string name = builtin_name(spec);
    const size_t dash = name.find('-');
    if (dash == std::string::npos) throw motion::Error("unknown built-in motion '" + spec + "' (" + builtin_help() + ")");
    models::GaitOptions o;
    o.gait = name.substr(dash + 1);
    o.seconds = 6;
    try {
      return models::generate_gait(models::load_creature(name.substr(0, dash)), o).motion;
    } catch (const motion::Error& e) {
      throw motion::Error(spec + ": " + e.what());
    }
  }
  return motion::read_bvh(spec);
}

motion::Motion load_canonical(const std::string& spec, const FrameOptions& frame, motion::NormaliseReport* report) {
  motion::Motion m = load_input(spec);
  if (!builtin_creature(spec).empty()) {
    if (report) *report = {};
    return m;
  }
  return motion::normalise(m, frame.normalise_options(), report);
}

std::string builtin_help() {
  return "built-in: builtin:CREATURE-GAIT, 6 s of a procedural gait, e.g. builtin:human-walk, builtin:dog-trot, "
         "builtin:hexapod-tripod (builtin:walk = builtin:human-walk)";
}

void FrameOptions::add_to(CLI::App& command) {
  command.add_option("--unit", unit, "Length unit of the file: m, cm, mm, inch, cmu (default: detected)");
  command.add_option("--up", up, "Up axis of the file: x, y, z, optionally signed (default: detected)");
  command.add_option("--floor", floor,
                     "Where the floor is: detect (from the clip's lowest points; a tilt of up to 3° its still feet show is levelled), file (the file's own zero: retargeted "
                     "outputs, game-engine clips) or a height in the file's unit")->capture_default_str();
}

motion::NormaliseOptions FrameOptions::normalise_options() const {
  motion::NormaliseOptions o;
  if (!unit.empty()) o.unit = motion::parse_unit(unit);
  if (!up.empty()) o.up = motion::UpAxis::parse(up);
  o.floor = motion::Floor::parse(floor);
  return o;
}

std::string models_dir(const std::string& given) {
  if (!given.empty()) return given;
  const char* env = std::getenv("PUPPETRY_MODELS");
  return env && *env ? env : "models";
}

}  // namespace puppetry::app
