#include "sim/support_shift.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "models/mjcf.h"
#include "motion/fk.h"
#include "motion/ik.h"

namespace puppetry::sim {

namespace {

// How far `p` lies inside the edge a → b of a counter-clockwise polygon (negative: outside it).
double inside_edge_m(const FloorPoint& a, const FloorPoint& b, const FloorPoint& p) {
  const double ex = b[0] - a[0], ey = b[1] - a[1], length = std::hypot(ex, ey);
  return length < 1e-9 ? 1e9 : (ex * (p[1] - a[1]) - ey * (p[0] - a[0])) / length;
}

// The move of `zmp` toward the polygon's centroid that puts it `margin_m` inside every edge (all
// the way to the centroid when the polygon is thinner than that). Zero when it is inside already.
FloorPoint move_inside(const std::vector<FloorPoint>& hull, const FloorPoint& zmp, double margin_m) {
  FloorPoint centre{0, 0};
  for (const FloorPoint& q : hull) centre[0] += q[0] / hull.size(), centre[1] += q[1] / hull.size();
  // Each edge's distance is linear along the segment zmp → centre; the furthest-needed edge decides.
  double t = 0;
  for (size_t e = 0; e < hull.size(); ++e) {
    const FloorPoint& a = hull[e];
    const FloorPoint& b = hull[(e + 1) % hull.size()];
    const double at_zmp = inside_edge_m(a, b, zmp), at_centre = inside_edge_m(a, b, centre);
    if (at_zmp >= margin_m) continue;
    t = std::max(t, at_centre > at_zmp ? (margin_m - at_zmp) / (at_centre - at_zmp) : 1.0);
  }
  t = std::min(t, 1.0);
  return {t * (centre[0] - zmp[0]), t * (centre[1] - zmp[1])};
}

}  // namespace

SupportShift shift_over_support(const motion::Motion& motion, const motion::ContactLabels& labels, const InverseDynamicsTrace& id,
                                double leg_m, const SupportShiftOptions& o) {
  const int frames = motion.frame_count();
  if (labels.frames != frames || id.frames != frames) {
    throw Error("shift_over_support: the labels (" + std::to_string(labels.frames) + " frames) and the inverse dynamics (" +
                std::to_string(id.frames) + ") are not of this motion (" + std::to_string(frames) + ")");
  }
  if (!(leg_m > 0) || !(o.margin_legs >= 0) || !(o.smooth_s >= 0) || !(o.max_shift_legs >= 0) || o.threads < 0) {
    throw Error("shift_over_support: leg_m must be positive, margin_legs, smooth_s, max_shift_legs and threads 0 or more");
  }
  SupportShift out;
  out.motion = motion;
  out.root_shift_m.assign(frames, motion::Vec3::Zero());
  std::vector<FloorPoint> shift(frames, FloorPoint{0, 0});
  bool any = false;
  for (int f = 0; f < frames; ++f) {
    const std::vector<FloorPoint>& hull = id.support_polygon_m[f];
    if (labels.feet_down(f) < o.min_feet || hull.size() < 3 || !std::isfinite(id.zmp_m[2 * f])) continue;
    shift[f] = move_inside(hull, {id.zmp_m[2 * f], id.zmp_m[2 * f + 1]}, o.margin_legs * leg_m);
    any = any || shift[f][0] != 0 || shift[f][1] != 0;
  }
  if (!any) return out;
  const int half = static_cast<int>(std::lround(o.smooth_s / motion.frame_time_s));
  const double cap = o.max_shift_legs * leg_m;
  for (int f = 0; f < frames; ++f) {
    FloorPoint mean{0, 0};
    const int a = std::max(0, f - half), b = std::min(frames - 1, f + half);
    for (int g = a; g <= b; ++g) mean[0] += shift[g][0] / (b - a + 1), mean[1] += shift[g][1] / (b - a + 1);
    const double length = std::hypot(mean[0], mean[1]);
    if (length > cap) mean[0] *= cap / length, mean[1] *= cap / length;
    out.root_shift_m[f] = models::from_mujoco(motion::Vec3(mean[0], mean[1], 0));
    out.largest_shift_m = std::max(out.largest_shift_m, std::min(length, cap));
    out.shifted_frames += length > 0;
  }
  // The feet, and what hangs below them (toes, a paw's tip), stay where the clip has them.
  const motion::Skeleton& s = motion.skeleton;
  const motion::Poses before = motion::forward_kinematics(motion);
  motion::IkTargets targets;
  motion::IkOptions ik;
  ik.movable.assign(s.joint_count(), false);
  for (int foot : labels.feet) {
    targets.joints.push_back(foot);
    for (int p : s.subtree_points(foot)) {
      if (std::find(targets.joints.begin(), targets.joints.end(), p) == targets.joints.end()) targets.joints.push_back(p);
    }
    for (int j : s.limb_chain(foot)) ik.movable[j] = j != 0 && s.joints[j].has_rotation();
  }
  for (int f = 0; f < frames; ++f) {
    for (int p : targets.joints) targets.positions_m.push_back(before.position(f, p));
    out.motion.translation(f, 0) += out.root_shift_m[f];
  }
  ik.position_weight_per_m = 100;
  ik.threads = o.threads;
  motion::solve_ik(out.motion, targets, ik);
  return out;
}

}  // namespace puppetry::sim
