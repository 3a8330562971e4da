// What the methods read off a source clip: its heading over time, its speed along the path it
// travels, and the target gait its Froude number calls for.
#pragma once
#include <vector>

#include "metrics/gait_timing.h"
#include "models/gait.h"
#include "motion/contacts.h"
#include "motion/fk.h"
#include "motion/motion.h"
#include "motion/roles.h"

namespace puppetry::transfer {

using metrics::path_speed_m_s;
using metrics::smoothed_path;

// Per frame, the body's yaw (radians, unwrapped) from its sides (facing_yaw_rad), averaged over
// `smooth_s` so a pelvis's twist within a stride stays in the pose; frames whose sides cannot be
// read take their neighbours'.
std::vector<double> heading_yaw_rad(const motion::Motion& motion, const motion::Roles& roles, const motion::Poses& poses,
                                    double smooth_s = 0.5);

// The stepping gait of `kind` whose default Froude number is nearest `froude` (on a log scale).
const models::GaitSpec& gait_for_froude(models::BodyKind kind, double froude);

motion::Quat yaw_quat(double yaw_rad);

// A foot's stride clock from its touchdowns: phase in strides at every frame, extrapolated past
// the first and last with their strides' lengths; with fewer than two touchdowns it runs at
// `default_period_s` from the first (or frame 0).
struct StrideClock {
  std::vector<double> phase;  // per frame
  bool stepping = false;      // two touchdowns or more
};
StrideClock stride_clock(const motion::ContactLabels& labels, int foot, double frame_time_s, double default_period_s);

// The frame (fractional) at which the clock reads `phase`, within the clip: earlier than the
// clip's start wraps by whole strides.
double frame_at_phase(const StrideClock& clock, double phase);


}  // namespace puppetry::transfer
