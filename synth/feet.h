// The last step of a synthesis: each foot held where it touches down while its labels say it is
// down, the legs solved to reach (transfer/foot_lock.h, as the retargeting methods finish).
#pragma once
#include <cstdint>
#include <vector>

#include "motion/ik.h"
#include "motion/motion.h"
#include "transfer/body.h"

namespace puppetry::synth {

// Each foot's point to hold (roles order): of its subtree's joints and end sites, the one that
// moves least in `exemplar` while its own labels hold that foot down: a paw's toe tip, which
// stays put, not its ankle, which rolls forward over it (held, it swung the toes along the floor).
std::vector<int> still_soles(const motion::Motion& exemplar, const motion::Roles& roles);

// `motion` on `exemplar`'s skeleton, both canonical; `contact` ([foot * frames + frame], the
// exemplar's feet in roles order: Synthesis::contact) says when each foot is down (empty: labelled
// from `motion` itself). A body without feet (a snake) is left as it is (an empty summary).
motion::IkSummary lock_feet(motion::Motion& motion, const motion::Motion& exemplar, const std::vector<uint8_t>& contact = {},
                            int threads = 1);
// The same on a known body (its soles and joint ranges); `contact_feet` are the joints `contact`'s
// rows are of (Synthesis::feet): a body's foot not among them goes by its own labels alone. With
// `veto` off the given contacts alone decide (a clip put on another rig, whose stance feet slide
// until locked, so that its own labels miss its stances).
motion::IkSummary lock_feet(motion::Motion& motion, const transfer::Body& body, const std::vector<int>& contact_feet,
                            const std::vector<uint8_t>& contact, int threads = 1, bool veto = true);

}  // namespace puppetry::synth
