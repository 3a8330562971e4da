#include "motion/motion.h"

#include <cmath>
#include <string>

#include "motion/error.h"

namespace puppetry::motion {

int Motion::frame_count() const {
  return skeleton.joints.empty() ? 0 : static_cast<int>(rotations.size() / skeleton.joints.size());
}

void Motion::resize(int frames) {
  const size_t n = static_cast<size_t>(frames) * skeleton.joints.size();
  rotations.assign(n, quat_identity());
  translations.resize(n);
  for (int f = 0; f < frames; ++f)
    for (int j = 0; j < joint_count(); ++j) translation(f, j) = skeleton.joints[j].offset;
}

void Motion::sync_static_translations() {
  for (int j = 0; j < joint_count(); ++j) {
    if (skeleton.joints[j].has_position()) continue;
    for (int f = 0; f < frame_count(); ++f) translation(f, j) = skeleton.joints[j].offset;
  }
}

void Motion::validate() const {
  skeleton.validate();
  if (!(frame_time_s > 0) || !std::isfinite(frame_time_s)) throw Error("motion: frame time must be positive");
  if (rotations.size() % skeleton.joints.size() != 0 || translations.size() != rotations.size())
    throw Error("motion: rotation and translation arrays do not match the skeleton");
  for (size_t i = 0; i < rotations.size(); ++i) {
    const Quat& q = rotations[i];
    const double n = dot(q, q);
    const std::string where = " at frame " + std::to_string(i / skeleton.joints.size()) + ", joint '" +
                              skeleton.joints[i % skeleton.joints.size()].name + "'";
    if (!std::isfinite(n) || std::abs(n - 1) > 1e-6) throw Error("motion: non-unit rotation" + where);
    if (!translations[i].allFinite()) throw Error("motion: non-finite translation" + where);
  }
}

Motion rest_motion(const Skeleton& skeleton, int frames, double frame_time_s) {
  Motion m;
  m.skeleton = skeleton;
  m.frame_time_s = frame_time_s;
  m.resize(frames);
  return m;
}

}  // namespace puppetry::motion
