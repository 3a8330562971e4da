// The skeletons of the built-in creatures, in meters, Y-up, facing +Z, standing with feet on y = 0.
#pragma once
#include <string>

#include "motion/skeleton.h"

namespace puppetry::models {

motion::Skeleton human_skeleton();    // 22 joints, CMU/Xsens-like names, 1.75 m tall
motion::Skeleton dog_skeleton();      // 21 joints, MANN-dog names, 0.54 m at the withers
motion::Skeleton hexapod_skeleton();  // 20 joints: thorax, head, six legs of coxa, femur, tibia
// "builtin:human" → human_skeleton(); throws motion::Error for an unknown name.
motion::Skeleton builtin_skeleton(const std::string& name);

}  // namespace puppetry::models
