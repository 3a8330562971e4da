// Forward kinematics over all frames, and the SparsePoser root-space dual-quaternion representation.
#pragma once
#include <vector>

#include "motion/dual_quat.h"
#include "motion/motion.h"

namespace puppetry::motion {

enum class Space {
  World,         // as the motion places the creature
  RootRelative,  // root translation removed, root rotation kept (SparsePoser / pymotion convention)
};

// Positions of every joint then every end site, and global rotations of every joint, per frame.
struct Poses {
  int frames = 0, joints = 0, end_sites = 0;
  std::vector<Vec3> positions;  // [frame * points() + point]; points: joints, then end sites
  std::vector<Quat> rotations;  // [frame * joints + joint]
  int points() const { return joints + end_sites; }
  const Vec3& position(int frame, int point) const { return positions[static_cast<size_t>(frame) * points() + point]; }
  const Quat& rotation(int frame, int joint) const { return rotations[static_cast<size_t>(frame) * joints + joint]; }
};

Poses forward_kinematics(const Motion& motion, Space space = Space::World);
// Same, reusing the buffers of `out` (no allocation once sized).
void forward_kinematics(const Motion& motion, Space space, Poses& out);

// Height (y) of the floor the motion stands on: the 5th percentile of each frame's lowest point,
// so a jump or one odd frame (CMU's synthetic T-pose) does not move it. 0 for an empty motion.
double floor_height(const Poses& poses);

// Root-space dual quaternion of every joint per frame, [frame * joints + joint]: its global
// rotation and its position relative to the root. Signs are unrolled over time per joint.
std::vector<DualQuat> to_root_dual_quats(const Motion& motion);
// Inverse of to_root_dual_quats: local rotations from the dual quaternions, translations of
// position-channel joints from them too, offsets elsewhere; the root placed at `root_positions`.
Motion from_root_dual_quats(const Skeleton& skeleton, const std::vector<DualQuat>& dual_quats,
                            const std::vector<Vec3>& root_positions, double frame_time_s);

}  // namespace puppetry::motion
