// Foot contact labels from kinematics: height and horizontal speed, thresholds scaled to the
// creature's leg length, with hysteresis and minimum stance and swing durations.
#pragma once
#include <cstdint>
#include <vector>

#include "motion/motion.h"
#include "motion/roles.h"

namespace puppetry::motion {

struct ContactOptions {
  double height_fraction = 0.08;   // enter contact below this × leg length above the foot's ground level
  double speed_fraction = 0.15;    // … and slower than this × sqrt(g × leg length)
  double hysteresis = 1.5;         // leave contact only past this × both thresholds
  double min_stance_s = 0.05;      // shorter stances are dropped
  double min_swing_s = 0.05;       // shorter swings are filled
};

struct ContactLabels {
  std::vector<int> feet;              // joints
  int frames = 0;
  std::vector<uint8_t> contact;       // [foot * frames + frame]: 1 in contact
  std::vector<double> leg_length_m;   // per foot, the scale of its thresholds
  bool in_contact(int foot, int frame) const { return contact[static_cast<size_t>(foot) * frames + frame] != 0; }
  double duty_factor(int foot) const;  // fraction of frames in contact
  int stance_count(int foot) const;    // number of contact intervals
  int feet_down(int frame) const;      // feet in contact at that frame
};

// `motion` must be canonical (meters, Y-up, see normalise.h).
ContactLabels label_contacts(const Motion& motion, const Roles& roles, const ContactOptions& options = {});

}  // namespace puppetry::motion
