#include "transfer/analysis.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "transfer/body.h"

namespace puppetry::transfer {

motion::Quat yaw_quat(double yaw_rad) { return {std::cos(yaw_rad / 2), 0, std::sin(yaw_rad / 2), 0}; }

std::vector<double> heading_yaw_rad(const motion::Motion& m, const motion::Roles& roles, const motion::Poses& poses,
                                    double smooth_s) {
  const int F = m.frame_count();
  std::vector<motion::Vec3> dir(F, motion::Vec3::Zero());
  std::vector<bool> known(F, false);
  for (int f = 0; f < F; ++f) {
    const std::optional<double> yaw = facing_yaw_rad(m.skeleton, roles, &poses.positions[static_cast<size_t>(f) * poses.points()]);
    if (yaw) dir[f] = {std::sin(*yaw), 0, std::cos(*yaw)}, known[f] = true;
  }
  // Unknown frames take the nearest known one's before them (after, at the start); with none at
  // all, the root's travel or +Z.
  int last = -1, first = -1;
  for (int f = 0; f < F; ++f) {
    if (known[f]) last = f, first = first < 0 ? f : first;
    else if (last >= 0) dir[f] = dir[last];
  }
  for (int f = 0; f < first; ++f) dir[f] = dir[first];
  if (first < 0) {
    const motion::Vec3 travel = m.root_position(F - 1) - m.root_position(0);
    const double yaw = std::hypot(travel.x(), travel.z()) > 0.1 ? std::atan2(travel.x(), travel.z()) : 0;
    dir.assign(F, {std::sin(yaw), 0, std::cos(yaw)});
  }
  const int half = std::max(0, static_cast<int>(std::lround(smooth_s / m.frame_time_s / 2)));
  const std::vector<motion::Vec3> smooth = metrics::moving_average(dir, half);
  std::vector<double> yaw(F, 0.0);
  for (int f = 0; f < F; ++f) {
    const motion::Vec3 d = smooth[f].squaredNorm() > 1e-12 ? smooth[f] : dir[f];
    yaw[f] = std::atan2(d.x(), d.z());
    if (f > 0) yaw[f] = yaw[f - 1] + std::remainder(yaw[f] - yaw[f - 1], 2 * motion::kPi);
  }
  return yaw;
}

const models::GaitSpec& gait_for(models::BodyKind kind, double froude, bool walking) {
  const models::GaitSpec* best = nullptr;
  double nearest = std::numeric_limits<double>::infinity();
  for (int pass = 0; pass < 2 && !best; ++pass) {
    for (const models::GaitSpec& g : models::gaits_for(kind)) {
      if (!g.stepping || (pass == 0 && walking != (g.gait_class == models::GaitClass::Walk))) continue;
      const double d = std::abs(std::log(std::max(froude, 1e-3) / g.froude));
      if (d < nearest) nearest = d, best = &g;
    }
  }
  return *best;
}

StrideClock stride_clock(const motion::ContactLabels& labels, int foot, double frame_time_s, double default_period_s) {
  StrideClock c;
  const int F = labels.frames;
  std::vector<int> td;
  for (int f = 1; f < F; ++f) {
    if (labels.in_contact(foot, f) && !labels.in_contact(foot, f - 1)) td.push_back(f);
  }
  c.phase.resize(F);
  if (td.size() < 2) {
    const double first = td.empty() ? 0 : td[0];
    for (int f = 0; f < F; ++f) c.phase[f] = (f - first) * frame_time_s / default_period_s;
    return c;
  }
  c.stepping = true;
  size_t i = 0;
  for (int f = 0; f < F; ++f) {
    while (i + 2 < td.size() && f >= td[i + 1]) ++i;
    c.phase[f] = i + static_cast<double>(f - td[i]) / (td[i + 1] - td[i]);
  }
  return c;
}

double frame_at_phase(const StrideClock& c, double phase) {
  const int F = static_cast<int>(c.phase.size());
  const double span = c.phase.back() - c.phase.front();
  if (span > 1) {
    while (phase < c.phase.front()) phase += std::floor(span);
    while (phase > c.phase.back()) phase -= std::floor(span);
  }
  phase = std::clamp(phase, c.phase.front(), c.phase.back());
  const auto it = std::lower_bound(c.phase.begin(), c.phase.end(), phase);
  const int b = std::clamp(static_cast<int>(it - c.phase.begin()), 1, F - 1), a = b - 1;
  const double d = c.phase[b] - c.phase[a];
  return a + (d > 0 ? (phase - c.phase[a]) / d : 0);
}


}  // namespace puppetry::transfer
