// The reference a rollout tracks, moved over its feet: where a creature standing on three or more
// feet has its zero-moment point outside the polygon of those feet, the root is shifted sideways
// (smoothly) until it lies inside, and the legs are turned so the feet stay where the clip has them.
// A derived body's mass is a guess from capsules: the MANN dog standing still in D1_001 has its
// guessed centre of mass 1.3 cm outside the thin polygon of its paws, so a servo holding the
// captured pose tipped it over in 0.8 s, though the real dog stood. A biped, never on three feet,
// is left as it is: it balances by stepping, not by leaning over a polygon it does not have.
#pragma once
#include <vector>

#include "motion/contacts.h"
#include "motion/motion.h"
#include "sim/dynamics.h"

namespace puppetry::sim {

struct SupportShiftOptions {
  int min_feet = 3;              // frames with fewer feet down are not shifted themselves
  double margin_legs = 0.05;     // how far inside the polygon the zero-moment point is put, × leg length
  double smooth_s = 0.25;        // half-width of the moving mean over the shifts (the body leans early, as animals do)
  double max_shift_legs = 0.15;  // no frame is shifted further: a pose far off its feet stays far off
  int threads = 1;               // for the legs' IK; the result does not depend on it
};

struct SupportShift {
  motion::Motion motion;                  // the shifted reference (the input where nothing needed it)
  std::vector<motion::Vec3> root_shift_m; // per frame, canonical (Y-up) world
  double largest_shift_m = 0;
  int shifted_frames = 0;                 // frames whose root moved at all
};

// `labels` and `id` are those of `motion` (sim::inverse_dynamics with them); `leg_m` scales the
// margin and the cap. Throws Error when the labels or the trace are not of the motion.
SupportShift shift_over_support(const motion::Motion& motion, const motion::ContactLabels& labels, const InverseDynamicsTrace& id,
                                double leg_m, const SupportShiftOptions& options = {});

}  // namespace puppetry::sim
