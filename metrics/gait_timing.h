// Gait timing from contact labels: per limb, touchdowns, stride frequency and duty factor.
#pragma once
#include <vector>

#include "motion/contacts.h"

namespace puppetry::metrics {

struct LimbTiming {
  std::vector<int> touchdowns;   // frames where a stance begins (not the clip's first frame)
  double stride_hz = 0;          // touchdowns per second between the first and last touchdown; 0 with fewer than two
  double duty_factor = 0;        // fraction of those whole strides in contact; all frames when fewer than two
  double mean_stance_s = 0;
};

struct GaitTiming {
  std::vector<LimbTiming> limbs;  // parallel to ContactLabels::feet
};

GaitTiming gait_timing(const motion::ContactLabels& labels, double frame_time_s);

// Centred moving average over `half` frames each side, the ends over what they have.
std::vector<motion::Vec3> moving_average(const std::vector<motion::Vec3>& values, int half);

// Horizontal root positions averaged over `smooth_s` (a stride's sway out), per frame; over a
// quarter of the clip at most, so a short clip keeps its travel.
std::vector<motion::Vec3> smoothed_path(const motion::Motion& motion, double smooth_s = 0.5);

// Mean speed along that path: its length over the clip's duration. A clip walking a full circle
// is not standing still (net displacement read it as 0).
double path_speed_m_s(const motion::Motion& motion, double smooth_s = 0.5);

}  // namespace puppetry::metrics
