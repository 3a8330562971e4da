// Floor contact forces that best provide a needed generalised force: the core of inverse dynamics
// (offline, at the labelled feet) and of the inverse-dynamics tracking controller (online, at the
// soles that touch). Forces are non-negative along the floor normal and inside friction pyramids.
#pragma once
#include <Eigen/Dense>
#include <vector>

#include "sim/model.h"

namespace puppetry::sim {

// A point on the floor under a sole, and how a world force there enters every dof.
struct FloorContact {
  int foot = -1;
  double x_m = 0, y_m = 0;
  Eigen::MatrixXd map;  // nv × 3: generalised force per unit world force (x, y, z)
};

// The lowest points of foot `k`'s sole with `d`'s kinematics: its two ends for a flat sole (heel
// and toe, so a foot can carry a moment), its centre for a paw.
struct SoleEnd {
  double x_m = 0, y_m = 0, height_m = 0;
};
std::vector<SoleEnd> sole_ends(const Creature& creature, const mjModel* m, const mjData* d, int foot);
// The floor points under those ends, with their maps into the dofs.
std::vector<FloorContact> sole_floor_contacts(const Creature& creature, const mjModel* m, const mjData* d, int foot);

struct ContactFitOptions {
  double friction = 0.9;
  double force_scale_n = 1;     // residual weights: the root force in these units…
  double moment_scale_nm = 1;   // …and its moment in these
  int max_iterations = 50;
};

struct ContactFit {
  std::vector<Eigen::Vector3d> forces;      // per contact, world
  Eigen::Matrix<double, 6, 1> root_residual;  // what the contacts leave of the root's needed force
  Eigen::VectorXd hinge_torque;             // needed hinge forces minus the contacts' share
  double friction_demand = 0;               // |net tangential| / net normal (0 when they bear under 5 % of the scale)
};

// `needed` (nv): generalised force the motion needs (mj_inverse with constraints off).
ContactFit fit_contact_forces(const std::vector<FloorContact>& contacts, const Eigen::VectorXd& needed,
                              const ContactFitOptions& options);

}  // namespace puppetry::sim
