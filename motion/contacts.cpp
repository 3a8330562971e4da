#include "motion/contacts.h"

#include <algorithm>
#include <cmath>

#include "motion/fk.h"
#include "motion/normalise.h"
#include "motion/stats.h"

namespace puppetry::motion {

double ContactLabels::duty_factor(int foot) const {
  if (frames == 0) return 0;
  int n = 0;
  for (int f = 0; f < frames; ++f) n += in_contact(foot, f);
  return static_cast<double>(n) / frames;
}

int ContactLabels::feet_down(int frame) const {
  int down = 0;
  for (size_t k = 0; k < feet.size(); ++k) down += in_contact(static_cast<int>(k), frame);
  return down;
}

int ContactLabels::stance_count(int foot) const {
  int n = 0;
  for (int f = 0; f < frames; ++f) n += in_contact(foot, f) && (f == 0 || !in_contact(foot, f - 1));
  return n;
}

namespace {

// Sets runs of `value` shorter than `min_len` frames to the opposite value (interior runs only
// for swings, so a clip that starts in the air is not forced down).
void drop_short_runs(uint8_t* c, int n, uint8_t value, int min_len) {
  for (int f = 0; f < n;) {
    int e = f;
    while (e < n && c[e] == c[f]) ++e;
    const bool interior = f > 0 && e < n;
    if (c[f] == value && e - f < min_len && (value == 1 || interior)) std::fill(c + f, c + e, static_cast<uint8_t>(1 - value));
    f = e;
  }
}

}  // namespace

ContactLabels label_contacts(const Motion& m, const Roles& roles, const ContactOptions& o) {
  ContactLabels out;
  out.feet = roles.feet();
  out.frames = m.frame_count();
  out.contact.assign(out.feet.size() * out.frames, 0);
  if (out.frames == 0) return out;
  const Poses poses = forward_kinematics(m);
  const int F = out.frames;
  const double dt = m.frame_time_s;
  const int half = std::max(1, static_cast<int>(std::lround(0.008 / dt)));  // ~8 ms speed windows
  const double floor_y = floor_height(poses);
  const double rest_scale = 0.25 * rest_height(m.skeleton);
  const int J = m.joint_count();
  for (size_t i = 0; i < out.feet.size(); ++i) {
    const int joint = out.feet[i];
    double leg = limb_length(m.skeleton, joint);
    if (!(leg > 0)) leg = rest_scale;
    out.leg_length_m.push_back(leg);
    const double h_on = o.height_fraction * leg, v_on = o.speed_fraction * std::sqrt(9.81 * leg);
    uint8_t* c = &out.contact[i * F];
    // A foot touches down wherever its sole does: the effector, its end sites (toe tips, paws) and a
    // short segment above it (the ankle of a toe joint). Each point has its own ground level.
    std::vector<int> points = {joint};
    for (int e : m.skeleton.end_sites_of(joint)) points.push_back(J + e);
    if (joint > 0 && m.skeleton.bone_length(joint) < 0.3 * leg) points.push_back(m.skeleton.joints[joint].parent);
    for (int point : points) {
      std::vector<double> h(F);
      for (int f = 0; f < F; ++f) h[f] = poses.position(f, point).y();
      const double ground = std::min(percentile(h, 0.05), floor_y + 0.1 * leg);  // unless it never nears the floor
      bool on = false;
      for (int f = 0; f < F; ++f) {
        // The slower of the windows just before and just after: a foot that lands or lifts off
        // at this frame is still at rest on one side of it.
        const int a = std::max(0, f - half), b = std::min(F - 1, f + half);
        auto horizontal_speed = [&](int from, int to) {
          Vec3 d = poses.position(to, point) - poses.position(from, point);
          d.y() = 0;
          return to > from ? d.norm() / ((to - from) * dt) : 1e9;
        };
        double speed = std::min(horizontal_speed(a, f), horizontal_speed(f, b));
        if (speed == 1e9) speed = 0;
        const double height = h[f] - ground;
        on = on ? (height < o.hysteresis * h_on && speed < o.hysteresis * v_on) : (height < h_on && speed < v_on);
        c[f] |= on;
      }
    }
    const int min_stance = std::max(1, static_cast<int>(std::lround(o.min_stance_s / dt)));
    const int min_swing = std::max(1, static_cast<int>(std::lround(o.min_swing_s / dt)));
    drop_short_runs(c, F, 0, min_swing);
    drop_short_runs(c, F, 1, min_stance);
  }
  return out;
}

}  // namespace puppetry::motion
