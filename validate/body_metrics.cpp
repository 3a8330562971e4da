#include "validate/body_metrics.h"

#include <algorithm>
#include <cmath>

#include "validate/grading.h"
#include "motion/stats.h"

namespace puppetry::validate {

namespace {
constexpr double kG = 9.81;
constexpr double kSlackRad = 2 * M_PI / 180;  // the Euler decomposition's rounding
constexpr double kSupportMargin = 0.2;        // × leg length: feet have width, accelerations are filtered
constexpr double kMinFlight_s = 0.04;         // shorter is a flicker, not a flight
constexpr double kFloatWindow_s = 1.0;         // nothing stays in the air this long
}  // namespace

Metric joint_limits_metric(const sim::ReplayTrace& replay, const motion::Skeleton& skeleton, int half_window) {
  if (replay.limited_hinges == 0) {
    return not_applicable("joint_limits", "no limits");
  }
  std::vector<int> over_by_joint(skeleton.joint_count(), 0);
  int over = 0;
  for (int f = 0; f < replay.frames; ++f) {
    if (replay.limit_excess_rad[f] <= kSlackRad) continue;
    ++over;
    if (replay.limit_joint[f] >= 0) ++over_by_joint[replay.limit_joint[f]];
  }
  const int most = static_cast<int>(std::max_element(over_by_joint.begin(), over_by_joint.end()) - over_by_joint.begin());
  Metric limits = grade("joint_limits", static_cast<double>(over) / replay.frames,
                         over ? "most often " + skeleton.joints[most].name : std::string());
  mark_worst(limits, replay.limit_excess_rad, half_window);
  return limits;
}

// The zero-moment point of the needed wrench against the soles' polygon. Frames where another
// part touches the floor are left out: sitting or lying, the body supports too.
Metric cop_support_metric(const sim::InverseDynamicsTrace& id, const sim::ReplayTrace& replay, double leg_m, int half_window) {
  const double support_margin_m = kSupportMargin * leg_m;
  std::vector<double> outside(replay.frames, 0);
  int supported = 0, unsupported = 0;
  for (int f = 0; f < replay.frames; ++f) {
    if (!std::isfinite(id.zmp_outside_m[f]) || replay.other_touch[f]) continue;
    ++supported;
    outside[f] = id.zmp_outside_m[f];
    unsupported += outside[f] > support_margin_m;
  }
  if (supported == 0) {
    return not_applicable("cop_support", "no stance frames");
  }
  Metric cop = grade("cop_support", static_cast<double>(unsupported) / supported, "0.2·leg = " + fmt_cm(support_margin_m));
  mark_worst(cop, outside, half_window);
  return cop;
}

// From the whole body's lowest point, not the contact labels: the labels take each foot's ground
// from its own lowest frames, so a clip that floats (or sinks) over part of its length reads there
// as "not in contact", and a label-based float is blind to it. Nothing stays in the air for a whole
// second (that is a 1.2 m jump), so the lowest point's floor over every second-long window is the
// float, and the worst window is the metric.
Metric float_metric(const motion::Motion& motion, const motion::Poses& poses, const models::BodySpec& spec,
                    const sim::ReplayTrace& replay, int half_window) {
  const int frames = motion.frame_count(), feet = static_cast<int>(spec.feet.size());
  std::vector<double> lowest(frames, 0), series(frames, 0);
  for (int f = 0; f < frames; ++f) {
    double y = 1e300;
    for (int k = 0; k < feet; ++k) y = std::min(y, replay.sole_height_m[static_cast<size_t>(f) * feet + k]);
    for (int p = 0; p < poses.points(); ++p) y = std::min(y, poses.position(f, p).y());
    if (replay.other_touch[f]) y = std::min(y, 0.0);  // lying: the trunk's shapes are on the floor, its joints above
    lowest[f] = y;
  }
  const int reach = std::max(1, static_cast<int>(std::lround(kFloatWindow_s / 2 / motion.frame_time_s)));
  double worst = 0;
  for (int f = 0; f < frames; ++f) {
    double y = 1e300;
    for (int g = std::max(0, f - reach); g <= std::min(frames - 1, f + reach); ++g) y = std::min(y, lowest[g]);
    series[f] = std::max(0.0, y);
    worst = std::max(worst, series[f]);
  }
  Metric m = grade("float", worst);
  mark_worst(m, series, half_window);
  return m;
}

// In flight the centre of mass falls freely, so the external force the motion needs is m·‖c̈ − g‖.
// Flight is told by heights, not labels (labels end before a foot leaves): every foot moving, and
// its lowest point (its joints, the one above it for the heel, its end sites) clear of its own
// stance height, the 5th percentile, as a planted foot rolls heel to toe. A foot that stands still
// is planted however high: capture floors drift by centimetres.
Metric flight_metric(const motion::Motion& motion, const motion::Poses& poses, const models::BodySpec& spec,
                     const sim::ReplayTrace& replay, const sim::InverseDynamicsTrace& id, double leg_m, int half_window) {
  const int frames = motion.frame_count(), feet = static_cast<int>(spec.feet.size());
  const double dt = motion.frame_time_s, speed_scale = std::sqrt(kG * leg_m);
  const double clear_m = 0.03 + 0.02 * leg_m;
  std::vector<std::vector<double>> lowest_m(feet, std::vector<double>(frames));
  std::vector<double> planted_m(feet, 0);
  for (int k = 0; k < feet; ++k) {
    std::vector<int> points = motion.skeleton.subtree_points(spec.feet[k]);
    if (motion.skeleton.joints[spec.feet[k]].parent >= 0) points.push_back(motion.skeleton.joints[spec.feet[k]].parent);
    for (int f = 0; f < frames; ++f) {
      double low = poses.position(f, points[0]).y();
      for (int p : points) low = std::min(low, poses.position(f, p).y());
      lowest_m[k][f] = low;
    }
    planted_m[k] = motion::percentile(lowest_m[k], 0.05);
  }
  const double still_m_s = 0.2 * speed_scale;
  auto airborne = [&](int f) {
    if (replay.other_touch[f]) return false;  // lying or sitting: the body is on the floor
    for (int k = 0; k < feet; ++k) {
      if (lowest_m[k][f] < planted_m[k] + clear_m) return false;
      const int before = std::max(0, f - 1), after = std::min(frames - 1, f + 1);
      const motion::Vec3 step = poses.position(after, spec.feet[k]) - poses.position(before, spec.feet[k]);
      if (after > before && std::hypot(step.x(), step.z()) / ((after - before) * dt) < still_m_s) return false;
    }
    return true;
  };
  std::vector<double> flight_accel, flight_series(frames, 0);
  for (int f = 0; f < frames;) {
    int e = f;
    while (e < frames && airborne(e)) ++e;
    if ((e - f) * dt >= kMinFlight_s && e - f >= 3) {
      for (int g = f; g < e; ++g) {
        flight_series[g] = id.needed_force_n[g] / id.weight_n * kG;
        flight_accel.push_back(flight_series[g]);
      }
    }
    f = std::max(e, f + 1);
  }
  if (flight_accel.empty()) {
    return not_applicable("flight_consistency", "no flight");
  }
  Metric flight = grade("flight_consistency", motion::percentile(flight_accel, 0.5), fmt_cm(clear_m) + " or more above it");
  mark_worst(flight, flight_series, half_window);
  return flight;
}

}  // namespace puppetry::validate
