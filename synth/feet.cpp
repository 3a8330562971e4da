#include "synth/feet.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "motion/contacts.h"
#include "motion/fk.h"

#include "motion/roles.h"
#include "transfer/body.h"
#include "transfer/foot_lock.h"

namespace puppetry::synth {

std::vector<int> still_soles(const motion::Motion& exemplar, const motion::Roles& roles) {
  const motion::ContactLabels labels = motion::label_contacts(exemplar, roles);
  const motion::Poses poses = motion::forward_kinematics(exemplar);
  std::vector<int> soles;
  for (size_t k = 0; k < roles.feet().size(); ++k) {
    const int foot = roles.feet()[k];
    int best = foot;
    double least = std::numeric_limits<double>::infinity();
    for (int point : exemplar.skeleton.subtree_points(foot)) {
      double travel_m = 0;
      int frames = 0;
      for (int f = 1; f < exemplar.frame_count(); ++f) {
        if (!labels.in_contact(static_cast<int>(k), f) || !labels.in_contact(static_cast<int>(k), f - 1)) continue;
        const motion::Vec3 d = poses.position(f, point) - poses.position(f - 1, point);
        travel_m += std::hypot(d.x(), d.z()), ++frames;
      }
      const double mean_m = frames > 0 ? travel_m / frames : 0;
      if (mean_m < least - 1e-9) least = mean_m, best = point;
    }
    soles.push_back(best);
  }
  return soles;
}

namespace {

// A stance may not outlast the leg: where a held foot's own path has moved a third of the leg from
// where it touched down (a short run replayed over and over while the root creeps on and the carried
// contact stays down), the foot lifts for a frame and is set down again where it is. Held, its
// goal had drifted 0.9 m from the leg over 8 s (MANN D1_001, the IK missing by 7 cm on average).
void split_overlong_stances(transfer::FootGoals& g, double limit_m) {
  for (int k = 0; k < static_cast<int>(g.feet.size()); ++k) {
    for (int f = 0; f < g.frames;) {
      if (!g.down(k, f)) {
        ++f;
        continue;
      }
      const motion::Vec3 touchdown = g.at(f, k);
      for (; f < g.frames && g.down(k, f); ++f) {
        const motion::Vec3 d = g.at(f, k) - touchdown;
        if (std::hypot(d.x(), d.z()) > limit_m) {
          g.contact[static_cast<size_t>(k) * g.frames + f] = 0;
          ++f;
          break;
        }
      }
    }
  }
}

}  // namespace

motion::IkSummary lock_feet(motion::Motion& m, const motion::Motion& exemplar, const std::vector<uint8_t>& contact, int threads) {
  const motion::Roles roles = motion::detect_roles(exemplar);
  if (roles.feet().empty()) return {};
  transfer::Body body = transfer::body_of_clip(exemplar, roles, "exemplar");
  body.soles = still_soles(exemplar, roles);
  return lock_feet(m, body, roles.feet(), contact, threads);
}

motion::IkSummary lock_feet(motion::Motion& m, const transfer::Body& body, const std::vector<int>& contact_feet,
                            const std::vector<uint8_t>& contact, int threads, bool veto) {
  const std::vector<int> feet = body.roles.feet();
  if (feet.empty()) return {};
  const int release = std::max(1, static_cast<int>(std::lround(0.12 * m.fps())));
  transfer::FootGoals goals = transfer::own_contact_goals(m, body);
  // Down where both say so: the carried contacts keep the exemplars' timing, the output's own
  // labels veto a stance its feet do not make (held there, a foot's goal drifted a metre from a
  // short exemplar's root path).
  const size_t F = static_cast<size_t>(m.frame_count());
  if (contact.size() == contact_feet.size() * F && goals.contact.size() == feet.size() * F) {
    for (size_t k = 0; k < feet.size(); ++k) {
      const auto row = std::find(contact_feet.begin(), contact_feet.end(), feet[k]);
      if (row == contact_feet.end()) continue;
      const size_t r = static_cast<size_t>(row - contact_feet.begin());
      for (size_t f = 0; f < F; ++f) goals.contact[k * F + f] = (goals.contact[k * F + f] || !veto) && contact[r * F + f];
    }
  }
  split_overlong_stances(goals, body.leg_length_m / 3);
  transfer::lock_stances(goals, release);
  transfer::ReachOptions reach;
  reach.threads = threads;
  reach.ranges = body.joint_ranges;
  return transfer::reach_goals(m, goals, reach);
}

}  // namespace puppetry::synth
