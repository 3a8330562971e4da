// The last step of a synthesis: each foot held where it touches down while its labels say it is
// down, the legs solved to reach (transfer/foot_lock.h, as the retargeting methods finish).
#pragma once
#include <cstdint>
#include <vector>

#include "motion/ik.h"
#include "motion/motion.h"

namespace puppetry::synth {

// `motion` on `exemplar`'s skeleton, both canonical; `contact` ([foot * frames + frame], the
// exemplar's feet in roles order: Synthesis::contact) says when each foot is down (empty: labelled
// from `motion` itself). A body without feet (a snake) is left as it is (an empty summary).
motion::IkSummary lock_feet(motion::Motion& motion, const motion::Motion& exemplar, const std::vector<uint8_t>& contact = {},
                            int threads = 1);

}  // namespace puppetry::synth
