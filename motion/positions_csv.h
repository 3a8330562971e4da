// World positions of every joint and end site per frame as CSV: frame,joint,x,y,z.
#pragma once
#include <string>

#include "motion/motion.h"

namespace puppetry::motion {

// End sites are named "<parent>_end" (a second one of the same joint "<parent>_end2", …).
std::string point_name(const Skeleton& skeleton, int point);
std::string format_positions_csv(const Motion& motion);

}  // namespace puppetry::motion
