// The discrimination set: known defects made from clean clips, each with the metrics that should
// name it. Tests check each is caught; bench/bench_witness measures how well the verdict separates
// clean from broken (the area under its ROC curve).
#pragma once
#include <string>
#include <vector>

#include "motion/motion.h"
#include "motion/roles.h"

namespace puppetry::validate {

enum class Corruption {
  TooFast,        // played 2.5 times too fast
  RootSliding,    // the whole body sways 0.3·leg back and forth at 1 Hz while the feet step
  Sinking,        // 6 cm into the floor
  Floating,       // 10 cm above it
  Jitter,         // 5 mm of noise on the root every frame
  PastJointLimit, // the first foot's knee bent 120° backwards (n/a for a body without joint ranges)
  HeldUp,         // the middle 40 % raised 0.25·leg (ramped over 0.25 s): held up with nothing under it
  SlowJump,       // a 1.2 s jump of 0.5·leg in the middle: rising and falling far slower than gravity
};

struct CorruptionKind {
  Corruption kind;
  const char* name;
  std::vector<std::string> caught_by;  // the metrics that name it; one of them must not pass
};
const std::vector<CorruptionKind>& corruption_kinds();

// `motion` with its root raised `height_m` (negative: lowered) over frames [first, end), eased in
// and out over `ramp_s`: a floor wrong over part of a clip, or a body held up.
motion::Motion raise_span(const motion::Motion& motion, int first, int end, double height_m, double ramp_s);

// `clean` canonical with its roles (one foot per foot of its body); `leg_m` its hip height.
motion::Motion corrupt(const motion::Motion& clean, const motion::Roles& roles, double leg_m, Corruption kind);

}  // namespace puppetry::validate
