#include "models/gait_path.h"

#include <algorithm>
#include <cmath>

namespace puppetry::models {

namespace {

double smoothstep(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * (3 - 2 * s);
}

Vec3 forward(double heading_rad) { return Vec3(std::sin(heading_rad), 0, std::cos(heading_rad)); }

Vec3 yaw_rotate(double heading_rad, const Vec3& v) {
  const double c = std::cos(heading_rad), s = std::sin(heading_rad);
  return Vec3(c * v.x() + s * v.z(), v.y(), -s * v.x() + c * v.z());
}

uint64_t splitmix(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

}  // namespace

double seeded_noise(uint64_t seed, uint64_t a, uint64_t b) {
  const uint64_t h = splitmix(splitmix(splitmix(seed) ^ a) ^ (b * 0x632be59bd9b4e019ull));
  return static_cast<double>(h >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

BodyPath::BodyPath(const GaitOptions& o, double speed_m_s, double settle_s, double t_min_s, double t_max_s)
    : t_min_s_(t_min_s), start_(o.start), stop_(o.stop) {
  const double moving_s = o.seconds;
  // Ramps take a second or a third of the clip; a stop leaves time for the feet to settle.
  ramp_s_ = std::min(1.0, moving_s / 3);
  stop_at_s_ = stop_ ? o.seconds - std::min(settle_s, moving_s / 3) : t_max_s;
  dt_s_ = 1.0 / (8 * o.fps);
  const int n = static_cast<int>(std::ceil((t_max_s - t_min_s) / dt_s_)) + 2;
  positions_.assign(n, Vec3::Zero());
  headings_.assign(n, 0);
  const int zero = static_cast<int>(std::lround(-t_min_s / dt_s_));
  t_min_s_ = -zero * dt_s_;  // so that sample `zero` is exactly t = 0
  // Midpoint integration outward from t = 0 in both directions.
  for (int k = zero + 1; k < n; ++k) {
    const double tm = t_min_s_ + (k - 0.5) * dt_s_, r = speed_factor(tm);
    headings_[k] = headings_[k - 1] + o.yaw_rate_rad_s * r * dt_s_;
    const double mid_heading = 0.5 * (headings_[k] + headings_[k - 1]);
    positions_[k] = positions_[k - 1] + speed_m_s * r * dt_s_ * forward(mid_heading);
  }
  for (int k = zero - 1; k >= 0; --k) {
    const double tm = t_min_s_ + (k + 0.5) * dt_s_, r = speed_factor(tm);
    headings_[k] = headings_[k + 1] - o.yaw_rate_rad_s * r * dt_s_;
    const double mid_heading = 0.5 * (headings_[k] + headings_[k + 1]);
    positions_[k] = positions_[k + 1] - speed_m_s * r * dt_s_ * forward(mid_heading);
  }
}

double BodyPath::speed_factor(double t) const {
  double r = 1;
  if (start_) r *= t <= 0 ? 0 : smoothstep(t / ramp_s_);
  if (stop_) r *= smoothstep((stop_at_s_ - t) / ramp_s_);
  return r;
}

Vec3 BodyPath::position(double t) const {
  const double x = std::clamp((t - t_min_s_) / dt_s_, 0.0, static_cast<double>(positions_.size() - 1));
  const size_t k = std::min(static_cast<size_t>(x), positions_.size() - 2);
  const double w = x - k;
  return (1 - w) * positions_[k] + w * positions_[k + 1];
}

double BodyPath::heading_rad(double t) const {
  const double x = std::clamp((t - t_min_s_) / dt_s_, 0.0, static_cast<double>(headings_.size() - 1));
  const size_t k = std::min(static_cast<size_t>(x), headings_.size() - 2);
  const double w = x - k;
  return (1 - w) * headings_[k] + w * headings_[k + 1];
}

std::vector<Stance> plan_stances(const GaitSpec& spec, const GaitOptions& o, const BodyPath& path, int leg,
                                 const Vec3& neutral, double f, double beta, double stride_m, double leg_length_m) {
  std::vector<Stance> stances;
  if (!spec.stepping) {
    stances.push_back({-1e9, 1e9, path.position(0) + yaw_rotate(path.heading_rad(0), neutral), path.heading_rad(0)});
    return stances;
  }
  const double td = spec.touchdown[leg];
  const long first = static_cast<long>(std::floor(o.phase - td - 2)), last = static_cast<long>(std::ceil(o.phase - td + f * o.seconds + 2));
  for (long n = first; n <= last; ++n) {
    Stance s;
    s.on_s = (n + td - o.phase) / f;
    s.off_s = s.on_s + beta / f;
    const double mid = 0.5 * (s.on_s + s.off_s), r = path.speed_factor(mid);
    s.yaw_rad = path.heading_rad(mid);
    // Natural variation: footholds a little long or short and in or out, never while standing.
    const Vec3 jitter(0.01 * leg_length_m * seeded_noise(o.seed, 2 * leg + 1, n), 0,
                      0.015 * stride_m * seeded_noise(o.seed, 2 * leg, n));
    s.plant = path.position(mid) + yaw_rotate(s.yaw_rad, neutral + r * jitter);
    if (!stances.empty() && (stances.back().plant - s.plant).norm() < 1e-3 &&
        std::abs(stances.back().yaw_rad - s.yaw_rad) < 1e-3) {
      stances.back().off_s = s.off_s;  // the same spot again: the foot stays down
      continue;
    }
    stances.push_back(s);
  }
  // Standing still before a start: the foot is down at t = 0 and first lifts after it (a step
  // planned to begin earlier joins the standing stance). After a stop it stays down to the end.
  if (o.start && !stances.empty()) {
    stances.front().on_s = std::min(stances.front().on_s, -1e9);
    while (stances.size() > 1 && stances.front().off_s < 0) {
      stances.front().off_s = stances[1].off_s;
      stances.erase(stances.begin() + 1);
    }
  }
  if (o.stop && !stances.empty()) stances.back().off_s = std::max(stances.back().off_s, 1e9);
  return stances;
}

}  // namespace puppetry::models
