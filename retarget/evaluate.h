// Using a trained autoencoder on whole clips: prepare, reconstruct, and measure the error.
#pragma once
#include <vector>

#include "motion/motion.h"
#include "retarget/model.h"

namespace puppetry::retarget {

// A canonical clip (metres, Y-up) as the model takes it: leading jump frames (CMU's T-pose) cut,
// resampled to the model's frame rate. Throws motion::Error unless it fits the model's skeleton.
motion::Motion prepare_clip(const AeModel& model, const motion::Motion& canonical, const std::string& source);

// Raw features of a prepared clip through the network, in windows of the training length a
// quarter window apart, blended by a Hann window. The network's receptive field (about 200 frames
// at kernel 15) is wider than a window, so it learnt with zero padding in view: a whole clip at
// once would show it context it never saw. A clip shorter than a window repeats its last frame.
torch::Tensor reconstruct_features(const AeModel& model, const torch::Tensor& features, const torch::Tensor& offsets);

// The prepared clip encoded and decoded, on the clip's own skeleton.
motion::Motion reconstruct(const AeModel& model, const motion::Motion& prepared);

// Position errors of a reconstruction over its modelled joints, in metres. The pose error (mpjpe_m,
// effector_m) compares each clip seen from its own root: position and heading taken out, the
// root's tilt kept (SparsePoser's MPJPE, whose root came from a tracker). World compares them as
// they stand, so drift of the integrated travel and turning counts too. End effectors are the
// primal joints besides the root.
struct ReconstructionError {
  int frames = 0;
  double height_m = 0;  // body_height_m of the original, the scale of the percentages
  double mpjpe_m = 0, mpjpe_world_m = 0;
  double effector_m = 0, effector_world_m = 0;
  std::vector<double> joint_m;  // pose error of each modelled joint (model.joints' order), metres
  double percent(double metres) const { return height_m > 0 ? 100 * metres / height_m : 0; }
};
ReconstructionError reconstruction_error(const AeModel& model, const motion::Motion& original, const motion::Motion& decoded);

// The creature's height as it moves: the median over frames of its vertical extent (joints and
// end sites). The rest pose will not do: many rigs' zero pose is no pose at all (MANN's dog).
double body_height_m(const motion::Motion& motion);

// Frame-weighted mean of several clips' errors.
ReconstructionError mean_error(const std::vector<ReconstructionError>& errors);

}  // namespace puppetry::retarget
