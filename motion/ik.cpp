#include "motion/ik.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <string>
#include <thread>

#include "motion/error.h"

namespace puppetry::motion {
namespace {

constexpr double kMaxTurnRad = 0.3;

bool positive_finite(double v) { return std::isfinite(v) && v > 0; }

Mat3 skew(const Vec3& v) {
  Mat3 m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// One frame's problem; buffers are sized once per clip.
class FrameSolver {
 public:
  FrameSolver(const Motion& motion, const IkTargets& targets, const IkOptions& options)
      : motion_(motion),
        targets_(targets),
        w_p2_(options.position_weight_per_m * options.position_weight_per_m),
        w_r2_(options.rotation_weight_per_rad * options.rotation_weight_per_rad),
        iterations_(options.max_iterations),
        tolerance_rad_(options.step_tolerance_rad),
        joints_(motion.joint_count()) {
    slot_.assign(joints_, -1);
    limited_.assign(joints_, false);
    if (!options.ranges.empty()) {
      ranges_ = options.ranges;
      for (int k = 0; k < joints_; ++k) {
        orders_.push_back(motion.skeleton.joints[k].rotation_order());
        for (int a = 0; a < 3; ++a) limited_[k] = limited_[k] || ranges_[k].lo_rad[a] > -kPi || ranges_[k].hi_rad[a] < kPi;
      }
    }
    int n = 0;
    for (int k = 0; k < joints_; ++k)
      if (options.movable.empty() ? k > 0 : options.movable[k]) slot_[k] = n++;
    // A target moves with every movable joint above it (its own rotation moves only what hangs below).
    // An end site moves with its joint's own rotation too.
    for (int e : targets.joints) {
      std::vector<int> chain;
      const int first = e < joints_ ? motion.skeleton.joints[e].parent : motion.skeleton.end_sites[e - joints_].parent;
      for (int k = first; k >= 0; k = motion.skeleton.joints[k].parent)
        if (slot_[k] >= 0) chain.push_back(k);
      ancestors_.push_back(chain);
    }
    turn_ = Eigen::VectorXd::Zero(3 * n);
    jacobian_.resize(3 * static_cast<int>(targets.joints.size()), 3 * n);
    gradient_.resize(3 * n);
    global_.resize(joints_);
    position_.resize(joints_ + motion.skeleton.end_sites.size());
    prior_.resize(joints_);
    current_.resize(joints_);
  }

  // Solves frame f in place; returns its iterations, and its targets' misses in `miss_m`.
  int solve(Motion& motion, int f, double* miss_m) {
    int iterations = 0;
    for (int k = 0; k < joints_; ++k) prior_[k] = current_[k] = motion.rotation(f, k);
    const Vec3* target = targets_.positions_m.data() + static_cast<size_t>(f) * targets_.joints.size();
    double cost = evaluate(f, target);
    const int n = static_cast<int>(turn_.size());
    double damping = -1;  // Levenberg-Marquardt's, set from the first Jacobian
    for (int it = 0; it < iterations_ && n > 0; ++it) {
      ++iterations;
      linearise(target);
      if (damping < 0) damping = 1e-4 * (w_r2_ + w_p2_ * jacobian_.colwise().squaredNorm().maxCoeff());
      // A step turns each movable joint from where it is now (so the Jacobian is exact), capped so
      // the linearisation holds (a far target asks for tens of radians); a step that does not lower
      // the cost is retried with more damping, a good one lowers it.
      start_ = current_;
      const Eigen::VectorXd jg = jacobian_ * gradient_;
      const Eigen::MatrixXd jjt = w_p2_ * jacobian_ * jacobian_.transpose();
      bool improved = false;
      double largest_rad = 0;
      for (int tries = 0; tries < 10 && !improved; ++tries) {
        // (a I + w_p² JᵀJ)⁻¹ g by Woodbury: J has 3 rows a target, far fewer than the turns.
        const double a = w_r2_ + damping;
        Eigen::MatrixXd small = jjt;
        small.diagonal().array() += a;
        Eigen::VectorXd step = -(gradient_ - w_p2_ * jacobian_.transpose() * small.ldlt().solve(jg)) / a;
        largest_rad = step.cwiseAbs().maxCoeff();
        if (largest_rad > kMaxTurnRad) step *= kMaxTurnRad / largest_rad, largest_rad = kMaxTurnRad;
        for (int k = 0; k < joints_; ++k) {
          if (slot_[k] < 0) continue;
          current_[k] = normalize(mul(start_[k], from_rotation_vector(step.segment<3>(3 * slot_[k]))));
          if (limited_[k]) current_[k] = within_range(k, current_[k], start_[k]);
        }
        const double trial = evaluate(f, target);
        if (trial <= cost) {
          improved = true;
          damping /= 3;
          cost = trial;
        } else {
          damping = std::max(4 * damping, 1e-12);
        }
      }
      if (!improved) {
        current_ = start_;
        evaluate(f, target);
        break;
      }
      if (largest_rad < tolerance_rad_) break;
    }
    for (int k = 0; k < joints_; ++k)
      if (slot_[k] >= 0) motion.rotation(f, k) = current_[k];
    for (size_t i = 0; i < targets_.joints.size(); ++i) miss_m[i] = (position_[targets_.joints[i]] - target[i]).norm();
    return iterations;
  }

 private:
  // Forward kinematics of frame f at the current rotations, and each movable joint's turn from
  // its prior; returns the cost.
  double evaluate(int f, const Vec3* target) {
    for (int k = 0; k < joints_; ++k) {
      const int p = motion_.skeleton.joints[k].parent;
      if (p < 0) {
        global_[k] = current_[k];
        position_[k] = motion_.translation(f, k);
      } else {
        global_[k] = mul(global_[p], current_[k]);
        position_[k] = position_[p] + rotate(global_[p], motion_.translation(f, k));
      }
      if (slot_[k] >= 0) turn_.segment<3>(3 * slot_[k]) = rotation_vector(mul(conjugate(prior_[k]), current_[k]));
    }
    const std::vector<EndSite>& sites = motion_.skeleton.end_sites;
    for (int e : targets_.joints)
      if (e >= joints_) {
        const EndSite& site = sites[e - joints_];
        position_[e] = position_[site.parent] + rotate(global_[site.parent], site.offset);
      }
    double cost = 0;
    for (size_t i = 0; i < targets_.joints.size(); ++i) cost += w_p2_ * (position_[targets_.joints[i]] - target[i]).squaredNorm();
    return cost + w_r2_ * turn_.squaredNorm();
  }

  // The targets' Jacobian [3 T, 3 n] and the cost's half-gradient at the current rotations, for
  // turns δ taking each movable joint's rotation to current · exp(δ). The prior term's derivative
  // is taken as the identity (exact at the prior; it is the weak term).
  void linearise(const Vec3* target) {
    jacobian_.setZero();
    gradient_ = w_r2_ * turn_;
    for (size_t i = 0; i < targets_.joints.size(); ++i) {
      const Vec3& at = position_[targets_.joints[i]];
      const Vec3 miss = at - target[i];
      for (int k : ancestors_[i]) {
        // d(position)/d(turn of k), turns in k's frame: the turn's world axis is k's rotation of it.
        const Mat3 block = -skew(at - position_[k]) * to_matrix(global_[k]);
        jacobian_.block<3, 3>(3 * static_cast<int>(i), 3 * slot_[k]) = block;
        gradient_.segment<3>(3 * slot_[k]) += w_p2_ * block.transpose() * miss;
      }
    }
  }

  // `q` with each Euler angle of joint k (its channel order, the branch nearest `near`'s) clamped to its range.
  Quat within_range(int k, const Quat& q, const Quat& near) const {
    const EulerOrder& order = orders_[k];
    Vec3 angles = to_euler(q, order, to_euler(near, order));
    for (int i = 0; i < 3; ++i) {
      const int axis = order.axes[i];
      angles[i] = std::clamp(angles[i], ranges_[k].lo_rad[axis], ranges_[k].hi_rad[axis]);
    }
    return from_euler(angles, order);
  }

  const Motion& motion_;
  const IkTargets& targets_;
  double w_p2_, w_r2_;  // the weights squared
  int iterations_;
  double tolerance_rad_;
  int joints_;
  std::vector<int> slot_;                    // per joint, its index among the movable ones, or -1
  std::vector<std::vector<int>> ancestors_;  // per target, its movable ancestors
  Eigen::VectorXd turn_;                     // the movable joints' turns from their priors, 3 each (radians)
  Eigen::MatrixXd jacobian_;
  Eigen::VectorXd gradient_;
  std::vector<Quat> global_, prior_, current_, start_;  // current_: local rotations being solved
  std::vector<Vec3> position_;
  std::vector<bool> limited_;                // per joint: its step is projected into its ranges
  std::vector<IkOptions::Range> ranges_;
  std::vector<EulerOrder> orders_;
};

}  // namespace

void validate_ik(const Motion& motion, const IkTargets& targets, const IkOptions& options) {
  const int J = motion.joint_count();
  if (!positive_finite(options.position_weight_per_m))
    throw Error("ik: position_weight_per_m must be positive and finite (got " + std::to_string(options.position_weight_per_m) + ")");
  if (!positive_finite(options.rotation_weight_per_rad))
    throw Error("ik: rotation_weight_per_rad must be positive and finite (got " + std::to_string(options.rotation_weight_per_rad) + ")");
  if (options.threads < 0) throw Error("ik: threads must not be negative (got " + std::to_string(options.threads) + ")");
  if (options.max_iterations < 1) throw Error("ik: max_iterations must be at least 1 (got " + std::to_string(options.max_iterations) + ")");
  if (!std::isfinite(options.step_tolerance_rad) || options.step_tolerance_rad < 0)
    throw Error("ik: step_tolerance_rad must be finite and not negative");
  if (!options.movable.empty() && static_cast<int>(options.movable.size()) != J)
    throw Error("ik: movable has " + std::to_string(options.movable.size()) + " entries for a skeleton of " + std::to_string(J) + " joints");
  if (!options.ranges.empty() && static_cast<int>(options.ranges.size()) != J)
    throw Error("ik: ranges has " + std::to_string(options.ranges.size()) + " entries for a skeleton of " + std::to_string(J) + " joints");
  for (size_t j = 0; j < options.ranges.size(); ++j)
    for (int a = 0; a < 3; ++a)
      if (!(options.ranges[j].lo_rad[a] <= options.ranges[j].hi_rad[a]))
        throw Error("ik: the range of " + motion.skeleton.joints[j].name + " about its " + "xyz"[a] + " axis is empty or not a number");
  const int points = J + static_cast<int>(motion.skeleton.end_sites.size());
  auto point_name = [&](int p) {
    return p < J ? motion.skeleton.joints[p].name : motion.skeleton.joints[motion.skeleton.end_sites[p - J].parent].name + "_end";
  };
  std::vector<bool> seen(points, false);
  for (int j : targets.joints) {
    if (j < 0 || j >= points)
      throw Error("ik: target point " + std::to_string(j) + " is not in the skeleton (" + std::to_string(J) + " joints, " +
                  std::to_string(points - J) + " end sites)");
    if (seen[j]) throw Error("ik: point " + point_name(j) + " has two targets");
    seen[j] = true;
  }
  const size_t expected = static_cast<size_t>(motion.frame_count()) * targets.joints.size();
  if (targets.positions_m.size() != expected)
    throw Error("ik: " + std::to_string(targets.positions_m.size()) + " target positions for " + std::to_string(motion.frame_count()) +
                " frames of " + std::to_string(targets.joints.size()) + " targets (expected " + std::to_string(expected) + ")");
  for (size_t i = 0; i < targets.positions_m.size(); ++i)
    if (!targets.positions_m[i].allFinite())
      throw Error("ik: the target of " + point_name(targets.joints[i % targets.joints.size()]) + " at frame " +
                  std::to_string(i / targets.joints.size()) + " is not finite");
}

IkSummary solve_ik(Motion& motion, const IkTargets& targets, const IkOptions& options) {
  validate_ik(motion, targets, options);
  IkSummary summary;
  summary.frames = motion.frame_count();
  if (targets.joints.empty()) return summary;
  const int F = motion.frame_count();
  const size_t T = targets.joints.size();
  std::vector<double> miss_m(static_cast<size_t>(F) * T);
  std::vector<int> iterations(F);
  // Frames are independent: each thread solves a contiguous run with its own buffers, and the
  // summary is reduced in frame order, so nothing depends on the thread count.
  const int threads = std::max(1, std::min(F, options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency())));
  auto run = [&](int from, int to) {
    FrameSolver solver(motion, targets, options);
    for (int f = from; f < to; ++f) iterations[f] = solver.solve(motion, f, miss_m.data() + static_cast<size_t>(f) * T);
  };
  if (threads == 1) {
    run(0, F);
  } else {
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(run, F * t / threads, F * (t + 1) / threads);
    for (std::thread& t : pool) t.join();
  }
  for (int f = 0; f < F; ++f) summary.iterations += iterations[f];
  for (double m : miss_m) summary.mean_miss_m += m, summary.max_miss_m = std::max(summary.max_miss_m, m);
  summary.mean_miss_m /= static_cast<double>(miss_m.size());
  return summary;
}

}  // namespace puppetry::motion
