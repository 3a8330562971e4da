// The gait method (retarget.h): the source's gait read span by span (idle, sit, stepping; per span
// its speed along the path, stride frequency, duty factor and turning) drives the target's
// procedural gait generator at the same Froude number, the stride frequency scaled by √(Ls/Lt);
// spans are generated in phase, placed end to start, cross-faded, and their feet locked.
#pragma once
#include <string>
#include <vector>

#include "models/gait.h"
#include "motion/motion.h"
#include "transfer/body.h"

namespace puppetry::transfer {

struct GaitSpan {
  int begin = 0, end = 0;        // source frames [begin, end)
  models::GaitClass gait_class = models::GaitClass::Walk;  // Idle, Sit or a stepping class (Walk)
  bool stepping = false;
  double speed_m_s = 0;          // along the path
  double froude = 0;
  double stride_hz = 0;          // 0: not measured
  double duty_factor = 0;
  double yaw_rate_rad_s = 0;
  // Seconds from the span's start to the first touchdown of the source's left hindmost foot (the
  // foot the generator's phase 0 belongs to); -1 when it does not touch down in the span.
  double first_touchdown_s = -1;
  double first_liftoff_s = -1;   // the same foot's first lift-off, for a span that starts mid-stance
};

// Spans of at least `min_span_s` of one activity, in order, covering the clip.
std::vector<GaitSpan> gait_spans(const motion::Motion& source, const Body& source_body, double min_span_s = 0.75);

struct RetargetResult;
struct RetargetOptions;
RetargetResult retarget_gait(const motion::Motion& source, const Body& source_body, const Body& target,
                             const RetargetOptions& options);

}  // namespace puppetry::transfer
