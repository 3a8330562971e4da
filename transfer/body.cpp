#include "transfer/body.h"

#include <cmath>
#include <filesystem>

#include "motion/bvh.h"
#include "motion/contacts.h"
#include "motion/edit.h"
#include "motion/error.h"
#include "motion/fk.h"
#include "motion/normalise.h"
#include "motion/stats.h"

namespace puppetry::transfer {

namespace {

// The limb's first joint that stands off the trunk (CMU's hip joints sit on the hips).
int limb_base(const motion::Skeleton& skeleton, int tip) {
  const std::vector<int> chain = skeleton.limb_chain(tip);
  size_t k = chain.size() - 1;
  while (k > 0 && skeleton.bone_length(chain[k]) < 1e-6) --k;
  return chain[k];
}

}  // namespace

std::optional<double> facing_yaw_rad(const motion::Skeleton& skeleton, const motion::Roles& roles,
                                     const motion::Vec3* positions) {
  motion::Vec3 left = motion::Vec3::Zero(), right = motion::Vec3::Zero();
  int nl = 0, nr = 0;
  // Feet are the steadiest witnesses of the body's sides; other limbs only when there are no sided feet.
  for (int pass = 0; pass < 2 && (nl == 0 || nr == 0); ++pass) {
    left.setZero(), right.setZero(), nl = nr = 0;
    for (const motion::Effector& e : roles.effectors) {
      if (e.side == motion::Side::Center || (pass == 0 && !e.foot)) continue;
      const motion::Vec3& p = positions[limb_base(skeleton, e.joint)];
      if (e.side == motion::Side::Left) left += p, ++nl;
      else right += p, ++nr;
    }
  }
  if (nl == 0 || nr == 0) return std::nullopt;
  const motion::Vec3 lateral = left / nl - right / nr;
  const double fx = -lateral.z(), fz = lateral.x();  // lateral × up
  if (std::hypot(fx, fz) < 1e-6) return std::nullopt;
  return std::atan2(fx, fz);
}

motion::Motion on_standing_skeleton(const motion::Motion& m, const motion::Roles& roles) {
  int best = 0;
  if (!roles.feet().empty() && m.frame_count() > 1) {
    const motion::ContactLabels labels = motion::label_contacts(m, roles);
    int most = -1;
    for (int f = 0; f < m.frame_count(); ++f) {
      const int down = labels.feet_down(f);
      if (down > most) most = down, best = f;
    }
  }
  const motion::Poses poses = motion::forward_kinematics(motion::crop(m, best, best + 1));
  const double yaw = facing_yaw_rad(m.skeleton, roles, poses.positions.data()).value_or(0);
  // Turned to face +Z, rested on that frame, turned back: the world motion is unchanged.
  motion::Motion out = motion::rotate_about_up(motion::rest_from_frame(motion::rotate_about_up(m, -yaw), best), yaw);
  motion::stand_at_origin(out.skeleton);
  out.sync_static_translations();
  return out;
}

double hip_height_m(const motion::Skeleton& standing, const motion::Roles& roles) {
  const std::vector<motion::Vec3> rest = standing.rest_positions();
  const std::vector<int> feet = roles.feet();
  double sum = 0;
  for (int foot : feet) sum += rest[limb_base(standing, foot)].y();
  return feet.empty() ? 0 : sum / feet.size();
}

namespace {

constexpr double kNeverStandsRatio = 0.7, kStandingRatio = 0.9;

// The mean height of the limbs' bases above the clip's floor, 90th percentile over its frames.
double high_hip_height_m(const motion::Motion& m, const motion::Roles& roles, const motion::Poses& poses) {
  const std::vector<int> feet = roles.feet();
  std::vector<int> bases;
  for (int foot : feet) bases.push_back(limb_base(m.skeleton, foot));
  const double floor = motion::floor_height(poses);
  std::vector<double> heights(m.frame_count());
  for (int f = 0; f < m.frame_count(); ++f) {
    double sum = 0;
    for (int b : bases) sum += poses.position(f, b).y() - floor;
    heights[f] = sum / bases.size();
  }
  return motion::percentile(heights, 0.9);
}

double deficit_m(const motion::Skeleton& skeleton, const motion::Roles& roles, double high_m) {
  const double leg_m = motion::leg_length(skeleton, roles);
  return leg_m > 0 && high_m < kNeverStandsRatio * leg_m ? kStandingRatio * leg_m - high_m : 0;
}

}  // namespace

double never_standing_deficit_m(const motion::Motion& m, const motion::Roles& roles, const motion::Poses& poses) {
  if (roles.feet().empty() || m.frame_count() == 0) return 0;
  return deficit_m(m.skeleton, roles, high_hip_height_m(m, roles, poses));
}

double clip_hip_height_m(const motion::Motion& m, const motion::Roles& roles) {
  if (roles.feet().empty() || m.frame_count() == 0) return hip_height_m(m.skeleton, roles);
  const double high_m = high_hip_height_m(m, roles, motion::forward_kinematics(m));
  return std::max(hip_height_m(m.skeleton, roles), high_m + deficit_m(m.skeleton, roles, high_m));
}

Body body_of_standing(const motion::Motion& standing, const motion::Roles& roles, const std::string& name) {
  Body b;
  b.name = name;
  b.skeleton = standing.skeleton;
  b.roles = roles;
  b.leg_length_m = clip_hip_height_m(standing, roles);
  if (!(b.leg_length_m > 0)) b.leg_length_m = motion::leg_length(b.skeleton, roles);
  b.soles = roles.feet();
  return b;
}

Body body_of_clip(const motion::Motion& m, const motion::Roles& roles, const std::string& name) {
  return body_of_standing(on_standing_skeleton(m, roles), roles, name);
}

Body load_body(const std::string& spec, const std::string& roles_file) {
  const std::filesystem::path path(spec);
  if (path.extension() != ".bvh") {
    Body b;
    models::Creature c = models::load_creature(spec);
    b.name = c.plan.name;
    b.skeleton = c.skeleton;
    b.roles = c.roles();
    b.leg_length_m = c.leg_length_m;
    for (const models::Creature::Leg& leg : c.legs) b.soles.push_back(leg.tip);
    if (b.soles.size() != b.roles.feet().size()) b.soles = b.roles.feet();
    b.joint_ranges.assign(b.skeleton.joint_count(), {});
    for (const auto& [joint, limit] : c.plan.limits) {
      const int j = b.skeleton.find(joint);
      if (j < 0) continue;
      for (int a = 0; a < 3; ++a) {
        const std::array<double, 2>& deg = a == 0 ? limit.x_deg : a == 1 ? limit.y_deg : limit.z_deg;
        b.joint_ranges[j].lo_rad[a] = deg[0] * motion::kDegToRad, b.joint_ranges[j].hi_rad[a] = deg[1] * motion::kDegToRad;
      }
    }
    b.creature = std::move(c);
    return b;
  }
  const motion::Motion m = motion::normalise(motion::read_bvh(spec));
  motion::RoleOverrides overrides;
  if (!roles_file.empty()) overrides = motion::RoleOverrides::read(roles_file);
  const motion::Roles roles = motion::detect_roles(m, roles_file.empty() ? nullptr : &overrides);
  if (roles.feet().empty()) throw motion::Error(spec + ": no feet found; give a roles file");
  return body_of_clip(m, roles, path.stem().string());
}

}  // namespace puppetry::transfer
