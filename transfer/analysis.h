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

// The stepping gait of `kind` for a source moving at `froude`: among the walks when the source
// walks (its feet down over half the time), else among the others, the one whose default Froude
// number is nearest (log scale); any stepping gait when the class has none. A brisk human walk at
// Fr 0.5 is a dog's walk, not its trot: the gait table's defaults (0.15, 0.5) put the boundary at
// 0.27, where humans and dogs both still walk.
const models::GaitSpec& gait_for(models::BodyKind kind, double froude, bool walking);

// A source walks when its feet are down more than half the time (duty factor ≥ 0.5: no flight).
constexpr double kWalkingDutyFactor = 0.5;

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
