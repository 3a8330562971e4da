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

}  // namespace puppetry::metrics
