// Checks shared by the gait tests: stance slip and floor penetration measured on a motion.
#pragma once
#include <algorithm>
#include <vector>

#include "models/creature.h"
#include "motion/contacts.h"
#include "motion/fk.h"

namespace puppetry::test {

// The point a leg stands on: the lowest, in the rest pose, of its tip and what hangs below it (a
// human's toe, about which its heel rises).
inline int standing_point(const models::Creature& c, int leg) {
  const std::vector<motion::Vec3> rest = c.skeleton.rest_positions();
  const std::vector<int> below = c.skeleton.subtree_points(c.legs[leg].tip);
  int lowest = below[0];
  for (int p : below) lowest = rest[p].y() < rest[lowest].y() ? p : lowest;
  return lowest;
}

// Largest horizontal travel of a foot's lowest sole point (at mid-stance) within any labelled stance.
inline double max_stance_slip_m(const motion::Motion& m, const motion::ContactLabels& labels) {
  const motion::Poses poses = motion::forward_kinematics(m);
  const int J = m.joint_count();
  double worst = 0;
  for (size_t i = 0; i < labels.feet.size(); ++i) {
    std::vector<int> points = {labels.feet[i]};
    for (int e : m.skeleton.end_sites_of(labels.feet[i])) points.push_back(J + e);
    for (int f = 0; f < labels.frames;) {
      if (!labels.in_contact(static_cast<int>(i), f)) {
        ++f;
        continue;
      }
      int e = f;
      while (e < labels.frames && labels.in_contact(static_cast<int>(i), e)) ++e;
      const int mid = (f + e - 1) / 2;
      int sole = points[0];
      for (int p : points) {
        if (poses.position(mid, p).y() < poses.position(mid, sole).y()) sole = p;
      }
      for (int k = f; k < e; ++k) {
        motion::Vec3 d = poses.position(k, sole) - poses.position(f, sole);
        d.y() = 0;
        worst = std::max(worst, d.norm());
      }
      f = e;
    }
  }
  return worst;
}

// Lowest height of any joint or end site over the clip.
inline double lowest_point_m(const motion::Motion& m) {
  const motion::Poses poses = motion::forward_kinematics(m);
  double low = 1e9;
  for (const motion::Vec3& p : poses.positions) low = std::min(low, p.y());
  return low;
}

}  // namespace puppetry::test
