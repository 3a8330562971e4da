#include "sim/replay.h"

#include <algorithm>

namespace puppetry::sim {

ReplayTrace kinematic_replay(const Creature& c, const motion::Motion& motion) {
  const mjModel* m = c.model.get();
  DataPtr d(mj_makeData(m));
  const std::vector<double> qpos = models::motion_qpos(motion, c.mjcf);
  ReplayTrace t;
  t.frames = motion.frame_count();
  t.feet = static_cast<int>(c.sole_site.size());
  t.frame_time_s = motion.frame_time_s;
  t.penetration_m.assign(t.frames, 0);
  t.deepest_body.assign(t.frames, -1);
  t.sole_height_m.assign(static_cast<size_t>(t.frames) * t.feet, 0);
  t.sole_touch.assign(static_cast<size_t>(t.frames) * t.feet, 0);
  t.sole_x_m.assign(static_cast<size_t>(t.frames) * t.feet, 0);
  t.sole_y_m.assign(static_cast<size_t>(t.frames) * t.feet, 0);
  t.other_touch.assign(t.frames, 0);
  t.limit_excess_rad.assign(t.frames, 0);
  t.limit_joint.assign(t.frames, -1);
  for (int j = 0; j < m->njnt; ++j) t.limited_hinges += m->jnt_type[j] == mjJNT_HINGE && m->jnt_limited[j];
  std::vector<int> joint_of_body(m->nbody, -1);
  for (size_t j = 0; j < c.body_of_joint.size(); ++j) joint_of_body[c.body_of_joint[j]] = static_cast<int>(j);
  for (int f = 0; f < t.frames; ++f) {
    std::copy(qpos.begin() + static_cast<size_t>(f) * m->nq, qpos.begin() + static_cast<size_t>(f + 1) * m->nq, d->qpos);
    for (int j = 0; j < m->njnt; ++j) {
      if (m->jnt_type[j] != mjJNT_HINGE || !m->jnt_limited[j]) continue;
      const double q = d->qpos[m->jnt_qposadr[j]];
      const double excess = std::max(m->jnt_range[2 * j] - q, q - m->jnt_range[2 * j + 1]);
      if (excess > t.limit_excess_rad[f]) {
        t.limit_excess_rad[f] = excess;
        t.limit_joint[f] = joint_of_body[m->jnt_bodyid[j]];
      }
    }
    mj_kinematics(m, d.get());
    mj_comPos(m, d.get());
    mj_collision(m, d.get());
    for (int k = 0; k < t.feet; ++k) {
      const size_t i = static_cast<size_t>(f) * t.feet + k;
      t.sole_x_m[i] = d->site_xpos[3 * c.sole_site[k]];
      t.sole_y_m[i] = d->site_xpos[3 * c.sole_site[k] + 1];
      t.sole_height_m[i] = d->site_xpos[3 * c.sole_site[k] + 2];
    }
    for (int i = 0; i < d->ncon; ++i) {
      const mjContact& con = d->contact[i];
      const int geom = c.on_floor(con);
      if (geom < 0) continue;
      const int foot = c.foot_of_geom[geom];
      if (foot >= 0) t.sole_touch[static_cast<size_t>(f) * t.feet + foot] = 1;
      else t.other_touch[f] = 1;
      if (-con.dist > t.penetration_m[f]) {
        t.penetration_m[f] = -con.dist;
        t.deepest_body[f] = joint_of_body[m->geom_bodyid[geom]];
      }
    }
  }
  return t;
}

motion::ContactLabels support_labels(const motion::ContactLabels& labels, const ReplayTrace& replay, double height_m) {
  if (static_cast<int>(labels.feet.size()) != replay.feet || labels.frames != replay.frames) {
    throw Error("support labels: the labels have " + std::to_string(labels.feet.size()) + " feet and " + std::to_string(labels.frames) +
                " frames, the replay " + std::to_string(replay.feet) + " and " + std::to_string(replay.frames));
  }
  motion::ContactLabels support = labels;
  for (int k = 0; k < replay.feet; ++k) {
    for (int f = 0; f < replay.frames; ++f) {
      if (replay.sole_height_m[static_cast<size_t>(f) * replay.feet + k] < height_m) support.contact[static_cast<size_t>(k) * support.frames + f] = 1;
    }
  }
  return support;
}

}  // namespace puppetry::sim
