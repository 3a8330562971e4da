// Creatures: a skeleton plus a body plan (mass, segment radii, legs, joint limits), read from TOML.
// Three are built in (human, dog, hexapod); a user adds one with a TOML file, which may take its
// skeleton from a BVH file.
#pragma once
#include <array>
#include <map>
#include <string>
#include <vector>

#include "motion/motion.h"
#include "motion/roles.h"

namespace puppetry::models {

enum class BodyKind { Biped, Quadruped, Hexapod };
const char* body_kind_name(BodyKind kind);  // "biped", "quadruped", "hexapod"

// How a leg's joint angles follow its foot (see leg_ik.h).
enum class LegIk {
  TwoBone,     // hip, knee, ankle: the ankle's subtree (the foot) stays level
  Pantograph,  // hip, knee, hock + tip: the third segment stays parallel to the first (digitigrade)
  Coxa,        // coxa, femur, tibia + tip: the coxa yaws toward the foot, femur and tibia bend up
};
const char* leg_ik_name(LegIk ik);

// Which way the middle joint of a leg points, in the body's frame.
enum class Bend { Forward, Backward, Up };
const char* bend_name(Bend bend);

struct LegPlan {
  std::string name;                 // "left_hind", "L1", …
  std::vector<std::string> joints;  // three joints from the hip down (see LegIk)
  LegIk ik = LegIk::TwoBone;
  Bend bend = Bend::Forward;
  motion::Role role = motion::Role::Hindlimb;
  motion::Side side = motion::Side::Left;
  double max_extension = 0.97;      // fraction of the leg's full reach it may use
  double swing_flex_rad = 0;        // two-bone legs: how far the foot folds back at mid-swing
  double heel_rise_rad = 0;         // two-bone legs: how far the foot pivots up on its toe by lift-off (push-off)
};

// Joint range in degrees about the joint's local x, y and z axes (applied as MuJoCo hinge ranges).
struct JointLimit {
  std::array<double, 2> x_deg{-180, 180}, y_deg{-180, 180}, z_deg{-180, 180};
};

struct BodyPlan {
  std::string name, description;
  BodyKind kind = BodyKind::Biped;
  std::string skeleton;             // "builtin:NAME" or a BVH path (relative paths: to the TOML file)
  // BVH skeletons only: the frame whose pose is the standing rest pose (-1: the file's zero pose),
  // the way it faces in that frame after normalising ("+z", "-z", "+x", "-x"), and the file's
  // length unit and up axis when detection should be overridden (empty: detected).
  int rest_frame = -1;
  std::string facing = "+z", unit, up;
  double mass_kg = 0;
  double default_radius_m = 0.03;
  std::map<std::string, double> radius_m;  // per joint: the radius of the segment from it to its children
  std::vector<LegPlan> legs;        // biped: left, right; quadruped: LF, RF, LH, RH; hexapod: L1 R1 L2 R2 L3 R3
  std::map<std::string, JointLimit> limits;
  double segment_radius_m(const std::string& joint) const;
};

// Parses a body plan; `origin` names the text in errors ("dog.toml"). Throws motion::Error naming the key.
BodyPlan parse_body_plan(const std::string& toml_text, const std::string& origin);

// A creature ready for use: its skeleton in meters, Y-up, facing +Z, feet on y = 0 at rest.
struct Creature {
  BodyPlan plan;
  motion::Skeleton skeleton;
  struct Leg {
    std::array<int, 3> joints{};  // skeleton indices of LegPlan::joints
    int tip = -1;                 // point index (joints, then end sites) of the sole point the gait places
  };
  std::vector<Leg> legs;          // parallel to plan.legs
  double leg_length_m = 0;        // mean rest height of the hips (leg roots) above the floor: the Froude scale
  motion::Roles roles() const;    // head, tail and feet from the plan (feet are the legs' last joints)
};

std::vector<std::string> builtin_creature_names();
// Text of a built-in creature's TOML.
const std::string& builtin_body_plan_text(const std::string& name);
// Loads "human", "dog", "hexapod" or a path to a TOML body plan. Throws motion::Error.
Creature load_creature(const std::string& name_or_path);
// Builds a creature from a plan and a skeleton; checks that every joint the plan names exists and
// that each leg is a parent-child chain. `origin` names the plan in errors.
Creature make_creature(BodyPlan plan, motion::Skeleton skeleton, const std::string& origin);

}  // namespace puppetry::models
