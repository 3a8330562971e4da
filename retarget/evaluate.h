// Using a trained autoencoder on whole clips: prepare, reconstruct, and measure the error.
#pragma once
#include <functional>
#include <vector>

#include "motion/fk.h"
#include "motion/ik.h"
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

// How reconstruct finishes the network's output.
struct ReconstructOptions {
  // SparsePoser's IK stage, solved rather than learnt: the primal joints, which are the network's
  // input, are put back where the input has them (the root placed and turned, the end effectors
  // reached and turned), and the other modelled joints turned the least that lets them reach
  // (pin_inputs). Off: the network's output as it is.
  bool pin_inputs = true;
  // A miss of one body height weighs as this many radians of turn (the IK's position weight is
  // this over the height, its rotation weight ik.rotation_weight_per_rad): 5 with 0.1 rad lets a
  // joint turn half a radian sooner than leave an effector 1 % of the height short. Chosen on the
  // validation files (MANN D1_007, CMU 02_01): 0.03 and 0.3 rad were within 0.03 % of height of
  // 0.1, 1 rad 0.1–0.3 % worse.
  double position_weight_per_height = 5;
  motion::IkOptions ik;
};
ReconstructOptions network_alone();

// The windowing reconstruct_features uses, for any network over windows: `apply` takes raw
// windows [N, C, W] (their first frames in `starts`) and returns raw [N, C', W]; the result is
// [C', F], overlap-added with a Hann window. A clip shorter than a window is one window, its
// length rounded up to `multiple` frames by repeating its last frame.
using WindowFunction = std::function<torch::Tensor(const torch::Tensor& windows, const std::vector<int64_t>& starts)>;
torch::Tensor overlap_add(const torch::Tensor& features, int64_t window, int64_t multiple, const WindowFunction& apply);  // pin_inputs off

// The prepared clip encoded and decoded, on the clip's own skeleton.
motion::Motion reconstruct(const AeModel& model, const motion::Motion& prepared, const ReconstructOptions& options = {});

// Puts `decoded`'s primal joints where `prepared` has them and solves the rest by IK, as above.
// Throws motion::Error unless both are the same clip's frames on the same skeleton.
motion::IkSummary pin_inputs(const AeModel& model, const motion::Motion& prepared, motion::Motion& decoded,
                             const ReconstructOptions& options = {});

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
  double inferred_m = 0;  // pose error over the modelled joints that are not primal: those the network infers
  std::vector<double> joint_m;  // pose error of each modelled joint (model.joints' order), metres
  double percent(double metres) const { return height_m > 0 ? 100 * metres / height_m : 0; }
};
ReconstructionError reconstruction_error(const AeModel& model, const motion::Motion& original, const motion::Motion& decoded);

// The creature's height as it moves: the median over frames of its vertical extent (joints and
// end sites). The rest pose will not do: many rigs' zero pose is no pose at all (MANN's dog).
double body_height_m(const motion::Motion& motion);
double body_height_m(const motion::Poses& poses);  // the same from its forward kinematics

// Frame-weighted mean of several clips' errors.
ReconstructionError mean_error(const std::vector<ReconstructionError>& errors);

// One clip's errors: the network's output as it is, and pinned to the input; and, to tell what
// the network adds to the IK, the training data's mean pose held on every frame, pinned the same way.
struct ClipErrors {
  ReconstructionError network, pinned, mean_pose;
};
ClipErrors clip_errors(const AeModel& model, const motion::Motion& prepared, const ReconstructOptions& options = {});
ClipErrors mean_error(const std::vector<ClipErrors>& errors);

}  // namespace puppetry::retarget
