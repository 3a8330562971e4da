// retarget --method examples: Motion2Motion's idea (Chen et al., SIGGRAPH Asia 2025) in Puppetry's
// terms, without training. The source goes onto the target through the role correspondence (the
// kinematic method: its chains, scaled lengths and Froude time); that rough retarget then guides
// a synthesis from the target species' own example clips (synthesize_guided): every patch of the
// output is a real target patch chosen for moving as the source does (root speed, turning, height
// and the feet's contacts), the root travels the source's scaled path, and the feet are locked.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "motion/motion.h"
#include "transfer/body.h"
#include "transfer/correspondence.h"
#include "transfer/retarget.h"

namespace puppetry::synth {

// The target's examples: the clips of `examples` meant for it (plain paths, or "SPECIES=PATH" with
// its name; folders give their *.bvh), normalised and put on its skeleton (motion::pose_onto: the
// same topology is needed); none given: its built-in creature's gaits. Throws motion::Error naming
// the file or the target. Made once per target and list, and shared (eval-retarget asks for every clip).
std::shared_ptr<const std::vector<motion::Motion>> target_examples(const transfer::Body& target, const std::vector<std::string>& examples);

transfer::RetargetResult retarget_examples(const motion::Motion& source, const transfer::Body& source_body, const transfer::Body& target,
                                           const transfer::Correspondence& correspondence, const transfer::RetargetOptions& options);

// Adds "examples" to transfer::method_names() (the binaries call it once at start).
void register_examples_method();

}  // namespace puppetry::synth
