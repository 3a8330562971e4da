// Forward PD tracking: the creature's actuators chase the motion's joint angles under physics.
// With the assist, a harness on every body pulls the root onto the reference and its effort says
// how much help the motion needs; without it, the rollout says whether the creature stays up.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "motion/contacts.h"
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
  // With contact labels: the servo gains of a leg whose foot is in the air, × this (damping × its
  // square root). A swinging leg carries no load, so a stiff servo puts the foot where the motion
  // does; stance legs keep the compliance that absorbs the motion's small mismatches with the floor.
  // Capped per hinge at the MJCF generator's stability margin (stiffness × step² ≤ inertia / 4).
  double swing_stiffness = 4.0;
  // … and its targets this far ahead of the motion: what is left of the stiff servo's lag. Without
  // it the dog's walk fell after 2.3 s; with 5 to 15 ms it walked its whole 6 s.
  double swing_lead_s = 0.01;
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
// `contacts` (may be null): the motion's contact labels, one foot per sole of the creature, in
// order; they schedule the swing legs' servo gains.
TrackingTrace track(const Creature& creature, const motion::Motion& motion, const TrackingOptions& options = {},
                    const std::vector<double>* feed_forward = nullptr, const motion::ContactLabels* contacts = nullptr);

}  // namespace puppetry::sim
