#include "sim/contact_fit.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace puppetry::sim {

namespace {

constexpr double kLoadedShare = 0.05;  // of the force scale (the weight): below it, the feet barely bear

// Root wrench residual of contact forces f_c = fn_c · (n + μ·a_c t1 + μ·b_c t2), floor normal +z.
struct RootWrenchResidual {
  const std::vector<FloorContact>* contacts;
  Eigen::Matrix<double, 6, 1> needed;
  double force_scale, moment_scale, mu;
  template <typename T>
  bool operator()(T const* const* params, T* residual) const {
    Eigen::Matrix<T, 6, 1> sum = Eigen::Matrix<T, 6, 1>::Zero();
    for (size_t c = 0; c < contacts->size(); ++c) {
      const T* p = params[c];
      const Eigen::Matrix<T, 3, 1> f(T(mu) * p[1] * p[0], T(mu) * p[2] * p[0], p[0]);
      sum += (*contacts)[c].map.topRows<6>().cast<T>() * f;
    }
    for (int i = 0; i < 6; ++i) residual[i] = (T(needed[i]) - sum[i]) / T(i < 3 ? force_scale : moment_scale);
    return true;
  }
};

}  // namespace

std::vector<SoleEnd> sole_ends(const Creature& c, const mjModel* m, const mjData* d, int foot) {
  const int geom = c.sole_geom[foot];
  const mjtNum* centre = d->geom_xpos + 3 * geom;
  const mjtNum* axis = d->geom_xmat + 9 * geom;  // row-major: the local z axis is column 2
  std::vector<SoleEnd> ends;
  if (m->geom_type[geom] == mjGEOM_BOX) {
    // The bottom face's corners (local z is up at rest).
    const mjtNum* size = m->geom_size + 3 * geom;
    for (double sx : {-1.0, 1.0}) {
      for (double sy : {-1.0, 1.0}) {
        mjtNum p[3];
        for (int i = 0; i < 3; ++i) p[i] = centre[i] + sx * size[0] * axis[3 * i] + sy * size[1] * axis[3 * i + 1] - size[2] * axis[3 * i + 2];
        ends.push_back({p[0], p[1], p[2]});
      }
    }
    return ends;
  }
  const double half = m->geom_type[geom] == mjGEOM_CAPSULE ? m->geom_size[3 * geom + 1] : 0;
  for (double e : half > 0 ? std::vector<double>{-half, half} : std::vector<double>{0}) {
    ends.push_back({centre[0] + e * axis[2], centre[1] + e * axis[5], centre[2] + e * axis[8] - m->geom_size[3 * geom]});
  }
  return ends;
}

std::vector<FloorContact> sole_floor_contacts(const Creature& c, const mjModel* m, const mjData* d, int foot) {
  std::vector<FloorContact> out;
  std::vector<mjtNum> qfrc(m->nv);
  for (const SoleEnd& e : sole_ends(c, m, d, foot)) {
    FloorContact fc{foot, e.x_m, e.y_m, Eigen::MatrixXd(m->nv, 3)};
    mjtNum point[3] = {e.x_m, e.y_m, 0};
    for (int a = 0; a < 3; ++a) {
      mjtNum force[3] = {0, 0, 0}, torque[3] = {0, 0, 0};
      force[a] = 1;
      std::fill(qfrc.begin(), qfrc.end(), 0);
      mj_applyFT(m, const_cast<mjData*>(d), force, torque, point, m->geom_bodyid[c.sole_geom[foot]], qfrc.data());
      for (int i = 0; i < m->nv; ++i) fc.map(i, a) = qfrc[i];
    }
    out.push_back(std::move(fc));
  }
  return out;
}

ContactFit fit_contact_forces(const std::vector<FloorContact>& contacts, const Eigen::VectorXd& needed, const ContactFitOptions& o) {
  const int nv = static_cast<int>(needed.size());
  ContactFit fit;
  fit.root_residual = needed.head<6>();
  fit.hinge_torque = needed.tail(nv - 6);
  if (contacts.empty()) return fit;
  std::vector<std::array<double, 3>> params(contacts.size(), {std::max(0.0, needed[2]) / contacts.size(), 0, 0});
  ceres::Problem problem;
  auto* cost = new ceres::DynamicAutoDiffCostFunction<RootWrenchResidual, 4>(
      new RootWrenchResidual{&contacts, needed.head<6>(), o.force_scale_n, o.moment_scale_nm, o.friction});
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
  so.max_num_iterations = o.max_iterations;
  so.linear_solver_type = ceres::DENSE_QR;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  for (size_t c = 0; c < contacts.size(); ++c) {
    const auto& p = params[c];
    const Eigen::Vector3d force(o.friction * p[1] * p[0], o.friction * p[2] * p[0], p[0]);
    fit.forces.push_back(force);
    fit.root_residual -= contacts[c].map.topRows<6>() * force;
    fit.hinge_torque -= contacts[c].map.bottomRows(nv - 6) * force;
    total += force;
  }
  // The net horizontal force over the net normal: the least grip any sharing of the load needs
  // (a lightly loaded contact's own ratio is whatever the solver left it). Nearly airborne, none.
  if (total.z() > kLoadedShare * o.force_scale_n) fit.friction_demand = std::hypot(total.x(), total.y()) / total.z();
  return fit;
}

}  // namespace puppetry::sim
