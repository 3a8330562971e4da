// Analytic leg IK: a foot target in, the three leg joints' local rotations out.
// Bones keep their rest twist about a bend plane, so the same rest skeleton always gives the same
// leg shape for the same target (no flips, no drift).
#pragma once
#include <array>

#include "models/creature.h"
#include "motion/quat.h"

namespace puppetry::models {

using motion::Quat;
using motion::Vec3;

struct TwoBoneSolution {
  Vec3 knee, end;       // world positions; `end` differs from the target when out of reach
  bool reached = true;
};
// The middle joint of a two-bone chain from `root` to `target` with bone lengths `a` and `b`,
// bending toward `bend_hint`; the reach is clamped to `max_extension` × (a + b).
TwoBoneSolution solve_two_bone(const Vec3& root, const Vec3& target, double a, double b, const Vec3& bend_hint,
                               double max_extension);

// The rotation taking `rest_dir` to `dir` and the plane normal `rest_normal` to `normal`.
Quat aim(const Vec3& rest_dir, const Vec3& rest_normal, const Vec3& dir, const Vec3& normal);

// Rest geometry of one leg, taken once from the creature. Rest rotations are identity, so rest
// directions are world directions in the body's rest frame.
struct LegRig {
  LegIk ik = LegIk::TwoBone;
  std::array<int, 3> joints{};
  // Rest vectors joint0→joint1, joint1→joint2, joint2→tip (zero for two-bone). Eigen leaves
  // vectors uninitialised unless told.
  std::array<Vec3, 3> bone{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  Bend bend = Bend::Forward;
  Vec3 rest_tip_from_hip = Vec3::Zero();
  double max_extension = 0.97;
};
LegRig make_leg_rig(const Creature& creature, int leg);

struct LegSolveInput {
  Quat parent_world;        // world rotation of joint0's parent
  Vec3 hip = Vec3::Zero();  // world position of joint0
  Vec3 target = Vec3::Zero();  // world position for the tip (two-bone: the ankle)
  Quat body_world;          // world rotation of the body, which carries the bend direction
  Quat foot_world;          // two-bone: world rotation of the ankle (its foot is rigid)
  // Pantograph: blend the third segment from parallel-to-the-first (0) toward `distal_dir` (1).
  double distal_blend = 0;
  Vec3 distal_dir = -Vec3::UnitY();
};
struct LegSolveOutput {
  std::array<Quat, 3> local;  // local rotations of joints[0..2]
  Vec3 tip = Vec3::Zero();    // where the tip ended up
  bool reached = true;
};
LegSolveOutput solve_leg(const LegRig& rig, const LegSolveInput& in);

}  // namespace puppetry::models
