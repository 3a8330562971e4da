#include <cmath>
#include <algorithm>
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

std::vector<motion::Vec3> moving_average(const std::vector<motion::Vec3>& v, int half) {
  std::vector<motion::Vec3> out(v.size(), motion::Vec3::Zero());
  const int n = static_cast<int>(v.size());
  for (int i = 0; i < n; ++i) {
    const int a = std::max(0, i - half), b = std::min(n - 1, i + half);
    for (int j = a; j <= b; ++j) out[i] += v[j];
    out[i] /= (b - a + 1);
  }
  return out;
}

namespace {

// Half the averaging window in frames: `smooth_s`, but a quarter of the clip at most (a game
// loop, a small creature's stride).
int path_half_window(const motion::Motion& m, double smooth_s) {
  return std::max(0, static_cast<int>(std::lround(std::min(smooth_s, m.duration_s() / 4) / m.frame_time_s / 2)));
}

}  // namespace

std::vector<motion::Vec3> smoothed_path(const motion::Motion& m, double smooth_s) {
  std::vector<motion::Vec3> p(m.frame_count());
  for (int f = 0; f < m.frame_count(); ++f) p[f] = {m.root_position(f).x(), 0, m.root_position(f).z()};
  return moving_average(p, path_half_window(m, smooth_s));
}

double path_speed_m_s(const motion::Motion& m, double smooth_s) {
  if (m.frame_count() < 2) return 0;
  const std::vector<motion::Vec3> p = smoothed_path(m, smooth_s);
  // The ends average over half a window only, which shortens the path there: measure between them.
  const int n = static_cast<int>(p.size()), half = path_half_window(m, smooth_s);
  const int first = n > 2 * half + 2 ? half : 0, last = n > 2 * half + 2 ? n - 1 - half : n - 1;
  double length = 0;
  for (int f = first + 1; f <= last; ++f) length += (p[f] - p[f - 1]).norm();
  return length / ((last - first) * m.frame_time_s);
}

}  // namespace puppetry::metrics
