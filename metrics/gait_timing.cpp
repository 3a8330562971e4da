#include "metrics/gait_timing.h"

namespace puppetry::metrics {

GaitTiming gait_timing(const motion::ContactLabels& labels, double dt) {
  GaitTiming out;
  for (size_t i = 0; i < labels.feet.size(); ++i) {
    const int foot = static_cast<int>(i);
    LimbTiming limb;
    int stance_frames = 0, stances = 0;
    for (int f = 0; f < labels.frames; ++f) {
      const bool on = labels.in_contact(foot, f);
      if (on && f > 0 && !labels.in_contact(foot, f - 1)) limb.touchdowns.push_back(f);
      if (on && (f == 0 || !labels.in_contact(foot, f - 1))) ++stances;
      stance_frames += on;
    }
    if (stances > 0) limb.mean_stance_s = stance_frames * dt / stances;
    if (limb.touchdowns.size() >= 2) {
      const int first = limb.touchdowns.front(), last = limb.touchdowns.back();
      limb.stride_hz = (limb.touchdowns.size() - 1) / ((last - first) * dt);
      int down = 0;
      for (int f = first; f < last; ++f) down += labels.in_contact(foot, f);
      limb.duty_factor = static_cast<double>(down) / (last - first);
    } else {
      limb.duty_factor = labels.frames > 0 ? static_cast<double>(stance_frames) / labels.frames : 0;
    }
    out.limbs.push_back(limb);
  }
  return out;
}

}  // namespace puppetry::metrics
