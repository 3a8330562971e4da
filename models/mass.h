// Segment masses from a body plan: each joint carries capsules of its radius along its bones
// (to child joints and end sites), scaled so the whole body weighs the plan's mass.
#pragma once
#include <vector>

#include "models/creature.h"
#include "motion/fk.h"

namespace puppetry::models {

struct MassModel {
  double total_kg = 0;
  std::vector<double> mass_kg;           // per joint
  std::vector<motion::Vec3> local_com;   // per joint, in the joint's frame
};
MassModel mass_model(const Creature& creature);

// World centre of mass of one frame of `poses` (forward_kinematics of a motion of this creature).
motion::Vec3 center_of_mass(const MassModel& model, const motion::Poses& poses, int frame);
// Same, from world joint positions and rotations (one per joint).
motion::Vec3 center_of_mass(const MassModel& model, const motion::Vec3* positions, const motion::Quat* rotations);

}  // namespace puppetry::models
