// The bodies a retarget moves between: a skeleton whose zero pose stands at rest facing +Z on the
// floor, its roles and its Froude scale. A target is a built-in creature, a body plan or a BVH
// file of the species (its frame with the most feet down becomes the rest pose).
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "models/creature.h"
#include "motion/fk.h"
#include "motion/ik.h"
#include "motion/motion.h"
#include "motion/roles.h"

namespace puppetry::transfer {

struct Body {
  std::string name;            // the creature's name or the file's stem
  motion::Skeleton skeleton;   // meters, Y-up; zero pose standing, facing +Z, lowest point on y = 0
  motion::Roles roles;
  double leg_length_m = 0;     // the Froude scale: a creature's rest hip height (hip_height_m), a clip's clip_hip_height_m
  std::optional<models::Creature> creature;  // built-in and body-plan bodies: what the gait method drives
  // Per foot (roles.feet() order), the point a foot stands on: a body plan's sole (a hexapod's
  // tibia tip, an end site), else the foot joint itself. FK numbering: joints, then end sites.
  std::vector<int> soles;
  // Per joint, the body plan's joint ranges for the IK (empty without a plan: no limits known).
  std::vector<motion::IkOptions::Range> joint_ranges;
};

// Yaw (radians about +Y, 0 facing +Z) of a pose: the mean root of the left limbs minus that of the
// right ones is the body's left; forward is left × up. `positions` as FK's points. nullopt when the
// roles have no sided limbs or they stand on one vertical line.
std::optional<double> facing_yaw_rad(const motion::Skeleton& skeleton, const motion::Roles& roles,
                                     const motion::Vec3* positions);

// Mean height over the floor of where each foot's limb leaves the trunk, in the standing rest
// pose: the creatures' Froude scale.
double hip_height_m(const motion::Skeleton& standing, const motion::Roles& roles);

// The same read off a clip: the 90th percentile over its frames of that mean height above the
// clip's floor, never below the standing pose's. The frame with the most feet down is a double
// support (a walking human's hips 15 % low) or a dog sitting on all four paws; high in the clip
// the hips stand.
double clip_hip_height_m(const motion::Motion& standing, const motion::Roles& roles);

// A clip that never stands (sitting, lying or crouching all through: its hips high in the clip below
// 70 % of its legs' length) shows no standing height; standing legs hold the hips at 0.8–1.03 of their
// length in every rig here (built-in, CMU, MANN, Mesh2Motion), so it stands at 0.9 of it. How far
// below that such a clip's hips stay high in it; 0 for a clip that stands.
double never_standing_deficit_m(const motion::Motion& motion, const motion::Roles& roles, const motion::Poses& poses);

// A canonical clip on its standing skeleton: its frame with the most feet down (the first such)
// becomes the zero pose, turned to face +Z, standing at the origin on the floor; the world motion
// is unchanged.
motion::Motion on_standing_skeleton(const motion::Motion& motion, const motion::Roles& roles);

// A body from a built-in creature name, a body plan (.toml) or a BVH file. `roles_file` overrides
// the detected roles of a BVH body. Throws motion::Error naming the input.
Body load_body(const std::string& spec, const std::string& roles_file = "");

// The body of a clip that already stands on its standing skeleton (on_standing_skeleton's).
Body body_of_standing(const motion::Motion& standing, const motion::Roles& roles, const std::string& name);

// The body of a canonical clip (its own skeleton, standing), with `roles` already detected.
Body body_of_clip(const motion::Motion& motion, const motion::Roles& roles, const std::string& name);

}  // namespace puppetry::transfer
