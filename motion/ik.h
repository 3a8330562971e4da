// Whole-skeleton inverse kinematics: each frame's pose nearest the one it holds whose chosen
// joints reach their targets. Any skeleton, any number of targets; the joints between them
// share the turning, so a spine bends toward a head and two paws at once, where chain-by-chain
// IK would leave the spine as it was and bend only the neck and the legs.
//
// Per frame, Levenberg-Marquardt on  Σ (w_p · miss_m)² + Σ (w_r · turn_rad)²,  where a movable joint's
// local rotation is its given one followed by a turn (rotation vector, radians) in its own frame.
// The turn term keeps the problem well posed (a chain with more joints than a target constrains)
// and keeps what the targets do not decide (twist, the bend of an unreached limb) as it was.
#pragma once
#include <vector>

#include "motion/motion.h"

namespace puppetry::motion {

// The points that have targets and where they should be, in world metres, for every frame:
// positions_m[frame * joints.size() + i] is joints[i]'s. Points are numbered as FK's: joints, then
// end sites (joint_count() + e), so a sole that is an end site (a hexapod's tibia tip) can be placed.
struct IkTargets {
  std::vector<int> joints;
  std::vector<Vec3> positions_m;
};

struct IkOptions {
  double position_weight_per_m = 10;    // w_p
  double rotation_weight_per_rad = 0.1; // w_r: the smaller, the more freely joints turn to reach
  int max_iterations = 10;              // per frame
  double step_tolerance_rad = 1e-4;     // a frame stops once no joint turns more than this in a step
  int threads = 0;                      // frames are shared among this many (0: every core); the result is the same
  // Per joint, whether it may turn; empty: every joint but the root (the root's rotation is
  // then the caller's to set, as its position is).
  std::vector<bool> movable;
  // Per joint (empty, or one per joint): the range of its turn about each of its local axes
  // (x, y, z), read as the Euler angles of its channel order, as MuJoCo's hinges read them. Every
  // step is projected into them; a joint whose ranges are whole circles is left free.
  struct Range {
    std::array<double, 3> lo_rad{-kPi, -kPi, -kPi}, hi_rad{kPi, kPi, kPi};
  };
  std::vector<Range> ranges;
};

struct IkSummary {
  int frames = 0;
  long long iterations = 0;  // over all frames
  double mean_miss_m = 0;    // over every target and frame, after solving
  double max_miss_m = 0;
};

// Throws Error naming the field: weights not positive and finite, no iterations, a movable mask
// of the wrong size, a target joint out of range or twice, positions of the wrong count or not finite.
void validate_ik(const Motion& motion, const IkTargets& targets, const IkOptions& options);

// Turns the movable joints of every frame of `motion` toward the targets (validate_ik first).
// Frames are solved independently, each starting from the pose it holds, so the result is as
// smooth as the input poses and the targets are.
IkSummary solve_ik(Motion& motion, const IkTargets& targets, const IkOptions& options = {});

}  // namespace puppetry::motion
