#include "transfer/source.h"

#include <filesystem>

#include "metrics/gait_timing.h"
#include "motion/edit.h"
#include "motion/error.h"
#include "motion/fk.h"
#include "motion/stats.h"

namespace puppetry::transfer {

motion::Motion add_root_motion(const motion::Motion& m, const motion::Roles& roles, double leg_m, bool* added) {
  if (added) *added = false;
  const int F = m.frame_count();
  const std::vector<int> feet = roles.feet();
  if (F < 4 || feet.empty() || !(leg_m > 0) || !m.skeleton.joints[0].has_position()) return m;
  const double froude = std::pow(metrics::path_speed_m_s(m), 2) / (9.81 * leg_m);
  if (froude > 0.005) return m;
  const motion::Poses poses = motion::forward_kinematics(m);
  std::vector<double> ground(feet.size());
  double swing_range = 0;
  for (size_t k = 0; k < feet.size(); ++k) {
    std::vector<double> heights(F);
    motion::Vec3 lo = motion::Vec3::Constant(1e30), hi = motion::Vec3::Constant(-1e30);
    for (int f = 0; f < F; ++f) {
      heights[f] = poses.position(f, feet[k]).y();
      const motion::Vec3 rel = poses.position(f, feet[k]) - poses.position(f, 0);
      lo = lo.cwiseMin(rel), hi = hi.cwiseMax(rel);
    }
    ground[k] = motion::percentile(heights, 0.05);
    swing_range = std::max(swing_range, std::hypot(hi.x() - lo.x(), hi.z() - lo.z()));
  }
  // Not stepping in place: the feet do not sweep under the body.
  if (swing_range < 0.2 * leg_m) return m;
  // Each stance (a run of frames near the foot's floor) slides back by what the body should have
  // travelled: the body's velocity is their mean, by duration, held over the loop.
  motion::Vec3 pushed = motion::Vec3::Zero();
  double stance_s = 0;
  for (size_t k = 0; k < feet.size(); ++k) {
    for (int f = 0; f < F;) {
      if (poses.position(f, feet[k]).y() - ground[k] > 0.03 * leg_m) {
        ++f;
        continue;
      }
      int end = f;
      while (end < F && poses.position(end, feet[k]).y() - ground[k] <= 0.03 * leg_m) ++end;
      if (end - f >= 2) {
        motion::Vec3 slide = (poses.position(end - 1, feet[k]) - poses.position(end - 1, 0)) - (poses.position(f, feet[k]) - poses.position(f, 0));
        slide.y() = 0;
        pushed -= slide;
        stance_s += (end - 1 - f) * m.frame_time_s;
      }
      f = end;
    }
  }
  if (stance_s <= 0) return m;
  const motion::Vec3 velocity = pushed / stance_s;
  motion::Motion out = m;
  for (int f = 1; f < F; ++f) out.translation(f, 0) += velocity * (f * m.frame_time_s);
  if (added) *added = true;
  return out;
}

Source prepare_source(const motion::Motion& canonical, const std::string& name, const std::string& roles_file,
                      const std::string& creature) {
  Source s;
  s.dropped_frames = motion::leading_jump_frames(canonical);
  s.motion = s.dropped_frames > 0 ? motion::crop(canonical, s.dropped_frames, canonical.frame_count()) : canonical;
  if (!creature.empty()) {
    s.body = load_body(creature);
    s.body.name = name;
    if (s.body.skeleton.joint_count() != s.motion.joint_count())
      throw motion::Error(name + ": the clip's skeleton is not the creature '" + creature + "''s");
    return s;
  }
  motion::RoleOverrides overrides;
  if (!roles_file.empty()) overrides = motion::RoleOverrides::read(roles_file);
  const motion::Roles roles = motion::detect_roles(s.motion, roles_file.empty() ? nullptr : &overrides);
  if (roles.feet().empty()) throw motion::Error(name + ": no feet found in the source; give --roles with a feet list");
  s.body = body_of_clip(s.motion, roles, std::filesystem::path(name).stem().string());
  s.body.name = name;
  s.motion = add_root_motion(s.motion, roles, s.body.leg_length_m, &s.root_motion_added);
  return s;
}

}  // namespace puppetry::transfer
