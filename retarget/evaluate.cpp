#include "retarget/evaluate.h"

#include <algorithm>
#include <cmath>

#include "motion/edit.h"
#include "motion/error.h"
#include "motion/fk.h"
#include "motion/normalise.h"
#include "retarget/features.h"

namespace puppetry::retarget {
namespace {

// The primal joints but the root: what the network is given besides the root, and what pinning reaches.
std::vector<int> end_effectors(const AeModel& model) {
  const std::vector<int>& primal = model.plan.levels.back().joint;
  return {primal.begin() + 1, primal.end()};
}

}  // namespace

motion::Motion prepare_clip(const AeModel& model, const motion::Motion& canonical, const std::string& source) {
  check_fits(model, canonical, source);
  motion::Motion m = with_dummies(model, canonical);
  const int jump = motion::leading_jump_frames(m);
  if (jump > 0 && jump < m.frame_count()) m = motion::crop(m, jump, m.frame_count());
  if (std::abs(m.fps() - model.spec.fps) > 1e-6) m = motion::resample(m, model.spec.fps);
  if (m.frame_count() < 2) throw motion::Error(source + ": too short for the autoencoder (fewer than 2 frames)");
  return m;
}

torch::Tensor overlap_add(const torch::Tensor& features, int64_t window, int64_t multiple, const WindowFunction& apply) {
  torch::InferenceMode inference;
  const int64_t frames = features.size(1);
  // A clip shorter than a window is seen whole, in the fewest frames the network takes.
  window = std::min(window, std::max<int64_t>(multiple, (frames + multiple - 1) / multiple * multiple));
  const int64_t hop = std::max<int64_t>(1, window / 4);
  const torch::Tensor x = hold_last_frame(features, window);
  const int64_t padded = x.size(1);
  std::vector<int64_t> starts;
  for (int64_t s = 0; s + window < padded; s += hop) starts.push_back(s);
  starts.push_back(padded - window);
  std::vector<torch::Tensor> windows;
  for (int64_t s : starts) windows.push_back(x.narrow(1, s, window));
  const torch::Tensor y = apply(torch::stack(windows), starts);
  // Overlap-add with a Hann window: a frame counts most from the windows it sits in the middle of.
  const torch::Tensor weight = torch::sin(M_PI * (torch::arange(window, torch::kFloat) + 0.5) / window).pow(2);
  torch::Tensor sum = torch::zeros({y.size(1), padded}), total = torch::zeros({padded});
  for (size_t i = 0; i < starts.size(); ++i) {
    sum.narrow(1, starts[i], window).add_(y[static_cast<int64_t>(i)] * weight);
    total.narrow(0, starts[i], window).add_(weight);
  }
  return (sum / total).narrow(1, 0, frames);
}

torch::Tensor reconstruct_features(const AeModel& model, const torch::Tensor& features, const torch::Tensor& offsets) {
  return overlap_add(features, model.spec.window_frames, model.spec.window_frames, [&](const torch::Tensor& windows, const std::vector<int64_t>&) {
    const torch::Tensor batch = model.net->normalise(windows);
    const torch::Tensor bones = model.net->normalise_offsets(offsets.unsqueeze(0)).expand({batch.size(0), -1});
    return model.net->denormalise(model.net->forward(batch, bones));
  });
}

ReconstructOptions network_alone() {
  ReconstructOptions o;
  o.pin_inputs = false;
  return o;
}

motion::Motion reconstruct(const AeModel& model, const motion::Motion& prepared, const ReconstructOptions& options) {
  const ClipFeatures clip = clip_features(prepared, model.joints, model.spec.heading);
  const torch::Tensor decoded = reconstruct_features(model, clip.features, clip.offsets);
  motion::Motion out = motion_from_features(prepared.skeleton, model.joints, decoded, clip.start, clip.start_yaw_rad, prepared.frame_time_s);
  if (options.pin_inputs) pin_inputs(model, prepared, out, options);
  return out;
}

motion::IkSummary pin_inputs(const AeModel& model, const motion::Motion& prepared, motion::Motion& decoded,
                             const ReconstructOptions& options) {
  const int F = prepared.frame_count(), J = prepared.joint_count();
  if (decoded.frame_count() != F || decoded.joint_count() != J)
    throw motion::Error("pin inputs: the decoded clip has " + std::to_string(decoded.frame_count()) + " frames of " +
                        std::to_string(decoded.joint_count()) + " joints, the input " + std::to_string(F) + " of " + std::to_string(J));
  const motion::Poses input = motion::forward_kinematics(prepared);
  const double height_m = body_height_m(input);
  if (!(height_m > 0)) throw motion::Error("pin inputs: the input clip has no height");
  motion::IkOptions ik = options.ik;
  ik.position_weight_per_m = options.position_weight_per_height / height_m;
  ik.movable.assign(J, false);
  for (int j : model.joints) ik.movable[j] = j != 0;
  motion::IkTargets targets;
  targets.joints = end_effectors(model);
  targets.positions_m.reserve(static_cast<size_t>(F) * targets.joints.size());
  for (int f = 0; f < F; ++f) {
    decoded.rotation(f, 0) = prepared.rotation(f, 0);
    decoded.translation(f, 0) = prepared.translation(f, 0);
    for (int e : targets.joints) targets.positions_m.push_back(input.position(f, e));
  }
  const motion::IkSummary summary = motion::solve_ik(decoded, targets, ik);
  // The effectors' own rotations move only what hangs below them: set them to the input's.
  const motion::Poses solved = motion::forward_kinematics(decoded);
  for (int f = 0; f < F; ++f)
    for (int e : targets.joints)
      decoded.rotation(f, e) = motion::normalize(
          motion::mul(motion::conjugate(solved.rotation(f, prepared.skeleton.joints[e].parent)), input.rotation(f, e)));
  return summary;
}

ReconstructionError reconstruction_error(const AeModel& model, const motion::Motion& original, const motion::Motion& decoded) {
  if (original.frame_count() != decoded.frame_count() || original.joint_count() != decoded.joint_count())
    throw motion::Error("reconstruction error: the clips differ in frames or joints");
  ReconstructionError e;
  e.frames = original.frame_count();
  const std::vector<int> effectors = end_effectors(model);
  const motion::Poses a = motion::forward_kinematics(original), b = motion::forward_kinematics(decoded);
  e.height_m = body_height_m(a);
  double sums[2][2] = {{0, 0}, {0, 0}};  // [pose, world][joints, effectors]
  std::vector<double> joint_sums(model.joints.size(), 0.0);
  for (int f = 0; f < e.frames; ++f) {
    const motion::Quat ha = motion::conjugate(heading_of(a.rotation(f, 0), model.spec.heading));
    const motion::Quat hb = motion::conjugate(heading_of(b.rotation(f, 0), model.spec.heading));
    auto add = [&](int j, int which) {
      const motion::Vec3 &pa = a.position(f, j), &pb = b.position(f, j);
      const double pose = (motion::rotate(ha, pa - a.position(f, 0)) - motion::rotate(hb, pb - b.position(f, 0))).norm();
      sums[0][which] += pose;
      sums[1][which] += (pa - pb).norm();
      return pose;
    };
    for (size_t k = 0; k < model.joints.size(); ++k) joint_sums[k] += add(model.joints[k], 0);
    for (int j : effectors) add(j, 1);
  }
  e.joint_m.resize(joint_sums.size());
  for (size_t k = 0; k < joint_sums.size(); ++k) e.joint_m[k] = joint_sums[k] / std::max(1, e.frames);
  const double joint_frames = static_cast<double>(e.frames) * model.joints.size();
  const double effector_frames = std::max(1.0, static_cast<double>(e.frames) * effectors.size());
  e.mpjpe_m = sums[0][0] / joint_frames, e.mpjpe_world_m = sums[1][0] / joint_frames;
  e.effector_m = sums[0][1] / effector_frames, e.effector_world_m = sums[1][1] / effector_frames;
  int inferred = 0;
  for (size_t k = 0; k < model.joints.size(); ++k)
    if (model.joints[k] != 0 && std::find(effectors.begin(), effectors.end(), model.joints[k]) == effectors.end())
      e.inferred_m += e.joint_m[k], ++inferred;
  e.inferred_m /= std::max(1, inferred);
  return e;
}

double body_height_m(const motion::Motion& motion) { return body_height_m(motion::forward_kinematics(motion)); }

double body_height_m(const motion::Poses& poses) {
  std::vector<double> extent(poses.frames);
  for (int f = 0; f < poses.frames; ++f) {
    double lo = 1e30, hi = -1e30;
    for (int p = 0; p < poses.points(); ++p) lo = std::min(lo, poses.position(f, p).y()), hi = std::max(hi, poses.position(f, p).y());
    extent[f] = hi - lo;
  }
  if (extent.empty()) return 0;
  std::nth_element(extent.begin(), extent.begin() + extent.size() / 2, extent.end());
  return extent[extent.size() / 2];
}

ReconstructionError mean_error(const std::vector<ReconstructionError>& errors) {
  ReconstructionError m;
  double height = 0;
  for (const ReconstructionError& e : errors) {
    m.frames += e.frames;
    height += e.height_m * e.frames;
    m.mpjpe_m += e.mpjpe_m * e.frames;
    m.mpjpe_world_m += e.mpjpe_world_m * e.frames;
    m.effector_m += e.effector_m * e.frames;
    m.effector_world_m += e.effector_world_m * e.frames;
    m.inferred_m += e.inferred_m * e.frames;
    if (m.joint_m.size() < e.joint_m.size()) m.joint_m.resize(e.joint_m.size(), 0.0);
    for (size_t k = 0; k < e.joint_m.size(); ++k) m.joint_m[k] += e.joint_m[k] * e.frames;
  }
  if (m.frames == 0) return m;
  const double n = m.frames;
  for (double& j : m.joint_m) j /= n;
  m.height_m = height / n, m.mpjpe_m /= n, m.mpjpe_world_m /= n, m.effector_m /= n, m.effector_world_m /= n;
  m.inferred_m /= n;
  return m;
}

ClipErrors clip_errors(const AeModel& model, const motion::Motion& prepared, const ReconstructOptions& options) {
  ClipErrors e;
  motion::Motion decoded = reconstruct(model, prepared, network_alone());
  e.network = reconstruction_error(model, prepared, decoded);
  pin_inputs(model, prepared, decoded, options);
  e.pinned = reconstruction_error(model, prepared, decoded);
  // The mean of the training features, denormalised from zero; the root is pinned, so its travel does not matter.
  const torch::Tensor mean = model.net->denormalise(torch::zeros({1, static_cast<int64_t>(model.joints.size() + 1) * kDualQuatChannels, 1}));
  motion::Motion held = motion_from_features(prepared.skeleton, model.joints, mean[0].expand({-1, prepared.frame_count()}),
                                             prepared.root_position(0), 0, prepared.frame_time_s);
  pin_inputs(model, prepared, held, options);
  e.mean_pose = reconstruction_error(model, prepared, held);
  return e;
}

ClipErrors mean_error(const std::vector<ClipErrors>& errors) {
  std::vector<ReconstructionError> network, pinned, mean_pose;
  for (const ClipErrors& e : errors) network.push_back(e.network), pinned.push_back(e.pinned), mean_pose.push_back(e.mean_pose);
  return {mean_error(network), mean_error(pinned), mean_error(mean_pose)};
}

}  // namespace puppetry::retarget
