// Foot locking ("speed planting"): each foot's goal held where it touched down for as long as it is
// down, let go smoothly after lift-off, then the whole-skeleton IK (motion/ik.h) to reach the goals.
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include "motion/ik.h"
#include "motion/motion.h"
#include "transfer/body.h"

namespace puppetry::transfer {

struct FootGoals {
  std::vector<int> feet;               // joints
  std::vector<int> soles;              // per foot, the point its goal places (FK numbering: a joint, or joints + end site)
  int frames = 0;
  std::vector<motion::Vec3> goal_m;    // [frame * feet + foot], world
  std::vector<uint8_t> contact;        // [foot * frames + frame], 1 down
  std::vector<double> ground_height_m; // per foot: its sole's height when standing on the floor
  motion::Vec3& at(int frame, int foot) { return goal_m[static_cast<size_t>(frame) * feet.size() + foot]; }
  bool down(int foot, int frame) const { return contact[static_cast<size_t>(foot) * frames + frame] != 0; }
};

// Goals from a motion's own contact labels: each foot's sole where the motion has it, on `body`
// (its feet, soles and their standing heights).
FootGoals own_contact_goals(const motion::Motion& motion, const Body& body);

// Each foot whose sole is its own joint holds its world orientation from touchdown through a
// stance, so its toes do not skate while its joint is locked, and eases over `release` frames
// after lift-off to `swing_world(joint, frame)` (its world orientation when swinging; empty: the
// motion's own). A sole below the foot joint (an end site) is the IK's to place: left as it is.
using SwingOrientation = std::function<motion::Quat(int joint, int frame)>;
void hold_stance_orientations(motion::Motion& motion, const Body& body, const FootGoals& goals, int release,
                              const SwingOrientation& swing_world = {});

// Holds every contact span's goal at its first frame's, on the ground; over `release_frames`
// after lift-off the goal eases from the held point back to its own path. Returns the span count.
int lock_stances(FootGoals& goals, int release_frames);

// Where a foot's goal is beyond its leg's reach (97 % of it, the sole's end site included) from
// where the limb leaves the trunk, the body sinks until it is not, by a fifth of the leg at most
// (a goal beyond reach sideways is not reached by crouching), as the gait generator does; the
// sinking is a moving maximum over ±`half_window` frames, smoothed, so it never jerks.
void lower_to_reach(motion::Motion& motion, const FootGoals& goals, int half_window);

struct ReachOptions {
  int iterations = 10;
  int threads = 1;
  double position_weight_per_height = 20;  // against the IK's 0.1 per radian of turning
  std::vector<motion::IkOptions::Range> ranges;  // the body's joint ranges (empty: none)
};

// Turns the joints of each foot's limb (motion::Skeleton::limb_chain) toward the goals; the trunk
// keeps its pose, so the legs, not the spine, take up what the goals ask (a whole-body solve bent
// a dog's spine toward its forepaws frame by frame and doubled the clip's jitter).
motion::IkSummary reach_goals(motion::Motion& motion, const FootGoals& goals, const ReachOptions& options);

}  // namespace puppetry::transfer
