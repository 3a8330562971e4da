// Inverse dynamics: what it takes to move exactly as the motion does. Generalised forces from
// mj_inverse with constraints off, then, per frame, a Ceres fit of contact forces at the planted
// feet (non-negative, inside friction pyramids). What the contacts cannot explain is the residual
// root wrench: the "hand of God" the motion needs.
#pragma once
#include <cstdint>
#include <vector>

#include "motion/contacts.h"
#include "sim/model.h"
#include "sim/support.h"

namespace puppetry::sim {

struct InverseDynamicsOptions {
  double friction = 0.9;       // friction coefficient of the pyramid
  int smooth_frames = 2;       // half-width of the moving average on velocities and accelerations
  double support_height_m = 0.03;  // sole points this close to the floor make the support polygon
};

struct InverseDynamicsTrace {
  int frames = 0, feet = 0;
  double weight_n = 0;                       // m·g
  double leg_length_m = 0;                   // moment scale
  std::vector<double> needed_force_n;        // per frame: |external force the motion needs| = m·|c̈ − g|
  std::vector<double> residual_force_n;      // per frame: |root force the contacts cannot give|
  std::vector<double> residual_moment_nm;    // per frame: |root moment the contacts cannot give|
  std::vector<double> contact_force_n;       // [frame * feet + foot]: fitted contact force magnitude
  std::vector<double> friction_demand;       // per frame: |net tangential| / net normal force of the feet (0 nearly airborne)
  std::vector<double> joint_torque_nm;       // per frame: largest |hinge torque|
  // Per frame: how far the zero-moment point of the wrench the motion needs lies outside the hull
  // of the soles near the floor and the labelled feet (0 inside); NaN with none or under 20% body weight.
  std::vector<double> zmp_outside_m;
  std::vector<double> zmp_m;                 // [frame * 2]: that point on the floor (MuJoCo x, y); NaN with no sole near the floor
  std::vector<std::vector<FloorPoint>> support_polygon_m;  // per frame: the hull of the soles near the floor (counter-clockwise)
  int hinges = 0;
  std::vector<double> hinge_torque_nm;       // [frame * hinges + i]: the torques that, with the fitted contacts, make the motion
};

// `labels` are the contact labels of `motion` with one foot per sole of the creature, in order.
InverseDynamicsTrace inverse_dynamics(const Creature& creature, const motion::Motion& motion,
                                      const motion::ContactLabels& labels, const InverseDynamicsOptions& options = {});

// qpos, qvel and qacc per frame ([frame * nq] / [frame * nv]) by finite differences of the
// motion's poses on the model, smoothed.
struct StateTrajectory {
  int frames = 0, nq = 0, nv = 0;
  std::vector<double> qpos, qvel, qacc;
};
StateTrajectory state_trajectory(const Creature& creature, const motion::Motion& motion, int smooth_frames);

}  // namespace puppetry::sim
