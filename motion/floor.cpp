#include "motion/floor.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <Eigen/Dense>

#include "motion/edit.h"
#include "motion/fk.h"
#include "motion/roles.h"

namespace puppetry::motion {

namespace {

constexpr double kG = 9.81;

struct Foothold {  // a stance's mean position
  int foot;
  Eigen::Vector2d ground;  // (x, z)
  double height_m;
};

// Least squares: a height per foot plus a slope along each direction in `axes`; returns the
// floor's gradient (dy/dx, dy/dz) and fills the residuals.
Eigen::Vector2d fit_gradient(const std::vector<Foothold>& holds, int feet, const std::vector<Eigen::Vector2d>& axes,
                             std::vector<double>& residual) {
  const int n = static_cast<int>(holds.size()), a = static_cast<int>(axes.size());
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, feet + a);
  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i) {
    A(i, holds[i].foot) = 1;
    for (int k = 0; k < a; ++k) A(i, feet + k) = axes[k].dot(holds[i].ground);
    y(i) = holds[i].height_m;
  }
  const Eigen::VectorXd x = A.colPivHouseholderQr().solve(y);
  const Eigen::VectorXd r = y - A * x;
  residual.assign(r.data(), r.data() + n);
  Eigen::Vector2d gradient = Eigen::Vector2d::Zero();
  for (int k = 0; k < a; ++k) gradient += x(feet + k) * axes[k];
  return gradient;
}

}  // namespace

FloorTilt fit_floor_tilt(const Motion& motion) {
  FloorTilt tilt;
  if (motion.frame_count() < 3) return tilt;
  const Roles roles = detect_roles(motion);
  const std::vector<int> feet = roles.feet();
  if (feet.empty()) return tilt;
  const Poses poses = forward_kinematics(motion);
  const double leg_m = std::max(0.05, leg_length(motion.skeleton, roles));
  const double still_m_s = 0.1 * std::sqrt(kG * leg_m);
  const double dt = motion.frame_time_s;
  const int first = std::max(1, leading_jump_frames(motion));
  // One foothold per stance (a run of frames the foot stands still), its mean: a dog standing idle
  // for 3 s stands its paws a centimetre higher than it walks, and would outweigh every step after.
  std::vector<Foothold> holds;
  for (size_t k = 0; k < feet.size(); ++k) {
    Vec3 sum = Vec3::Zero();
    int run = 0;
    auto close_run = [&] {
      if (run > 0) {
        const Vec3 p = sum / run;
        holds.push_back({static_cast<int>(k), {p.x(), p.z()}, p.y()});
        tilt.footholds += run;
      }
      sum.setZero(), run = 0;
    };
    for (int f = first; f + 1 < motion.frame_count(); ++f) {
      // Still, not labelled: the labels read heights, which a tilted floor changes along the walk.
      if ((poses.position(f + 1, feet[k]) - poses.position(f - 1, feet[k])).norm() / (2 * dt) > still_m_s) {
        close_run();
        continue;
      }
      sum += poses.position(f, feet[k]), ++run;
    }
    close_run();
  }
  tilt.stances = static_cast<int>(holds.size());
  if (tilt.stances < kMinStances) return tilt;
  // The footholds' principal directions on the floor, and how far they spread along each.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  double mean_height = 0;
  for (const Foothold& h : holds) mean += h.ground, mean_height += h.height_m;
  mean /= holds.size(), mean_height /= holds.size();
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const Foothold& h : holds) cov += (h.ground - mean) * (h.ground - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  std::vector<Eigen::Vector2d> axes;
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector2d u = eig.eigenvectors().col(k);
    double lo = 1e300, hi = -1e300;
    for (const Foothold& h : holds) lo = std::min(lo, u.dot(h.ground)), hi = std::max(hi, u.dot(h.ground));
    if (hi - lo >= 2 * leg_m) axes.push_back(u);
  }
  if (axes.empty()) return tilt;
  // Once more without the footholds far off the first plane (a foot taken still as it slides).
  std::vector<double> residual;
  Eigen::Vector2d gradient = fit_gradient(holds, static_cast<int>(feet.size()), axes, residual);
  std::vector<double> spread(residual.size());
  for (size_t i = 0; i < residual.size(); ++i) spread[i] = std::abs(residual[i]);
  std::nth_element(spread.begin(), spread.begin() + spread.size() / 2, spread.end());
  const double outlier_m = std::max(0.005, 3 * 1.4826 * spread[spread.size() / 2]);
  std::vector<Foothold> kept;
  for (size_t i = 0; i < holds.size(); ++i) {
    if (std::abs(residual[i]) <= outlier_m) kept.push_back(holds[i]);
  }
  if (static_cast<int>(kept.size()) >= kMinStances) gradient = fit_gradient(kept, static_cast<int>(feet.size()), axes, residual);
  else kept = holds;
  // The slope's standard error, a stance one sample (less the heights and slopes fitted).
  const int dof = std::max(1, static_cast<int>(kept.size()) - static_cast<int>(feet.size() + axes.size()));
  double sq = 0;
  for (double r : residual) sq += r * r;
  double variance = 0;
  for (const Eigen::Vector2d& u : axes) {
    double m = 0, m2 = 0;
    for (const Foothold& h : kept) m += u.dot(h.ground), m2 += u.dot(h.ground) * u.dot(h.ground);
    m /= kept.size(), m2 /= kept.size();
    variance += sq / dof / (std::max(1e-12, m2 - m * m) * kept.size());
  }
  tilt.uncertainty_rad = std::sqrt(variance);
  tilt.scatter_m = std::sqrt(sq / residual.size());
  double lo = 1e300, hi = -1e300;
  for (const Foothold& h : kept) lo = std::min(lo, gradient.dot(h.ground)), hi = std::max(hi, gradient.dot(h.ground));
  tilt.rise_m = hi - lo;
  tilt.fitted = true;
  tilt.up = Vec3(-gradient.x(), 1, -gradient.y()).normalized();
  tilt.angle_rad = std::acos(std::clamp(tilt.up.y(), -1.0, 1.0));
  tilt.pivot = Vec3(mean.x(), mean_height, mean.y());
  return tilt;
}

std::string why_not_levelled(const FloorTilt& t) {
  if (!t.fitted && t.stances < kMinStances)
    return std::to_string(t.stances) + " stances of a foot standing still, " + std::to_string(kMinStances) + " needed";
  if (!t.fitted) return "the footholds lie within two legs";
  if (t.angle_rad > kMaxLevelledTilt_rad) return "over 3°: a slope, or feet held still off the floor, not a calibration";
  if (t.angle_rad < kLevelledSignificance * t.uncertainty_rad) return "within 3 standard errors of level";
  if (t.rise_m < kMinLevelledRise_m) return "the footholds rise under 1 cm";
  if (t.rise_m < kMinLevelledRiseOverScatter * t.scatter_m) {
    char why[96];
    std::snprintf(why, sizeof why, "the footholds rise %.1f cm, under 3× their scatter of %.1f cm", 100 * t.rise_m, 100 * t.scatter_m);
    return why;
  }
  return "";
}

Motion level_floor(const Motion& motion, const FloorTilt& tilt) {
  Motion out = motion;
  const Quat turn = from_to(tilt.up, Vec3::UnitY());
  for (int f = 0; f < out.frame_count(); ++f) {
    out.translation(f, 0) = tilt.pivot + rotate(turn, out.translation(f, 0) - tilt.pivot);
    out.rotation(f, 0) = mul(turn, out.rotation(f, 0));
  }
  return out;
}

}  // namespace puppetry::motion
