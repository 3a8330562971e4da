#include "retarget/features.h"

#include <cmath>

#include "motion/edit.h"
#include "motion/error.h"
#include "motion/fk.h"
#include "retarget/autoencoder.h"

namespace puppetry::retarget {

namespace {

motion::DualQuat premultiply(const motion::Quat& r, const motion::DualQuat& d) {
  return {motion::mul(r, d.real), motion::mul(r, d.dual)};
}

double yaw_of(const motion::Quat& heading) { return 2 * std::atan2(heading.y, heading.w); }

motion::Quat yaw_quat(double yaw_rad) { return {std::cos(yaw_rad / 2), 0, std::sin(yaw_rad / 2), 0}; }

double wrap_pi(double a) { return std::remainder(a, 2 * M_PI); }

}  // namespace

motion::Quat heading_of(const motion::Quat& q, const HeadingFrame& frame) {
  motion::Vec3 axis = motion::Vec3::Zero();
  axis[frame.axis] = 1;
  const motion::Vec3 v = motion::rotate(q, axis);
  if (std::hypot(v.x(), v.z()) < 1e-9) return {};  // the axis stands vertical: no heading to read
  return yaw_quat(std::atan2(v.x(), v.z()));
}

HeadingFrame heading_frame_of(const motion::Motion& motion) {
  HeadingFrame frame;
  double best = 1e30;
  for (int axis = 0; axis < 3; ++axis) {
    motion::Vec3 a = motion::Vec3::Zero();
    a[axis] = 1;
    double tilt = 0;
    for (int t = 0; t < motion.frame_count(); ++t) tilt += std::abs(motion::rotate(motion.rotation(t, 0), a).y());
    if (tilt < best) best = tilt, frame.axis = axis;
  }
  // The root's mean heading-free rotation and every other joint's mean local rotation, signs
  // aligned to the first frame's, then to that mean.
  const int all = motion.joint_count(), frames = motion.frame_count();
  auto rotation = [&](int t, int k) {
    return k == 0 ? motion::mul(motion::conjugate(heading_of(motion.rotation(t, 0), frame)), motion.rotation(t, 0))
                  : motion.rotation(t, k);
  };
  frame.reference.resize(all);
  for (int k = 0; k < all; ++k) {
    frame.reference[k] = rotation(0, k);
    for (int pass = 0; pass < 2; ++pass) {
      double sum[4] = {0, 0, 0, 0};
      for (int t = 0; t < frames; ++t) {
        motion::Quat r = rotation(t, k);
        if (motion::dot(r, frame.reference[k]) < 0) r = motion::negate(r);
        sum[0] += r.w, sum[1] += r.x, sum[2] += r.y, sum[3] += r.z;
      }
      frame.reference[k] = motion::normalize({sum[0], sum[1], sum[2], sum[3]});
    }
  }
  return frame;
}

HeadingFrame mirror_heading_frame(const HeadingFrame& frame, const std::vector<int>& mirror_map, int axis) {
  if (mirror_map.size() != frame.reference.size()) throw motion::Error("autoencoder features: the mirror map does not fit the heading frame");
  HeadingFrame out = frame;
  for (size_t j = 1; j < mirror_map.size(); ++j) out.reference[j] = motion::reflect(frame.reference[mirror_map[j]], axis);
  return out;
}

ClipFeatures clip_features(const motion::Motion& motion, const std::vector<int>& joints, const HeadingFrame& heading_frame) {
  const int F = motion.frame_count(), J = static_cast<int>(joints.size()), all = motion.joint_count();
  if (F < 2) throw motion::Error("autoencoder features: a clip needs at least 2 frames");
  if (static_cast<int>(heading_frame.reference.size()) != all)
    throw motion::Error("autoencoder features: the heading frame has " + std::to_string(heading_frame.reference.size()) +
                        " joint references for a skeleton of " + std::to_string(all) + " joints");
  std::vector<motion::DualQuat> dq = motion::to_root_dual_quats(motion);
  std::vector<double> yaw(F);
  for (int t = 0; t < F; ++t) {
    motion::DualQuat* frame = dq.data() + static_cast<size_t>(t) * all;
    const motion::Quat heading = heading_of(frame[0].real, heading_frame);
    yaw[t] = yaw_of(heading);
    const motion::Quat undo = motion::conjugate(heading);
    for (int k = 0; k < all; ++k) {
      frame[k] = premultiply(undo, frame[k]);
      // In the hemisphere of the root's reference, or of the parent's rotation times the joint's
      // reference local rotation: parents come first, so signs follow down the chain.
      const motion::Quat toward = k == 0 ? heading_frame.reference[0]
                                         : motion::mul(frame[motion.skeleton.joints[k].parent].real, heading_frame.reference[k]);
      if (motion::dot(frame[k].real, toward) < 0) frame[k] = {motion::negate(frame[k].real), motion::negate(frame[k].dual)};
    }
  }
  ClipFeatures out;
  out.features = torch::zeros({(J + 1) * kDualQuatChannels, F}, torch::kFloat);
  auto f = out.features.accessor<float, 2>();
  for (int j = 0; j < J; ++j) {
    for (int t = 0; t < F; ++t) {
      const motion::DualQuat& d = dq[static_cast<size_t>(t) * all + joints[j]];
      const double v[8] = {d.real.w, d.real.x, d.real.y, d.real.z, d.dual.w, d.dual.x, d.dual.y, d.dual.z};
      for (int c = 0; c < 8; ++c) f[j * 8 + c][t] = static_cast<float>(v[c]);
    }
  }
  const int g = J * kDualQuatChannels;
  for (int t = 0; t < F; ++t) {
    const int next = t + 1 < F ? t + 1 : t, from = t + 1 < F ? t : t - 1;  // the last frame repeats the step before
    const motion::Vec3 step = motion::rotate(motion::conjugate(yaw_quat(yaw[from])),
                                             motion.root_position(next) - motion.root_position(from));
    f[g][t] = static_cast<float>(step.x());
    f[g + 1][t] = static_cast<float>(motion.root_position(t).y());
    f[g + 2][t] = static_cast<float>(step.z());
    f[g + 3][t] = static_cast<float>(wrap_pi(yaw[next] - yaw[from]));
  }
  out.offsets = torch::zeros({(J + 1) * kOffsetChannels}, torch::kFloat);
  auto o = out.offsets.accessor<float, 1>();
  for (int j = 0; j < J; ++j) {
    if (joints[j] == 0) continue;
    const motion::Vec3& off = motion.skeleton.joints[joints[j]].offset;
    for (int c = 0; c < 3; ++c) o[j * 3 + c] = static_cast<float>(off[c]);
  }
  out.start = motion.root_position(0);
  out.start_yaw_rad = yaw[0];
  return out;
}

motion::Motion motion_from_features(const motion::Skeleton& skeleton, const std::vector<int>& joints,
                                    const torch::Tensor& features, const motion::Vec3& start, double start_yaw_rad,
                                    double frame_time_s) {
  const int J = static_cast<int>(joints.size()), all = skeleton.joint_count();
  if (features.dim() != 2 || features.size(0) != (J + 1) * kDualQuatChannels)
    throw motion::Error("autoencoder features: expected " + std::to_string((J + 1) * kDualQuatChannels) + " channels");
  const torch::Tensor cpu = features.to(torch::kDouble).contiguous();
  auto f = cpu.accessor<double, 2>();
  const int F = static_cast<int>(features.size(1));
  std::vector<int> modelled(all, -1);
  for (int j = 0; j < J; ++j) modelled[joints[j]] = j;
  std::vector<motion::DualQuat> dq(static_cast<size_t>(F) * all);
  std::vector<motion::Vec3> root(F);
  const int g = J * kDualQuatChannels;
  motion::Vec3 at = start;
  double yaw = start_yaw_rad;
  for (int t = 0; t < F; ++t) {
    const motion::Quat heading = yaw_quat(yaw);
    motion::DualQuat* frame = dq.data() + static_cast<size_t>(t) * all;
    for (int k = 0; k < all; ++k) {
      const int j = modelled[k];
      if (j >= 0) {
        const int c = j * kDualQuatChannels;
        frame[k] = premultiply(heading, motion::dq_normalize({{f[c][t], f[c + 1][t], f[c + 2][t], f[c + 3][t]},
                                                              {f[c + 4][t], f[c + 5][t], f[c + 6][t], f[c + 7][t]}}));
        if (k == 0) frame[k] = {frame[k].real, {0, 0, 0, 0}};
      } else {
        // Not modelled (folded or dropped): at rest under its parent.
        const motion::DualQuat& p = frame[skeleton.joints[k].parent];
        frame[k] = motion::dq_from_rotation_translation(
            p.real, motion::dq_translation(p) + motion::rotate(p.real, skeleton.joints[k].offset));
      }
    }
    root[t] = {at.x(), f[g + 1][t], at.z()};
    at += motion::rotate(heading, motion::Vec3(f[g][t], 0, f[g + 2][t]));
    yaw += f[g + 3][t];
  }
  return motion::from_root_dual_quats(skeleton, dq, root, frame_time_s);
}

void channel_stats(const torch::Tensor& frames, torch::Tensor& mean, torch::Tensor& std, double min_std) {
  const torch::Tensor d = frames.to(torch::kDouble);
  mean = d.mean(1).to(torch::kFloat);
  torch::Tensor s = d.std(1, /*unbiased=*/false);
  std = torch::where(s < min_std, torch::ones_like(s), s).to(torch::kFloat);
}

void feature_stats(const torch::Tensor& frames, torch::Tensor& mean, torch::Tensor& std, torch::Tensor& varying) {
  const torch::Tensor d = frames.to(torch::kDouble);
  mean = d.mean(1).to(torch::kFloat);
  torch::Tensor s = d.std(1, /*unbiased=*/false);
  const torch::Tensor moving = s > 1e-6;
  const int64_t nodes = s.size(0) / kDualQuatChannels, joints = nodes - 1;
  torch::Tensor floor = torch::zeros_like(s);
  const torch::Tensor js = s.narrow(0, 0, joints * kDualQuatChannels).view({joints, kDualQuatChannels});
  const torch::Tensor jm = moving.narrow(0, 0, joints * kDualQuatChannels).view({joints, kDualQuatChannels}).to(torch::kDouble);
  const torch::Tensor kind_mean = (js * jm).sum(0) / jm.sum(0).clamp_min(1);
  floor.narrow(0, 0, joints * kDualQuatChannels).copy_((0.25 * kind_mean).expand({joints, kDualQuatChannels}).reshape({-1}));
  const int64_t g = joints * kDualQuatChannels;
  const double step = 0.25 * std::max(s[g].item<double>(), s[g + 2].item<double>());
  floor[g] = step, floor[g + 2] = step, floor[g + 3] = 0.25 * s[g + 3].item<double>();
  s = torch::where(moving, torch::maximum(s, floor), torch::ones_like(s));
  std = s.to(torch::kFloat);
  varying = moving.to(torch::kFloat);
}

torch::Tensor hold_last_frame(const torch::Tensor& features, int64_t frames) {
  const int64_t have = features.size(1);
  if (have >= frames) return features;
  return torch::cat({features, features.narrow(1, have - 1, 1).expand({features.size(0), frames - have})}, 1);
}

torch::Tensor fk_positions(const torch::Tensor& dq, const torch::Tensor& bones, const std::vector<int>& parents) {
  const torch::Tensor q = dq.narrow(2, 0, 4);
  const torch::Tensor unit = q / q.norm(2, 2, true).clamp_min(1e-6);
  std::vector<torch::Tensor> p(parents.size());
  p[0] = torch::zeros({dq.size(0), 3, dq.size(3)}, dq.options());
  for (size_t j = 1; j < parents.size(); ++j) {
    const torch::Tensor r = unit.select(1, parents[j]);  // [B, 4, T]
    const torch::Tensor w = r.select(1, 0), x = r.select(1, 1), y = r.select(1, 2), z = r.select(1, 3);
    const torch::Tensor v = bones.select(1, static_cast<int64_t>(j)).unsqueeze(-1);  // [B, 3, 1]
    const torch::Tensor vx = v.select(1, 0), vy = v.select(1, 1), vz = v.select(1, 2);
    // v' = v + w t + u × t with t = 2 u × v (u the vector part).
    const torch::Tensor tx = 2 * (y * vz - z * vy), ty = 2 * (z * vx - x * vz), tz = 2 * (x * vy - y * vx);
    p[j] = p[parents[j]] + torch::stack({vx + w * tx + (y * tz - z * ty), vy + w * ty + (z * tx - x * tz),
                                         vz + w * tz + (x * ty - y * tx)},
                                        1);
  }
  return torch::stack(p, 1);
}

}  // namespace puppetry::retarget
