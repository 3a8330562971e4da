// What latent transfer trains on and reads: procedural pairs of two creatures in step (same gait
// class and Froude number, the source played at the target's pace so frame t is the same phase in
// both), and each source's conditioning (gait phase, stepping, Froude number) per latent frame.
#pragma once
#include <torch/torch.h>

#include <cstdint>
#include <string>
#include <vector>

#include "models/creature.h"
#include "models/gait.h"
#include "motion/motion.h"
#include "motion/roles.h"

namespace puppetry::retarget {

struct PairedClip {
  std::string name;                // "walk_fr0.20_yaw25_s1"
  motion::Motion source, target;   // the same frames at the same rate
  // A real source clip: its target is the kinematic method's carry of it, whose poses are not a
  // truth; only its footfalls (the source's timing) and its root's travel are trained on.
  bool real = false;
};

struct ProceduralPairOptions {
  std::vector<uint64_t> seeds = {1, 2, 3};
  std::vector<double> yaw_rates_deg_s = {0, 25, -40};  // the source's; the target turns as much per stride
  double seconds = 8;                                  // the source's, before it is paced
  double fps = 30;
  // false: the thesis's pairs, each clip made on its own (the target at its own pace and another
  // phase), so frame t of one is not frame t of the other.
  bool aligned = true;
  void validate() const;  // throws motion::Error
};

// The Froude numbers every stepping gait of a body kind is made at (a grid that avoids
// eval-retarget's held-out 0.22 and 0.5).
std::vector<double> training_froudes(const models::GaitSpec& gait);

// Every stepping gait of the source at its training Froude numbers, turning at each yaw rate, and
// each standing gait, for every seed; the target's gait is the one part 1's methods choose for that
// Froude number (transfer::gait_for). Some clips start and stop. `progress` may be empty.
std::vector<PairedClip> procedural_pairs(const models::Creature& source, const models::Creature& target,
                                         const ProceduralPairOptions& options);

// Per frame of a clip (canonical, at its own rate): [sin φ, cos φ, stepping, log(Fr + 0.01)], φ the
// stride phase of its first foot, Fr its local Froude number from the smoothed path speed.
torch::Tensor frame_condition(const motion::Motion& motion, const motion::Roles& roles, double leg_length_m);

// Frame conditioning [4, F] (F a multiple of `frames_per_latent`) → per latent frame [C, F / n]:
// the phase at each frame it covers, its middle frame's stepping, its mean log Froude number.
torch::Tensor latent_condition(const torch::Tensor& frame_condition, int frames_per_latent);

}  // namespace puppetry::retarget
