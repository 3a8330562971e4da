// How good a synthesis is against its exemplars: GANimator's measures (Li et al., SIGGRAPH 2022),
// computed as its evaluation code does, but in memory linear in each clip pair (L × L_ex) instead of
// its L² × L_ex table. Poses are every joint's local rotation in 6D, flattened; two frames differ by
// the Euclidean norm of their difference; clips are compared at 30 fps.
#pragma once
#include <string>
#include <vector>

#include "motion/motion.h"

namespace puppetry::synth {

struct QualityOptions {
  double fps = 30;                 // both resampled to this when faster (GANimator's rate)
  int coverage_frames = 30;        // an exemplar window of this many frames is covered when…
  double coverage_threshold = 2.0; // …some window of the synthesis is within this mean frame distance
  int local_frames = 15;           // local diversity's window
  int global_min_frames = 30;      // global diversity's shortest segment
  bool Validate(std::string* why) const;
};

struct Quality {
  double coverage = 0;          // share of the exemplars' windows the synthesis has something close to
  double global_diversity = 0;  // mean frame distance after cutting the synthesis into exemplar segments (≥ min frames) at least cost
  double local_diversity = 0;   // mean over the synthesis's windows of the distance to the nearest exemplar window
};

// `synthesis` and `exemplars` of one skeleton. Throws motion::Error when a clip is shorter than a window.
Quality synthesis_quality(const motion::Motion& synthesis, const std::vector<motion::Motion>& exemplars, const QualityOptions& options = {});

}  // namespace puppetry::synth
