#include "sim/dynamics.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <limits>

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

// Root wrench residual of contact forces f_c = fn_c · (n + a_c t1 + b_c t2), with the contacts'
// 6×3 maps to the root's generalised force (world force, then moment), all scaled.
struct RootWrenchResidual {
  const std::vector<Eigen::Matrix<double, 6, 3>>* maps;
  Eigen::Matrix<double, 6, 1> needed;  // generalised root force the motion needs
  double force_scale, moment_scale, mu;
  template <typename T>
  bool operator()(T const* const* params, T* residual) const {
    Eigen::Matrix<T, 6, 1> sum = Eigen::Matrix<T, 6, 1>::Zero();
    for (size_t c = 0; c < maps->size(); ++c) {
      const T* p = params[c];
      Eigen::Matrix<T, 3, 1> f(T(mu) * p[1] * p[0], T(mu) * p[2] * p[0], p[0]);  // floor normal +z
      sum += (*maps)[c].cast<T>() * f;
    }
    for (int i = 0; i < 6; ++i) {
      residual[i] = (T(needed[i]) - sum[i]) / T(i < 3 ? force_scale : moment_scale);
    }
    return true;
  }
};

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
  const int root = c.body_of_joint[0];
  std::vector<Eigen::Matrix<double, 6, 1>> wrenches(t.frames);
  std::vector<std::vector<FloorPoint>> supports(t.frames);
  t.hinges = m->nv - 6;
  t.hinge_torque_nm.assign(static_cast<size_t>(t.frames) * t.hinges, 0);
  std::vector<mjtNum> qfrc(m->nv);
  for (int f = 0; f < t.frames; ++f) {
    std::copy_n(&s.qpos[static_cast<size_t>(f) * s.nq], s.nq, d->qpos);
    std::copy_n(&s.qvel[static_cast<size_t>(f) * s.nv], s.nv, d->qvel);
    std::copy_n(&s.qacc[static_cast<size_t>(f) * s.nv], s.nv, d->qacc);
    mj_inverse(m.get(), d.get());
    Eigen::Matrix<double, 6, 1> needed;
    for (int i = 0; i < 6; ++i) needed[i] = d->qfrc_inverse[i];
    // Each planted sole's map from a world force at its floor point to the root's generalised force.
    std::vector<Eigen::Matrix<double, 6, 3>> maps;
    std::vector<Eigen::MatrixXd> full_maps;  // the same, onto every dof
    std::vector<int> feet;
    std::vector<FloorPoint> support;
    for (int k = 0; k < t.feet; ++k) {
      // Contact points on the floor under the sole: its two ends for a flat sole (heel and toe,
      // so a foot can carry a moment), its centre for a paw.
      const int geom = c.sole_geom[k];
      const mjtNum* centre = d->geom_xpos + 3 * geom;
      const mjtNum* axis = d->geom_xmat + 9 * geom;  // row-major: the local z axis is column 2
      const double half = m->geom_type[geom] == mjGEOM_CAPSULE ? m->geom_size[3 * geom + 1] : 0;
      const std::vector<double> ends = half > 0 ? std::vector<double>{-half, half} : std::vector<double>{0};
      // The support polygon takes every sole near the floor: the labels leave out slow or rolling feet.
      for (double end : ends) {
        if (centre[2] + end * axis[8] - m->geom_size[3 * geom] < o.support_height_m) {
          support.push_back({centre[0] + end * axis[2], centre[1] + end * axis[5]});
        }
      }
      if (!labels.in_contact(k, f)) continue;
      for (double end : ends) {
        mjtNum point[3] = {centre[0] + end * axis[2], centre[1] + end * axis[5], 0};
        Eigen::MatrixXd full(m->nv, 3);
        for (int a = 0; a < 3; ++a) {
          mjtNum force[3] = {0, 0, 0}, torque[3] = {0, 0, 0};
          force[a] = 1;
          std::fill(qfrc.begin(), qfrc.end(), 0);
          mj_applyFT(m.get(), d.get(), force, torque, point, m->geom_bodyid[geom], qfrc.data());
          for (int i = 0; i < m->nv; ++i) full(i, a) = qfrc[i];
        }
        maps.push_back(full.topRows<6>());
        full_maps.push_back(full);
        feet.push_back(k);
      }
    }
    wrenches[f] = world_wrench(d.get(), root, needed);
    t.needed_force_n[f] = needed.head<3>().norm();
    supports[f] = support;
    Eigen::Matrix<double, 6, 1> residual = needed;
    Eigen::VectorXd hinge(m->nv - 6);
    for (int i = 6; i < m->nv; ++i) hinge[i - 6] = d->qfrc_inverse[i];
    if (!maps.empty()) {
      std::vector<std::array<double, 3>> params(maps.size(), {t.weight_n / maps.size(), 0, 0});
      ceres::Problem problem;
      auto* cost = new ceres::DynamicAutoDiffCostFunction<RootWrenchResidual, 4>(
          new RootWrenchResidual{&maps, needed, t.weight_n, t.weight_n * t.leg_length_m, o.friction});
      std::vector<double*> blocks;
      for (auto& p : params) {
        cost->AddParameterBlock(3);
        blocks.push_back(p.data());
      }
      cost->SetNumResiduals(6);
      problem.AddResidualBlock(cost, nullptr, blocks);
      for (double* b : blocks) {
        problem.SetParameterLowerBound(b, 0, 0.0);
        for (int i = 1; i < 3; ++i) {
          problem.SetParameterLowerBound(b, i, -M_SQRT1_2);
          problem.SetParameterUpperBound(b, i, M_SQRT1_2);
        }
      }
      ceres::Solver::Options so;
      so.max_num_iterations = 50;
      so.linear_solver_type = ceres::DENSE_QR;
      so.logging_type = ceres::SILENT;
      ceres::Solver::Summary summary;
      ceres::Solve(so, &problem, &summary);
      for (size_t ci = 0; ci < maps.size(); ++ci) {
        const auto& p = params[ci];
        const Eigen::Vector3d force(o.friction * p[1] * p[0], o.friction * p[2] * p[0], p[0]);
        residual -= maps[ci] * force;
        hinge -= full_maps[ci].bottomRows(m->nv - 6) * force;
        t.contact_force_n[static_cast<size_t>(f) * t.feet + feet[ci]] += force.norm();
        if (p[0] > 1e-3 * t.weight_n) {
          t.friction_demand[f] = std::max(t.friction_demand[f], o.friction * std::hypot(p[1], p[2]));
        }
      }
    }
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
    if (supports[f].empty() || w[2] < 0.2 * t.weight_n) continue;
    t.zmp_outside_m[f] = distance_outside_hull_m(supports[f], {-w[4] / w[2], w[3] / w[2]});
  }
  return t;
}

}  // namespace puppetry::sim
