// The yardstick every retargeting method is judged by (eval-retarget): errors against a known
// truth, path agreement with the source, and realism against a species' real motion.
#pragma once
#include <string>
#include <vector>

#include "motion/motion.h"
#include "motion/roles.h"

namespace puppetry::transfer {

// Against the truth of a procedural pair (the pair's other clip), over the frames both have.
struct TruthErrors {
  double mpjpe_percent = 0;       // root-relative joint positions, % of the target's rest height
  double contact_f1 = 0;          // the output's contact labels against the truth's, all feet
  double stride_frequency_error = 0;  // |f − f_truth| / f_truth
  double speed_error = 0;         // |v − v_truth| / v_truth, speeds along the paths
};
// Both clips on the same skeleton; `output` is resampled to `truth`'s frame rate first.
TruthErrors truth_errors(const motion::Motion& output, const motion::Motion& truth, const motion::Roles& roles);

// Turning of the target's root path against the source's (scaled by the length ratio).
struct PathAgreement {
  double turn_error_deg = 0;      // |total heading change of the target − of the source|
  double curvature_error = 0;     // |mean |κ| of the target − of the source| / max(the source's, 0.05 1/m)
};
PathAgreement path_agreement(const motion::Motion& output, const motion::Roles& output_roles, const motion::Motion& source,
                             const motion::Roles& source_roles, double length_scale);

// Realism: a clip seen as windows of one second, each ten samples 0.1 s apart of the feet (in
// order of side and place from the back), the head and the root height, relative to the root in
// its heading frame and divided by the leg length, with their velocities in √(g·leg) units.
struct RealismSet {
  int features_per_frame = 0;
  std::vector<std::vector<double>> windows;  // per window
  std::vector<int> file_of_window;
  std::vector<std::vector<double>> frames;   // per-frame features, for the Fréchet distance
  double real_nn_mean = 0;                   // mean NN distance of real windows to other files' windows
};
// Per-frame features of a canonical clip; empty when the roles lack feet.
std::vector<std::vector<double>> realism_frames(const motion::Motion& motion, const motion::Roles& roles, double leg_m);
// Builds the reference set of a species from its real clips (each with roles and leg length).
RealismSet realism_set(const std::vector<std::vector<std::vector<double>>>& clips_frames, double fps);
struct Realism {
  double ratio = 0;               // mean NN distance of the clip's windows / the real data's own (1 = as real as real)
  double frechet = 0;             // Fréchet distance of per-frame features to the real data's
  int windows = 0;
};
Realism realism(const RealismSet& set, const std::vector<std::vector<double>>& clip_frames, double fps);

// MPJPE (% of rest height) of root-relative positions between a clip and its round trip, over the frames both have.
double cycle_mpjpe_percent(const motion::Motion& original, const motion::Motion& round_trip);

}  // namespace puppetry::transfer
