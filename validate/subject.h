// What a validation judges: a clip in the canonical frame with its body, the named creature's or
// one derived from the clip itself.
#pragma once
#include <string>

#include "models/creature.h"
#include "models/mjcf.h"
#include "motion/motion.h"
#include "motion/roles.h"

namespace puppetry::validate {

struct Subject {
  motion::Motion motion;    // canonical (meters, Y-up), leading jump frames cut off
  int dropped_frames = 0;   // leading frames cut off by a jump (CMU's synthetic T-pose)
  motion::Roles roles;
  models::BodySpec spec;
  std::string creature;     // the creature's name, or how the body was derived
  double leg_m = 0;         // the Froude scale
};

// `motion` is canonical; `creature` names a built-in or a body plan (.toml), or is empty to derive
// the body from the clip, resting in its frame with the most feet down (BVH rest poses are often
// not standing poses). `name` labels a derived body. `as_source`: an in-place clip (a game loop)
// is given the root motion its feet push for, as retarget gives it, so a target's speed is
// compared with the speed the source implies. Throws motion::Error when no feet are found.
Subject subject_of(motion::Motion motion, const std::string& creature, const std::string& name, bool as_source = false);

}  // namespace puppetry::validate
