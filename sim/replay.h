// Kinematic replay: a motion's poses set on the MuJoCo model frame by frame, collisions only, to
// measure contacts and penetration against the real collision shapes.
#pragma once
#include <cstdint>
#include <vector>

#include "motion/contacts.h"
#include "sim/model.h"

namespace puppetry::sim {

struct ReplayTrace {
  int frames = 0, feet = 0;
  double frame_time_s = 0;
  std::vector<double> penetration_m;    // per frame: deepest any geom is in the floor (0 when none)
  std::vector<int> deepest_body;        // per frame: the skeleton joint whose geom that is (-1: none)
  std::vector<double> sole_height_m;    // [frame * feet + foot]: height of the sole site above the floor
  std::vector<double> sole_x_m, sole_y_m;  // [frame * feet + foot]: the sole site on the floor plane (MuJoCo x, y)
  std::vector<uint8_t> sole_touch;      // [frame * feet + foot]: the sole geom touches the floor
  std::vector<uint8_t> other_touch;     // per frame: a geom other than a sole touches the floor
  int limited_hinges = 0;               // hinges with a range in the model
  std::vector<double> limit_excess_rad; // per frame: furthest any hinge is beyond its range (0 within)
  std::vector<int> limit_joint;         // per frame: the skeleton joint of that hinge (-1: none)
};

// `motion` must be of the creature's skeleton, canonical (meters, Y-up).
ReplayTrace kinematic_replay(const Creature& creature, const motion::Motion& motion);

// `labels` with every foot whose sole is within `height_m` of the floor counted as down: what a
// controller may stand on. The labeller leaves out a paw that pivots or slides on the floor in a
// turn, and a controller that lifts it then has one leg fewer than the motion leans on.
motion::ContactLabels support_labels(const motion::ContactLabels& labels, const ReplayTrace& replay, double height_m);

}  // namespace puppetry::sim
