#include "sim/dynamics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/contact_fit.h"
#include "sim/support.h"

namespace puppetry::sim {

namespace {

// Moving average over ±half frames, per coordinate.
void smooth(std::vector<double>& x, int frames, int width, int half) {
  if (half <= 0) return;
  std::vector<double> out(x.size());
  for (int f = 0; f < frames; ++f) {
    const int a = std::max(0, f - half), b = std::min(frames - 1, f + half);
    for (int i = 0; i < width; ++i) {
      double sum = 0;
      for (int k = a; k <= b; ++k) sum += x[static_cast<size_t>(k) * width + i];
      out[static_cast<size_t>(f) * width + i] = sum / (b - a + 1);
    }
  }
  x.swap(out);
}

// The needed root wrench as a world force and its moment about the world origin (the free
// joint's force is in world axes, its moment about the root in the root's axes).
Eigen::Matrix<double, 6, 1> world_wrench(const mjData* d, int root, const Eigen::Matrix<double, 6, 1>& needed) {
  mjtNum local[3] = {needed[3], needed[4], needed[5]}, moment[3];
  mju_rotVecMat(moment, local, d->xmat + 9 * root);
  const Eigen::Vector3d r(d->xpos[3 * root], d->xpos[3 * root + 1], d->xpos[3 * root + 2]);
  Eigen::Matrix<double, 6, 1> w;
  w.head<3>() = needed.head<3>();
  w.tail<3>() = Eigen::Vector3d(moment[0], moment[1], moment[2]) + r.cross(needed.head<3>());
  return w;
}

}  // namespace

StateTrajectory state_trajectory(const Creature& c, const motion::Motion& motion, int smooth_frames) {
  const mjModel* m = c.model.get();
  StateTrajectory s;
  s.frames = motion.frame_count();
  s.nq = m->nq;
  s.nv = m->nv;
  s.qpos = models::motion_qpos(motion, c.mjcf);
  const double dt = motion.frame_time_s;
  // Half-frame velocities, then central values and accelerations from them.
  std::vector<double> half(static_cast<size_t>(std::max(0, s.frames - 1)) * s.nv);
  std::vector<mjtNum> v(s.nv);
  for (int f = 0; f + 1 < s.frames; ++f) {
    mj_differentiatePos(m, v.data(), dt, &s.qpos[static_cast<size_t>(f) * s.nq], &s.qpos[static_cast<size_t>(f + 1) * s.nq]);
    std::copy(v.begin(), v.end(), half.begin() + static_cast<size_t>(f) * s.nv);
  }
  smooth(half, s.frames - 1, s.nv, smooth_frames);
  s.qvel.assign(static_cast<size_t>(s.frames) * s.nv, 0);
  s.qacc.assign(static_cast<size_t>(s.frames) * s.nv, 0);
  for (int f = 0; f < s.frames && s.frames > 1; ++f) {
    const int before = std::max(0, f - 1), after = std::min(s.frames - 2, f);
    for (int i = 0; i < s.nv; ++i) {
      const double vb = half[static_cast<size_t>(before) * s.nv + i], va = half[static_cast<size_t>(after) * s.nv + i];
      s.qvel[static_cast<size_t>(f) * s.nv + i] = 0.5 * (vb + va);
      s.qacc[static_cast<size_t>(f) * s.nv + i] = after > before ? (va - vb) / dt : 0;
    }
  }
  return s;
}

InverseDynamicsTrace inverse_dynamics(const Creature& c, const motion::Motion& motion, const motion::ContactLabels& labels,
                                      const InverseDynamicsOptions& o) {
  const mjModel* model = c.model.get();
  if (labels.feet.size() != c.sole_site.size() || labels.frames != motion.frame_count()) {
    throw Error("inverse dynamics: the contact labels have " + std::to_string(labels.feet.size()) + " feet, the model " +
                std::to_string(c.sole_site.size()));
  }
  // A copy with constraints off: mj_inverse then gives the total generalised force the motion needs.
  ModelPtr m(mj_copyModel(nullptr, model));
  m->opt.disableflags |= mjDSBL_CONSTRAINT;
  DataPtr d(mj_makeData(m.get()));
  const StateTrajectory s = state_trajectory(c, motion, o.smooth_frames);
  InverseDynamicsTrace t;
  t.frames = s.frames;
  t.feet = static_cast<int>(c.sole_site.size());
  t.weight_n = mj_getTotalmass(m.get()) * 9.81;
  double leg = 0;
  for (double l : labels.leg_length_m) leg += l / std::max<size_t>(1, labels.leg_length_m.size());
  t.leg_length_m = std::max(0.05, leg);
  t.needed_force_n.assign(t.frames, 0);
  t.residual_force_n.assign(t.frames, 0);
  t.residual_moment_nm.assign(t.frames, 0);
  t.contact_force_n.assign(static_cast<size_t>(t.frames) * t.feet, 0);
  t.friction_demand.assign(t.frames, 0);
  t.joint_torque_nm.assign(t.frames, 0);
  t.zmp_outside_m.assign(t.frames, std::numeric_limits<double>::quiet_NaN());
  t.zmp_m.assign(static_cast<size_t>(t.frames) * 2, std::numeric_limits<double>::quiet_NaN());
  t.support_polygon_m.assign(t.frames, {});
  const int root = c.body_of_joint[0];
  std::vector<Eigen::Matrix<double, 6, 1>> wrenches(t.frames);
  std::vector<std::vector<FloorPoint>> supports(t.frames), stands(t.frames);
  t.hinges = m->nv - 6;
  t.hinge_torque_nm.assign(static_cast<size_t>(t.frames) * t.hinges, 0);
  ContactFitOptions fo;
  fo.friction = o.friction;
  fo.force_scale_n = t.weight_n;
  fo.moment_scale_nm = t.weight_n * t.leg_length_m;
  for (int f = 0; f < t.frames; ++f) {
    std::copy_n(&s.qpos[static_cast<size_t>(f) * s.nq], s.nq, d->qpos);
    std::copy_n(&s.qvel[static_cast<size_t>(f) * s.nv], s.nv, d->qvel);
    std::copy_n(&s.qacc[static_cast<size_t>(f) * s.nv], s.nv, d->qacc);
    mj_inverse(m.get(), d.get());
    Eigen::Matrix<double, 6, 1> needed;
    for (int i = 0; i < 6; ++i) needed[i] = d->qfrc_inverse[i];
    // The support polygon takes every sole near the floor: the labels leave out slow or rolling
    // feet. The contact fit takes the labelled ones. Where the clip's zero-moment point may lie also
    // takes the labelled feet: a captured foot stands 2-5 cm over a floor read from its toe tips (the
    // rollouts' shift keeps to the soles near the floor, which the simulated body stands on).
    std::vector<FloorPoint> support, standing;
    std::vector<FloorContact> contacts;
    for (int k = 0; k < t.feet; ++k) {
      for (const SoleEnd& e : sole_ends(c, m.get(), d.get(), k)) {
        if (e.height_m < o.support_height_m) support.push_back({e.x_m, e.y_m});
        if (e.height_m < o.support_height_m || labels.in_contact(k, f)) standing.push_back({e.x_m, e.y_m});
      }
      if (!labels.in_contact(k, f)) continue;
      for (FloorContact& fc : sole_floor_contacts(c, m.get(), d.get(), k)) contacts.push_back(std::move(fc));
    }
    wrenches[f] = world_wrench(d.get(), root, needed);
    t.needed_force_n[f] = needed.head<3>().norm();
    supports[f] = support;
    stands[f] = standing;
    const ContactFit fit = fit_contact_forces(contacts, Eigen::Map<const Eigen::VectorXd>(d->qfrc_inverse, m->nv), fo);
    for (size_t ci = 0; ci < contacts.size(); ++ci) {
      t.contact_force_n[static_cast<size_t>(f) * t.feet + contacts[ci].foot] += fit.forces[ci].norm();
    }
    t.friction_demand[f] = fit.friction_demand;
    const Eigen::VectorXd& hinge = fit.hinge_torque;
    const Eigen::Matrix<double, 6, 1>& residual = fit.root_residual;
    std::copy(hinge.data(), hinge.data() + t.hinges, t.hinge_torque_nm.begin() + static_cast<size_t>(f) * t.hinges);
    t.joint_torque_nm[f] = hinge.size() ? hinge.cwiseAbs().maxCoeff() : 0;
    t.residual_force_n[f] = residual.head<3>().norm();
    t.residual_moment_nm[f] = residual.tail<3>().norm();
  }
  // The zero-moment point, where the needed wrench has no horizontal moment, from the wrench
  // averaged over ±50 ms: finite-difference accelerations make it jump by decimetres otherwise.
  const int half = std::max(1, static_cast<int>(std::lround(0.05 / motion.frame_time_s)));
  for (int f = 0; f < t.frames; ++f) {
    Eigen::Matrix<double, 6, 1> w = Eigen::Matrix<double, 6, 1>::Zero();
    const int a = std::max(0, f - half), b = std::min(t.frames - 1, f + half);
    for (int g = a; g <= b; ++g) w += wrenches[g] / (b - a + 1);
    t.support_polygon_m[f] = convex_hull(supports[f]);
    if (w[2] < 0.2 * t.weight_n) continue;
    const FloorPoint zmp{-w[4] / w[2], w[3] / w[2]};
    if (!supports[f].empty()) t.zmp_m[2 * f] = zmp[0], t.zmp_m[2 * f + 1] = zmp[1];
    if (!stands[f].empty()) t.zmp_outside_m[f] = distance_outside_hull_m(stands[f], zmp);
  }
  return t;
}

}  // namespace puppetry::sim
