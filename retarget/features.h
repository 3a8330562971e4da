// Motions as the autoencoder's tensors, and back, frames last.
//
// Each frame is seen from the root's heading: its position and its turn about the up axis (Y)
// are taken out. Every modelled joint is a dual quaternion in that frame (root-space rotation
// and position, as SparsePoser's, less the heading), and the global node carries the travel
// [dx, y, dz, dyaw, 0 …]: the step to the next frame in the heading frame (metres), the root's
// height (metres) and the turn to the next frame (radians). The features do not change when
// the whole motion turns about the up axis, so no network has to learn that it could.
#pragma once
#include <torch/torch.h>

#include <vector>

#include "motion/motion.h"

namespace puppetry::retarget {

// One clip's raw (not normalised) features at the modelled joints `joints` (input-skeleton ids).
struct ClipFeatures {
  torch::Tensor features;  // [(J + 1) × 8, frames]
  torch::Tensor offsets;   // [(J + 1) × 3], metres; the root's and the global node's are zero
  motion::Vec3 start = motion::Vec3::Zero();  // root position at frame 0
  double start_yaw_rad = 0;                   // heading at frame 0
  int frames() const { return static_cast<int>(features.size(1)); }
};

// How a species' heading is read from its root: the direction of one local axis of the root,
// projected on the floor; and each joint's typical rotation once the heading is out, which picks
// the sign of every frame's. Chosen per species from data (heading_frame_of), since rigs' root
// axes point every which way (MANN's dog stands on its side at rest).
struct HeadingFrame {
  int axis = 2;                            // 0, 1, 2: the root's local X, Y or Z
  // Per skeleton joint, its mean rotation: the root's heading-free, the others' local.
  std::vector<motion::Quat> reference;
};

// The local axis that stays closest to horizontal over the clip, and the mean rotations left.
HeadingFrame heading_frame_of(const motion::Motion& motion);

// The frame for clips mirrored by motion::mirror(map, axis): each joint's reference is its
// partner's, reflected, so a mirrored clip keeps its original's signs. (The original references
// would not do: a rig's joint frames need not be symmetric, and MANN's mirrored head and
// shoulders crossed their hemispheres' edges.) The root's stays: mirroring kept its signs.
HeadingFrame mirror_heading_frame(const HeadingFrame& frame, const std::vector<int>& mirror_map, int axis);

// The heading (turn about Y, as the quaternion (c, 0, s, 0)) of a root rotation.
motion::Quat heading_of(const motion::Quat& root_rotation, const HeadingFrame& frame);

// Signs need no unrolling: the root's heading-free rotation is taken in the hemisphere of its
// reference, and each other joint's local rotation in its reference's. (Around the identity, as
// before, MANN's spine and forelegs flipped sign up to 45 times a clip: its rig's local rotations
// pass 180°.) Throws unless `frame` has a reference per joint.
ClipFeatures clip_features(const motion::Motion& motion, const std::vector<int>& joints, const HeadingFrame& frame);

// The motion of `skeleton` the features [(J + 1) × 8, frames] describe: modelled joints from their
// dual quaternions, the others at rest relative to their parents; the root starts at `start`,
// heading `start_yaw_rad`.
motion::Motion motion_from_features(const motion::Skeleton& skeleton, const std::vector<int>& joints,
                                    const torch::Tensor& features, const motion::Vec3& start, double start_yaw_rad,
                                    double frame_time_s);

// Per-channel mean and standard deviation over frames [C, N]; deviations below `min_std`
// (constant channels) become 1 so they are left as they are.
void channel_stats(const torch::Tensor& frames, torch::Tensor& mean, torch::Tensor& std, double min_std = 1e-3);

// The same for features [(J + 1) × 8, N], with `varying` 1 where a channel changes at all. A
// channel that barely varies in the training data would be blown up by its own deviation and
// throw the network off on any clip where it varies more (MANN's sideways steps), so each is
// floored at a quarter of the mean deviation of its kind: the same component over all joints,
// or the other horizontal step for the travel.
void feature_stats(const torch::Tensor& frames, torch::Tensor& mean, torch::Tensor& std, torch::Tensor& varying);

// Features [C, F] extended to at least `frames` by holding the last frame (a clip shorter than a
// window, in training and in reconstruction alike).
torch::Tensor hold_last_frame(const torch::Tensor& features, int64_t frames);

// Root-space joint positions [B, joints, 3, T] by forward kinematics from the rotations of dual
// quaternions [B, joints, 8, T] (normalised here) and the bones [B, joints, 3]: what a decoded
// clip's joints will be, since decoding keeps the rotations and the skeleton's bone lengths.
torch::Tensor fk_positions(const torch::Tensor& dq, const torch::Tensor& bones, const std::vector<int>& parents);

}  // namespace puppetry::retarget
