#include "transfer/yardstick.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "metrics/gait_timing.h"
#include "metrics/phase.h"
#include "motion/contacts.h"
#include "motion/edit.h"
#include "motion/error.h"
#include "motion/fk.h"
#include "transfer/analysis.h"

namespace puppetry::transfer {

namespace {

constexpr double kG = 9.81;
constexpr int kSamples = 10;
constexpr double kSampleGapS = 0.1;

double rest_height(const motion::Skeleton& s) {
  double top = 0;
  for (const motion::Vec3& p : s.rest_positions()) top = std::max(top, p.y());
  return top;
}

double mean_stride_hz(const motion::ContactLabels& labels, double dt) {
  const metrics::GaitTiming t = metrics::gait_timing(labels, dt);
  double hz = 0;
  int n = 0;
  for (const metrics::LimbTiming& l : t.limbs) {
    if (l.stride_hz > 0) hz += l.stride_hz, ++n;
  }
  return n ? hz / n : 0;
}

double root_relative_mpjpe(const motion::Motion& a, const motion::Motion& b, int frames) {
  const motion::Poses pa = motion::forward_kinematics(a, motion::Space::RootRelative);
  const motion::Poses pb = motion::forward_kinematics(b, motion::Space::RootRelative);
  double sum = 0;
  for (int f = 0; f < frames; ++f)
    for (int j = 0; j < a.joint_count(); ++j) sum += (pa.position(f, j) - pb.position(f, j)).norm();
  return frames ? 100 * sum / (frames * a.joint_count()) / rest_height(a.skeleton) : 0;
}

}  // namespace

TruthErrors truth_errors(const motion::Motion& output, const motion::Motion& truth, const motion::Roles& roles) {
  if (output.joint_count() != truth.joint_count()) throw motion::Error("truth errors: the clips' skeletons differ");
  const motion::Motion out = motion::resample(output, truth.fps());
  const int F = std::min(out.frame_count(), truth.frame_count());
  if (F < 2) throw motion::Error("truth errors: the clips share fewer than 2 frames");
  const motion::Motion a = motion::crop(out, 0, F), b = motion::crop(truth, 0, F);
  TruthErrors e;
  e.mpjpe_percent = root_relative_mpjpe(a, b, F);
  const motion::ContactLabels la = motion::label_contacts(a, roles), lb = motion::label_contacts(b, roles);
  long both = 0, na = 0, nb = 0;
  for (size_t i = 0; i < la.contact.size(); ++i) both += la.contact[i] && lb.contact[i], na += la.contact[i], nb += lb.contact[i];
  e.contact_f1 = na + nb ? 2.0 * both / (na + nb) : 1.0;
  const double fa = mean_stride_hz(la, a.frame_time_s), fb = mean_stride_hz(lb, b.frame_time_s);
  e.stride_frequency_error = fb > 0 ? std::abs(fa - fb) / fb : 0;
  const double va = path_speed_m_s(a), vb = path_speed_m_s(b);
  e.speed_error = vb > 1e-3 ? std::abs(va - vb) / vb : std::abs(va - vb);
  return e;
}

PathAgreement path_agreement(const motion::Motion& out, const motion::Roles& out_roles, const motion::Motion& src,
                             const motion::Roles& src_roles, double length_scale) {
  auto turn_and_curvature = [](const motion::Motion& m, const motion::Roles& roles, double scale, double* curvature) {
    const std::vector<double> yaw = heading_yaw_rad(m, roles, motion::forward_kinematics(m), 1.0);
    const std::vector<motion::Vec3> path = smoothed_path(m, 1.0);
    double length = 0;
    for (size_t f = 1; f < path.size(); ++f) length += scale * (path[f] - path[f - 1]).norm();
    *curvature = length > 0.05 ? std::abs(yaw.back() - yaw.front()) / length : 0;
    return (yaw.back() - yaw.front()) * motion::kRadToDeg;
  };
  PathAgreement p;
  double ko = 0, ks = 0;
  const double to = turn_and_curvature(out, out_roles, 1.0, &ko), ts = turn_and_curvature(src, src_roles, length_scale, &ks);
  p.turn_error_deg = std::abs(to - ts);
  p.curvature_error = std::abs(ko - ks) / std::max(ks, 0.05);
  return p;
}

std::vector<std::vector<double>> realism_frames(const motion::Motion& m, const motion::Roles& roles, double leg_m) {
  std::vector<int> feet = roles.feet();
  if (feet.empty() || !(leg_m > 0)) return {};
  // Feet in a rig-free order: left before right, then from the back.
  const std::vector<metrics::FootPlace> places = metrics::foot_places(m, roles, feet);
  std::vector<size_t> order(feet.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return std::make_pair(places[a].side, places[a].rank_from_back) < std::make_pair(places[b].side, places[b].rank_from_back);
  });
  std::vector<int> points;
  for (size_t i : order) points.push_back(feet[i]);
  if (const motion::Effector* head = roles.find(motion::Role::Head)) points.push_back(head->joint);
  const motion::Poses poses = motion::forward_kinematics(m);
  const std::vector<double> yaw = heading_yaw_rad(m, roles, poses);
  const int F = m.frame_count();
  std::vector<std::vector<double>> pos(F);
  for (int f = 0; f < F; ++f) {
    const motion::Quat back = motion::conjugate(yaw_quat(yaw[f]));
    for (int p : points) {
      const motion::Vec3 r = motion::rotate(back, poses.position(f, p) - poses.position(f, 0)) / leg_m;
      pos[f].insert(pos[f].end(), {r.x(), r.y(), r.z()});
    }
    pos[f].push_back(poses.position(f, 0).y() / leg_m);
  }
  const double speed_unit = std::sqrt(kG * leg_m) / leg_m;  // lengths per leg, over √(leg/g)
  std::vector<std::vector<double>> out(F);
  for (int f = 0; f < F; ++f) {
    const int a = std::max(0, f - 1), b = std::min(F - 1, f + 1);
    out[f] = pos[f];
    for (size_t i = 0; i < pos[f].size(); ++i)
      out[f].push_back(b > a ? (pos[b][i] - pos[a][i]) / ((b - a) * m.frame_time_s) / speed_unit : 0);
  }
  return out;
}

namespace {

std::vector<std::vector<double>> windows_of(const std::vector<std::vector<double>>& frames, double fps) {
  std::vector<std::vector<double>> w;
  const int gap = std::max(1, static_cast<int>(std::lround(kSampleGapS * fps)));
  const int span = gap * (kSamples - 1), hop = std::max(1, static_cast<int>(std::lround(0.25 * fps)));
  for (int start = 0; start + span < static_cast<int>(frames.size()); start += hop) {
    std::vector<double> v;
    for (int s = 0; s < kSamples; ++s) v.insert(v.end(), frames[start + s * gap].begin(), frames[start + s * gap].end());
    w.push_back(std::move(v));
  }
  return w;
}

double distance(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (size_t i = 0; i < a.size(); ++i) d += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(d / a.size());
}

}  // namespace

RealismSet realism_set(const std::vector<std::vector<std::vector<double>>>& clips, double fps) {
  RealismSet set;
  for (size_t c = 0; c < clips.size(); ++c) {
    if (clips[c].empty()) continue;
    if (set.features_per_frame == 0) set.features_per_frame = static_cast<int>(clips[c][0].size());
    if (static_cast<int>(clips[c][0].size()) != set.features_per_frame) throw motion::Error("realism: clips differ in features");
    for (std::vector<double>& w : windows_of(clips[c], fps)) set.windows.push_back(std::move(w)), set.file_of_window.push_back(static_cast<int>(c));
    set.frames.insert(set.frames.end(), clips[c].begin(), clips[c].end());
  }
  double sum = 0;
  int n = 0;
  for (size_t i = 0; i < set.windows.size(); ++i) {
    double best = 1e30;
    for (size_t j = 0; j < set.windows.size(); ++j) {
      if (set.file_of_window[j] != set.file_of_window[i]) best = std::min(best, distance(set.windows[i], set.windows[j]));
    }
    if (best < 1e30) sum += best, ++n;
  }
  set.real_nn_mean = n ? sum / n : 0;
  return set;
}

Realism realism(const RealismSet& set, const std::vector<std::vector<double>>& frames, double fps) {
  Realism r;
  if (frames.empty() || set.windows.empty() || static_cast<int>(frames[0].size()) != set.features_per_frame) return r;
  const std::vector<std::vector<double>> w = windows_of(frames, fps);
  double sum = 0;
  for (const std::vector<double>& v : w) {
    double best = 1e30;
    for (const std::vector<double>& real : set.windows) best = std::min(best, distance(v, real));
    sum += best;
  }
  r.windows = static_cast<int>(w.size());
  r.ratio = w.empty() || set.real_nn_mean <= 0 ? 0 : sum / w.size() / set.real_nn_mean;
  // Fréchet distance between Gaussians fitted to the per-frame features.
  const int D = set.features_per_frame;
  auto fit = [D](const std::vector<std::vector<double>>& x, Eigen::VectorXd& mu, Eigen::MatrixXd& cov) {
    mu = Eigen::VectorXd::Zero(D), cov = Eigen::MatrixXd::Zero(D, D);
    for (const auto& v : x) mu += Eigen::Map<const Eigen::VectorXd>(v.data(), D);
    mu /= x.size();
    for (const auto& v : x) {
      const Eigen::VectorXd d = Eigen::Map<const Eigen::VectorXd>(v.data(), D) - mu;
      cov += d * d.transpose();
    }
    cov /= std::max<size_t>(1, x.size() - 1);
  };
  Eigen::VectorXd m1, m2;
  Eigen::MatrixXd c1, c2;
  fit(frames, m1, c1);
  fit(set.frames, m2, c2);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> e1(c1);
  const Eigen::MatrixXd s1 = e1.eigenvectors() * e1.eigenvalues().cwiseMax(0).cwiseSqrt().asDiagonal() * e1.eigenvectors().transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> e12(s1 * c2 * s1);
  r.frechet = (m1 - m2).squaredNorm() + c1.trace() + c2.trace() - 2 * e12.eigenvalues().cwiseMax(0).cwiseSqrt().sum();
  return r;
}

double cycle_mpjpe_percent(const motion::Motion& original, const motion::Motion& round_trip) {
  if (original.joint_count() != round_trip.joint_count()) throw motion::Error("cycle: the round trip's skeleton differs");
  const motion::Motion back = motion::resample(round_trip, original.fps());
  const int F = std::min(original.frame_count(), back.frame_count());
  return root_relative_mpjpe(motion::crop(original, 0, F), motion::crop(back, 0, F), F);
}

}  // namespace puppetry::transfer
