#include "motion/bvh.h"
#include "motion/error.h"
#include "motion/sample.h"
#include "commands.h"

namespace puppetry::app {

motion::Motion load_input(const std::string& spec) {
  if (spec.rfind("builtin:", 0) == 0) {
    if (spec == "builtin:walk") return motion::sample_walk();
    throw motion::Error("unknown built-in motion '" + spec + "' (" + builtin_help() + ")");
  }
  return motion::read_bvh(spec);
}

std::string builtin_help() { return "built-in: builtin:walk, a 1.7 m biped walking for 4 s"; }

void FrameOptions::add_to(CLI::App& command) {
  command.add_option("--unit", unit, "Length unit of the file: m, cm, mm, inch, cmu (default: detected)");
  command.add_option("--up", up, "Up axis of the file: x, y, z, optionally signed (default: detected)");
}

motion::NormaliseOptions FrameOptions::normalise_options() const {
  motion::NormaliseOptions o;
  if (!unit.empty()) o.unit = motion::parse_unit(unit);
  if (!up.empty()) o.up = motion::UpAxis::parse(up);
  return o;
}

}  // namespace puppetry::app
