#include "synth/quality.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>

#include "motion/edit.h"
#include "motion/error.h"
#include "motion/quat.h"

namespace puppetry::synth {

bool QualityOptions::Validate(std::string* why) const {
  auto bad = [why](const std::string& w) { return (why ? *why = w : w), false; };
  if (!(fps >= 0)) return bad("quality fps: 0 (the clips' own) or more");
  if (coverage_frames < 1 || local_frames < 1 || global_min_frames < 1) return bad("quality windows: a frame at least");
  if (!(coverage_threshold > 0)) return bad("coverage threshold: above 0");
  return true;
}

namespace {

using Poses = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;  // [frame, 6 × joints]

Poses poses_of(const motion::Motion& given, double fps) {
  const motion::Motion m = fps > 0 && given.fps() > 1.25 * fps ? motion::resample(given, fps) : given;
  Poses p(m.frame_count(), 6 * m.joint_count());
  for (int f = 0; f < m.frame_count(); ++f)
    for (int j = 0; j < m.joint_count(); ++j) {
      const std::array<double, 6> r = motion::to_6d(m.rotation(f, j));
      for (int k = 0; k < 6; ++k) p(f, 6 * j + k) = r[k];
    }
  return p;
}

// D(i, k): the cost of matching frames i, i+1, … of `a` with k, k+1, … of `b` to the end of
// either: suffix sums along the diagonals of the frame-distance matrix. D(i, k) − D(i+n, k+n) is a
// run of n frames; (L+1) × (L_b+1), a zero border.
Eigen::MatrixXd diagonal_suffix_sums(const Poses& a, const Poses& b) {
  const Eigen::VectorXd an = a.rowwise().squaredNorm(), bn = b.rowwise().squaredNorm();
  Eigen::MatrixXd c = -2.0 * (a * b.transpose());
  c.colwise() += an;
  c.rowwise() += bn.transpose();
  c = c.cwiseMax(0.0).cwiseSqrt();
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(a.rows() + 1, b.rows() + 1);
  for (Eigen::Index i = a.rows() - 1; i >= 0; --i)
    for (Eigen::Index k = b.rows() - 1; k >= 0; --k) d(i, k) = c(i, k) + d(i + 1, k + 1);
  return d;
}

// For each window of `n` frames of `a` (as rows of `d`), the least mean frame distance to any
// window of `b`'s; +inf-initialised `best` takes the minimum across exemplars.
void nearest_windows(const Eigen::MatrixXd& d, int n, std::vector<double>& best) {
  const Eigen::Index La = d.rows() - 1, Lb = d.cols() - 1;
  for (Eigen::Index i = 0; i + n <= La; ++i)
    for (Eigen::Index k = 0; k + n <= Lb; ++k) best[i] = std::min(best[i], (d(i, k) - d(i + n, k + n)) / n);
}

}  // namespace

Quality synthesis_quality(const motion::Motion& synthesis, const std::vector<motion::Motion>& exemplars, const QualityOptions& o) {
  std::string why;
  if (!o.Validate(&why)) throw motion::Error(why);
  const Poses s = poses_of(synthesis, o.fps);
  std::vector<Poses> ex;
  for (const motion::Motion& e : exemplars) {
    if (e.joint_count() != synthesis.joint_count()) throw motion::Error("quality: an exemplar of another skeleton");
    ex.push_back(poses_of(e, o.fps));
  }
  const int longest = std::max({o.coverage_frames, o.local_frames, o.global_min_frames});
  if (s.rows() < longest) throw motion::Error("quality: the synthesis is shorter than a window (" + std::to_string(longest) + " frames)");
  Quality q;
  const double inf = std::numeric_limits<double>::infinity();
  // Synthesis rows against each exemplar: local diversity and the global segmentation.
  std::vector<Eigen::MatrixXd> d;
  for (const Poses& e : ex) d.push_back(diagonal_suffix_sums(s, e));
  std::vector<double> local(s.rows() - o.local_frames + 1, inf);
  for (const Eigen::MatrixXd& di : d) nearest_windows(di, o.local_frames, local);
  double sum = 0;
  for (double v : local) sum += v;
  q.local_diversity = sum / local.size();
  // Global: G(i) = least cost of frames [0, i) cut into segments of at least min frames, each
  // matched run for run to an exemplar segment (GANimator's dynamic programme).
  const int L = static_cast<int>(s.rows()), tmin = o.global_min_frames;
  std::vector<double> g(L + 1, inf);
  g[0] = 0;
  for (int i = tmin; i <= L; ++i) {
    for (int l = 0; l <= i - tmin; ++l) {
      if (!std::isfinite(g[l])) continue;
      const int n = i - l;
      for (const Eigen::MatrixXd& di : d) {
        const Eigen::Index Lb = di.cols() - 1;
        for (Eigen::Index k = 0; k + n <= Lb; ++k) g[i] = std::min(g[i], g[l] + di(l, k) - di(i, k + n));
      }
    }
  }
  q.global_diversity = std::isfinite(g[L]) ? g[L] / L : inf;
  // Coverage: exemplar windows against the synthesis.
  int covered = 0, windows = 0;
  for (const Poses& e : ex) {
    if (e.rows() < o.coverage_frames) continue;
    std::vector<double> nearest(e.rows() - o.coverage_frames + 1, inf);
    nearest_windows(diagonal_suffix_sums(e, s), o.coverage_frames, nearest);
    for (double v : nearest) covered += v < o.coverage_threshold, ++windows;
  }
  q.coverage = windows ? static_cast<double>(covered) / windows : 0;
  return q;
}

}  // namespace puppetry::synth
