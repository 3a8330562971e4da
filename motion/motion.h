// Motion: a skeleton animated over frames. The data every Puppetry stage speaks.
#pragma once
#include <vector>

#include "motion/skeleton.h"

namespace puppetry::motion {

struct Motion {
  Skeleton skeleton;
  double frame_time_s = 1.0 / 30;
  // [frame * joints + joint]: local rotation (unit quaternion) of each joint.
  std::vector<Quat> rotations;
  // [frame * joints + joint]: local translation of each joint. For joints with position channels it
  // is the animated value (which replaces the offset, as pymotion reads BVH); for the others it
  // equals the skeleton offset, so FK never branches. Entry 0 of a frame is the root position.
  std::vector<Vec3> translations;

  int joint_count() const { return skeleton.joint_count(); }
  int frame_count() const;
  double fps() const { return 1.0 / frame_time_s; }
  double duration_s() const { return frame_count() * frame_time_s; }
  Quat& rotation(int frame, int joint) { return rotations[static_cast<size_t>(frame) * joint_count() + joint]; }
  const Quat& rotation(int frame, int joint) const {
    return rotations[static_cast<size_t>(frame) * joint_count() + joint];
  }
  Vec3& translation(int frame, int joint) { return translations[static_cast<size_t>(frame) * joint_count() + joint]; }
  const Vec3& translation(int frame, int joint) const {
    return translations[static_cast<size_t>(frame) * joint_count() + joint];
  }
  const Vec3& root_position(int frame) const { return translation(frame, 0); }

  // Resizes to `frames` frames at rest (identity rotations, offsets as translations).
  void resize(int frames);
  // Rewrites the translations of joints without position channels from the skeleton offsets.
  void sync_static_translations();
  // Throws Error on inconsistent sizes, non-finite values or non-unit quaternions.
  void validate() const;
};

// A motion of `frames` frames holding the skeleton's rest pose.
Motion rest_motion(const Skeleton& skeleton, int frames, double frame_time_s);

}  // namespace puppetry::motion
