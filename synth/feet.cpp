#include "synth/feet.h"

#include <algorithm>
#include <cmath>

#include "motion/roles.h"
#include "transfer/body.h"
#include "transfer/foot_lock.h"

namespace puppetry::synth {

motion::IkSummary lock_feet(motion::Motion& m, const motion::Motion& exemplar, const std::vector<uint8_t>& contact, int threads) {
  const motion::Roles roles = motion::detect_roles(exemplar);
  if (roles.feet().empty()) return {};
  const transfer::Body body = transfer::body_of_clip(exemplar, roles, "exemplar");
  const int release = std::max(1, static_cast<int>(std::lround(0.12 * m.fps())));
  transfer::FootGoals goals = transfer::own_contact_goals(m, body);
  // Down where both say so: the carried contacts keep the exemplars' timing, the output's own
  // labels veto a stance its feet do not make (held there, a foot's goal drifted a metre from a
  // short exemplar's root path).
  if (contact.size() == goals.contact.size())
    for (size_t i = 0; i < contact.size(); ++i) goals.contact[i] = goals.contact[i] && contact[i];
  transfer::lock_stances(goals, release);
  transfer::ReachOptions reach;
  reach.threads = threads;
  reach.ranges = body.joint_ranges;
  return transfer::reach_goals(m, goals, reach);
}

}  // namespace puppetry::synth
