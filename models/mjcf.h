// MuJoCo models as MJCF text (MuJoCo 2.2.2 has no mjSpec), from a creature or from any skeleton
// with its roles. Puppetry is Y-up facing +Z; MuJoCo is Z-up: the model faces +X with its left
// toward +Y. to_mujoco() is the one place that converts.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "models/creature.h"
#include "motion/contacts.h"
#include "motion/motion.h"
#include "motion/roles.h"

namespace puppetry::models {

// What a physical model needs: the skeleton (canonical frame, rest pose standing on y = 0), which
// joints are feet, how thick each segment is, the total mass and the joint limits.
struct BodySpec {
  std::string name;
  motion::Skeleton skeleton;
  std::vector<int> feet;              // joints whose subtree touches the ground
  std::vector<bool> flat_feet;        // per foot: a sole from under the joint to the toe tip (else a paw sphere)
  // Per foot (may be empty): the floor's up in the foot joint's rest frame where the foot stands
  // flat; a flat sole lies square to it, through the foot's lowest point. Empty: flat at rest.
  std::vector<motion::Vec3> sole_up;
  std::vector<double> radius_m;       // per joint
  double mass_kg = 0;
  std::map<std::string, JointLimit> limits;
};
BodySpec body_spec(const Creature& creature);
// For any skeleton without a body plan: feet from the roles, radii from bone lengths, and the
// mass of that volume at `density_kg_m3`. `rest` must be canonical (normalise()) and stand at rest.
BodySpec body_spec(const motion::Skeleton& rest, const motion::Roles& roles, double density_kg_m3 = 1000);
// BodySpec::sole_up read off a clip on the spec's skeleton, `labels` per spec foot: each foot's
// floor seen from the foot in the fifth of its stance frames where the foot joint and its lowest
// point stand lowest (mid-stance, not the heel strike or toe-off of a double support, which is
// where a clip's rest pose is often taken). Straight up for a foot never down.
std::vector<motion::Vec3> stance_sole_up(const BodySpec& spec, const motion::Motion& clip, const motion::ContactLabels& labels);

struct MjcfOptions {
  double timestep_s = 0.0021;  // 8 substeps per 60 fps frame (2.08 ms each): ≥ 10× real time for the dog, stable
  double friction = 0.9;
  // Contact stiffness as MuJoCo's solref time constant: half MuJoCo's default 0.02 s, so a standing
  // creature sinks millimetres rather than a centimetre; at least twice the time step.
  double contact_timeconst_s = 0.01;
  double stiffness = 12;        // PD stiffness: this × (subtree weight × lever) per radian
  double damping_ratio = 1.0;   // of critical, from the subtree's inertia about the joint
  bool self_collision = true;   // parts collide with each other (neighbours never do)
  bool checker_floor = false;   // a checkered floor to see sliding by (looks only: the physics is the same)
  // Flat soles (heel to toe) as boxes `sole_half_width` × their length wide either side, not
  // capsules: a capsule touches along a line and rolls sideways, so a foot could push no moment
  // about its own length.
  bool box_soles = true;
  double sole_half_width = 0.2;
};

struct MjcfHinge {
  int joint = -1;           // skeleton joint
  int axis = 0;             // 0 x, 1 y, 2 z of the joint's local (Y-up) frame
  int order = 0;            // position of this axis in the joint's rotation order
  std::string name;
};

struct MjcfModel {
  std::string xml;
  std::vector<MjcfHinge> hinges;      // qpos[7 + i], dof 6 + i, actuator i
  std::vector<std::string> bodies;    // per skeleton joint
  std::vector<std::string> sole_sites;  // per foot of the spec
  double mass_kg = 0;                 // total of the geoms, as MuJoCo will compute it
  int nq() const { return 7 + static_cast<int>(hinges.size()); }
};
MjcfModel make_mjcf(const BodySpec& spec, const MjcfOptions& options = {});

// Y-up, facing +Z → Z-up, facing +X.
motion::Vec3 to_mujoco(const motion::Vec3& v);
motion::Quat to_mujoco(const motion::Quat& q);
motion::Vec3 from_mujoco(const motion::Vec3& v);

// qpos for every frame of a motion of the spec's skeleton, [frame * nq + i]: the root as a free
// joint (position, wxyz), then hinge angles in radians, continuous over time.
std::vector<double> motion_qpos(const motion::Motion& motion, const MjcfModel& model);

}  // namespace puppetry::models
