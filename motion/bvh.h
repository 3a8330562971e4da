// BVH read and write. Reading is one pass over the bytes with no allocation per number; writing
// keeps names, channel layout, end sites and joint order so read → write → read is exact.
#pragma once
#include <string>
#include <string_view>

#include "motion/motion.h"

namespace puppetry::motion {

// Parses BVH text. `source` names the text in errors ("source:line: what was expected").
// Angles become quaternions; lengths stay in the file's unit (see normalise.h). Throws Error.
Motion parse_bvh(std::string_view text, const std::string& source = "<bvh>");
Motion read_bvh(const std::string& path);

// Formats a motion as BVH in its skeleton's channel layout. Euler angles follow each joint's
// previous frame, so curves stay continuous. Throws Error if a joint without rotation channels
// carries a rotation, or a joint without position channels has moved from its offset.
std::string format_bvh(const Motion& motion);
// Writes atomically (temporary file, then rename).
void write_bvh(const Motion& motion, const std::string& path);

}  // namespace puppetry::motion
