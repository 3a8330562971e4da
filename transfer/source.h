// A source clip made ready for any method: its leading jump frames cut (CMU's synthetic T-pose),
// its roles, and its body standing.
#pragma once
#include <string>

#include "motion/motion.h"
#include "transfer/body.h"

namespace puppetry::transfer {

struct Source {
  motion::Motion motion;   // canonical, from the first frame after a leading jump
  Body body;
  int dropped_frames = 0;
  bool root_motion_added = false;  // an in-place clip was given the travel its feet push for
};

// An in-place clip (a game loop: it steps but its root stays put, its feet sliding back under it)
// given the root motion its stance feet imply: the body moves, at one velocity over the loop, as far
// as its stances slide back (each stance a run of frames near its foot's floor, by height: sliding
// feet are never still). Returns the clip
// unchanged (and false in `added`) when it travels already or does not step.
motion::Motion add_root_motion(const motion::Motion& motion, const motion::Roles& roles, double leg_m, bool* added = nullptr);

// `canonical` as normalise() leaves it; `name` names it in errors. `creature` (a built-in name or
// body plan) gives the roles and leg length of a procedural clip; otherwise roles are detected,
// with `roles_file` overriding. Throws motion::Error when no feet are found.
Source prepare_source(const motion::Motion& canonical, const std::string& name, const std::string& roles_file = "",
                      const std::string& creature = "");

}  // namespace puppetry::transfer
