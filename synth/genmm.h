// Example-based motion synthesis after GenMM (Li et al., SIGGRAPH 2023): new motion of any length
// from a few clips of one skeleton, without training. A pyramid of the exemplars is matched coarse
// to fine: at each level every patch of the motion being made takes its nearest exemplar patch
// under bidirectional similarity (a distance normalised by how well that exemplar patch is already
// covered), and each frame becomes the mean of the patches over it.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "motion/motion.h"

namespace puppetry::synth {

struct SynthesisOptions {
  double seconds = 10;          // of the output
  uint64_t seed = 1;
  int patch_frames = 11;        // at every level, at `fps`
  // Frames a second the matching runs at: a patch should span a fraction of a step whatever the
  // capture rate (11 frames at 120 fps is 0.09 s, and a CMU walk came out jittering); exemplars
  // above it are resampled to it, and the output back to the exemplars' rate. 0: theirs.
  double fps = 30;
  double pyramid_factor = 0.75; // each level's length over the next finer one's
  double coarse_ratio = 0.2;    // the coarsest level's length over the exemplars' (not under 2 patches)
  int iterations = 3;           // match-and-vote rounds per level
  double alpha = 0.01;          // bidirectional similarity: small favours covering every exemplar patch
  // Patches are compared in their first this many principal components (of the exemplar's patches
  // at each level; 0: in full). 64 kept the matches and cut the distance products fourfold.
  int pca_dims = 64;
  // Coherent matching: every match a path through the keys (Viterbi) that pays this many median
  // nearest distances a seam, so that a run of exemplar patches goes on in step (or holds a still
  // pose) where the nearest patches would jump. 0: each patch its nearest (GenMM as published),
  // whose bidirectional distance does not penalise reusing an exact match, so that the output
  // could settle on one patch: a statue gliding along at the clip's speed (CMU 07_04: 67 % of it).
  double seam_cost = 30;
  // The output made of the runs of exemplar frames the finest matches point at, laid end to end
  // in their travel heading and cross-faded over seam_blend_s either side of each seam, instead
  // of each frame the mean of the patches over it (GenMM's vote, `false`): within a run legs, root
  // and contacts are one exemplar's, so planted feet stay planted where a mean of patches from
  // different steps slides (bench/README: 8 of 8 outputs graded no worse than their exemplar, 7 voted).
  bool copy_runs = true;
  double seam_blend_s = 0.1;
  bool loop = false;            // the output's end runs on into its start
  int threads = 0;              // for the distance products (0: the hardware's)
  bool Validate(std::string* why) const;
};

struct SynthesisSummary {
  int frames = 0, levels = 0;
  int exemplar_frames = 0;      // of all exemplars
  double seconds = 0;           // wall clock of the synthesis (not of foot locking)
  // Share of the exemplars' frames inside some output patch's nearest exemplar patch at the finest
  // level: how much of the exemplars the output uses (GenMM's matches, not GANimator's threshold).
  double coverage = 0;
  int seams = 0;                // with copy_runs: where the output jumps from one exemplar run to another
};

struct Synthesis {
  motion::Motion motion;        // on the first exemplar's skeleton, at the exemplars' frame rate
  SynthesisSummary summary;
  // [frame]: the exemplar frame (exemplar index, frame) the finest level's patch starting at this
  // frame (past the last patch: the last one) matched, at this frame's place in it; with
  // copy_runs, the frame copied there.
  std::vector<std::pair<int, int>> source_frame;
  // The exemplars' foot contacts carried along as channels, as GenMM does, so that the output's
  // stances are the exemplars' and not guessed from its (blurred) feet: the feet (joints) and
  // [foot * frames + frame] 1 down. No feet found: both empty.
  std::vector<int> feet;
  std::vector<uint8_t> contact;
};

// `exemplars`: canonical clips (meters, Y-up) of one skeleton (same joint names and parents) and one
// frame rate, each at least two patches long at the matching rate. Throws motion::Error naming the exemplar otherwise.
// The same exemplars, options and seed give the same motion.
Synthesis synthesize(const std::vector<motion::Motion>& exemplars, const SynthesisOptions& options);

// Synthesis that follows a guide: `guide` (canonical, on the exemplars' skeleton, any frame rate;
// a rough retarget, say) sets the output's length, chooses the coarsest level's patches by the
// root's path alone (speed and turn in its heading frame, a stride's mean; height), and in every
// match after holds that path and the feet's contacts to its own (GuideOptions: which, and their
// weight); the other channels come from the exemplars' patches. The root then travels the guide's path exactly. The output, at the
// exemplars' rate, spans the guide's time (to its last frame or a frame past it). In this mode features are
// heading-relative, so a guide may head where no exemplar does. `options.seconds` is not used;
// `options.loop` must be off; a guide shorter than two patches is matched with patches half its length.
struct GuideOptions {
  double weight = 2;          // of the contacts against a joint's rotation (the path's: as much again as the whole pose)
  bool hold_height = true;    // the root's height held to the guide's
  bool hold_contacts = true;  // the feet's contacts held to the guide's
};
Synthesis synthesize_guided(const std::vector<motion::Motion>& exemplars, const motion::Motion& guide, const SynthesisOptions& options,
                            const GuideOptions& guide_options = {});

// A guide on the exemplars' skeleton that travels `path`'s root path (its x and z, facing where it
// goes, as the exemplars' root faces where they go), for synthesize_guided with the height and the
// contacts not held: `synthesize --keep-root-path`. `path`: canonical, any skeleton and rate.
motion::Motion path_guide(const motion::Motion& path, const std::vector<motion::Motion>& exemplars);

}  // namespace puppetry::synth
