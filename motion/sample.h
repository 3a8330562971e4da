// A built-in sample: a small biped walking, so every command works on a machine with no data.
#pragma once
#include "motion/motion.h"

namespace puppetry::motion {

struct SampleWalkOptions {
  double seconds = 4;
  double fps = 60;
  double speed_m_s = 1.0;
  double stride_hz = 0.9;     // strides (two steps) per second
  double duty_factor = 0.6;   // fraction of a stride each foot is planted
};

// A 1.7 m, 21-joint biped (meters, Y-up, facing +Z) walking straight ahead. Legs follow planted
// foot targets through analytic two-bone IK, so planted feet do not slide.
Motion sample_walk(const SampleWalkOptions& options = {});

}  // namespace puppetry::motion
