#include "transfer/foot_lock.h"

#include <algorithm>
#include <cmath>

#include "motion/contacts.h"
#include "motion/fk.h"

namespace puppetry::transfer {

FootGoals own_contact_goals(const motion::Motion& motion, const Body& body) {
  const motion::ContactLabels labels = motion::label_contacts(motion, body.roles);
  const motion::Poses poses = motion::forward_kinematics(motion);
  const std::vector<motion::Vec3> rest = body.skeleton.rest_positions();
  FootGoals goals;
  goals.feet = body.roles.feet();
  goals.soles = body.soles;
  goals.frames = motion.frame_count();
  goals.contact = labels.contact;
  for (int f = 0; f < motion.frame_count(); ++f)
    for (int sole : body.soles) goals.goal_m.push_back(poses.position(f, sole));
  for (int sole : body.soles) goals.ground_height_m.push_back(rest[sole].y());
  return goals;
}

void hold_stance_orientations(motion::Motion& out, const Body& body, const FootGoals& goals, int release,
                              const SwingOrientation& swing_world) {
  const motion::Poses fk = motion::forward_kinematics(out);
  for (size_t i = 0; i < goals.feet.size(); ++i) {
    const int j = goals.feet[i], parent = body.skeleton.joints[j].parent, k = static_cast<int>(i);
    if (goals.soles[i] != j || parent < 0) continue;
    motion::Quat hold;
    int since_liftoff = release;
    for (int f = 0; f < goals.frames; ++f) {
      motion::Quat w = swing_world ? swing_world(j, f) : fk.rotation(f, j);
      if (goals.down(k, f)) {
        if (f == 0 || !goals.down(k, f - 1)) hold = w;
        w = hold, since_liftoff = 0;
      } else if (since_liftoff < release) {
        const double u = (++since_liftoff) / (release + 1.0);
        w = motion::slerp(hold, w, u * u * (3 - 2 * u));
      }
      out.rotation(f, j) = motion::normalize(motion::mul(motion::conjugate(fk.rotation(f, parent)), w));
    }
  }
}

int lock_stances(FootGoals& g, int release_frames) {
  int spans = 0;
  const int K = static_cast<int>(g.feet.size());
  for (int k = 0; k < K; ++k) {
    int f = 0;
    while (f < g.frames) {
      if (!g.down(k, f)) {
        ++f;
        continue;
      }
      motion::Vec3 held = g.at(f, k);
      held.y() = g.ground_height_m[k];
      int end = f;
      while (end < g.frames && g.down(k, end)) g.at(end++, k) = held;
      ++spans;
      // The free path has drifted from the held point meanwhile: ease the difference out.
      if (end < g.frames) {
        const motion::Vec3 drift = held - g.at(end, k);
        for (int r = 0; r < release_frames && end + r < g.frames && !g.down(k, end + r); ++r) {
          const double u = (r + 1.0) / (release_frames + 1.0), w = 1 - u * u * (3 - 2 * u);
          motion::Vec3 horizontal = drift;
          horizontal.y() = 0;
          g.at(end + r, k) += w * horizontal;
        }
      }
      f = end;
    }
  }
  return spans;
}

motion::IkSummary reach_goals(motion::Motion& m, const FootGoals& g, const ReachOptions& o) {
  double top = 0;
  for (const motion::Vec3& p : m.skeleton.rest_positions()) top = std::max(top, p.y());
  motion::IkOptions ik;
  ik.position_weight_per_m = o.position_weight_per_height / std::max(top, 1e-3);
  ik.max_iterations = o.iterations;
  ik.threads = o.threads;
  ik.ranges = o.ranges;
  ik.movable.assign(m.joint_count(), false);
  for (int foot : g.feet) {
    for (int j : m.skeleton.limb_chain(foot)) ik.movable[j] = j != 0 && m.skeleton.joints[j].has_rotation();
  }
  motion::IkTargets targets;
  targets.joints = g.soles;
  targets.positions_m = g.goal_m;
  return motion::solve_ik(m, targets, ik);
}

void lower_to_reach(motion::Motion& out, const FootGoals& goals, int half_window) {
  const motion::Skeleton& sk = out.skeleton;
  const motion::Poses p = motion::forward_kinematics(out);
  std::vector<double> drop(goals.frames, 0.0);
  for (size_t i = 0; i < goals.feet.size(); ++i) {
    const std::vector<int> chain = sk.limb_chain(goals.feet[i]);
    double reach = 0;
    for (size_t k = 0; k + 1 < chain.size(); ++k) reach += sk.bone_length(chain[k]);
    const int J = sk.joint_count();
    if (goals.soles[i] >= J) reach += sk.end_sites[goals.soles[i] - J].offset.norm();
    reach *= 0.97;
    for (int f = 0; f < goals.frames; ++f) {
      const motion::Vec3 hip = p.position(f, chain.back()), goal = goals.goal_m[static_cast<size_t>(f) * goals.feet.size() + i];
      const double h = std::hypot(hip.x() - goal.x(), hip.z() - goal.z()), up = hip.y() - goal.y();
      const double vertical = h < reach ? std::sqrt(reach * reach - h * h) : 0;
      // Sinking helps only so far (a goal beyond the reach sideways is not reached by crouching): a fifth of the leg.
      drop[f] = std::max(drop[f], std::clamp(up - vertical, 0.0, 0.2 * reach));
    }
  }
  std::vector<double> held(drop.size(), 0.0);
  const int n = goals.frames;
  for (int f = 0; f < n; ++f)
    for (int g = std::max(0, f - half_window); g <= std::min(n - 1, f + half_window); ++g) held[f] = std::max(held[f], drop[g]);
  for (int f = 0; f < n; ++f) {
    double sum = 0;
    int count = 0;
    for (int g = std::max(0, f - half_window); g <= std::min(n - 1, f + half_window); ++g) sum += held[g], ++count;
    out.translation(f, 0).y() -= sum / count;
  }
}


}  // namespace puppetry::transfer
