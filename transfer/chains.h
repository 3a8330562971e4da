// Chain mapping, the kinematic method's first stage: which source joint each target joint turns
// with, and how each source joint turns about the clip's mean pose.
#pragma once
#include <vector>

#include "motion/fk.h"
#include "transfer/body.h"
#include "transfer/correspondence.h"

namespace puppetry::transfer {

// Per target joint, the source joint whose turning it copies (-1: it keeps its rest pose on its
// parent). The root drives the root; each paired non-foot effector's chain (the head's and the
// tail's from the root, a limb's from where it leaves the body) drives its pair's, joint by joint
// at the same place along the chain (bone length from the base, as a fraction of the chain's).
// Legs are left to the IK.
std::vector<int> joint_drivers(const Body& source, const Body& target, const Correspondence& correspondence);

// Per frame and source joint ([frame * joints + joint]), its global rotation seen from the heading
// (`heading`, per frame) relative to its mean over the clip: how it turns about the clip's mean
// pose. Only the joints in `used` are filled.
std::vector<motion::Quat> turns_about_mean(const motion::Poses& poses, const std::vector<motion::Quat>& heading,
                                           const std::vector<bool>& used);

}  // namespace puppetry::transfer
