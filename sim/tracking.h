// Forward PD tracking: the creature's actuators chase the motion's joint angles under physics.
// With the assist, a harness on every body pulls the root onto the reference and its effort says
// how much help the motion needs; without it, the rollout says whether the creature stays up.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "sim/model.h"

namespace puppetry::sim {

struct TrackingOptions {
  bool assist = false;
  double assist_hz = 2.0;           // natural frequency of the harness's pull on the root
  double max_root_error = 0.5;      // × leg length: further from the reference root ends the rollout
  double max_tilt_rad = 1.0;        // root orientation error that ends the rollout
  // Balance from the legs, not from outside: the root's error becomes forces (and, for flat soles,
  // moments) the touching soles push with, mapped to joint torques through the legs' Jacobians
  // (virtual model control).
  bool balance = true;
  double balance_hz = 1.5;
};

struct TrackingTrace {
  int frames = 0;
  int survived_frames = 0;          // frames tracked before a termination (all of them when none)
  std::string failure;              // why it ended early ("" when it did not)
  double weight_n = 0;
  std::vector<double> tracking_error_m;   // per frame: mean distance of the bodies from the reference
  std::vector<double> root_error_m;       // per frame: distance of the root from the reference's
  std::vector<double> tilt_rad;           // per frame: root orientation error
  std::vector<double> assist_force_n;     // per frame: |net force of the assist harness| (0 without assist)
  std::vector<double> assist_moment_nm;   // per frame: |its net moment about the root|
  int feet = 0;
  std::vector<uint8_t> sole_contact;      // [frame * feet + foot]: the sole pushes on the floor with over 2% of m·g
  double steps_per_second = 0;            // simulation speed of this rollout (wall clock)
};

// `feed_forward` (may be null): hinge torques per frame from inverse_dynamics, added to the PD.
TrackingTrace track(const Creature& creature, const motion::Motion& motion, const TrackingOptions& options = {},
                    const std::vector<double>* feed_forward = nullptr);

}  // namespace puppetry::sim
