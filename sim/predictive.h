// Predictive sampling (after MuJoCo MPC's predictive sampling, Howell et al. 2022) over the
// landed servo controller: every `replan_s` the controller's servo targets get a plan of small
// corrections, a body shift over the planted feet and a step placement for the swinging ones,
// chosen among `samples` noisy variants of the last plan by rolling each `horizon_s` ahead and
// keeping the one that stays closest to the motion. Unlike the window search (sim/search.h) a
// plan is judged by where it leads, not by where it is when committed. No outside force is ever
// applied: what it finds, the creature's own actuators did.
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include "sim/tracking.h"

namespace puppetry::sim {

struct PredictiveOptions {
  double horizon_s = 0.3;     // how far each candidate plan is rolled out
  double replan_s = 0.05;     // how much of the chosen plan is committed before planning again
  int samples = 12;           // candidate plans per replan (the last plan and the plain controller among them)
  // Spread (σ) of a candidate's change at each knot of the plan:
  double shift_m = 0.03;      // the body's shift over its planted feet
  double turn_rad = 0.08;     // … and its turn
  double step_m = 0.05;       // the swinging feet's landing place, horizontal
  // The last plan carried on (or the plain controller) is kept without sampling while its mean
  // cost per frame over the horizon (sim::off_motion_cost) stays under this.
  double settled_cost = 0.2;
  double fall_cost = 20;      // cost per frame of the horizon left when a candidate falls
  // When every candidate falls within the horizon: up to `escalations` more rounds of
  // `escalation_samples`, each `escalation_spread` times wider, before one is committed.
  int escalations = 2;
  int escalation_samples = 24;
  double escalation_spread = 1.5;
  // When even those fall: go back `backtrack_commits` × the attempt's number of committed
  // stretches and plan from there, up to `backtracks` times before the furthest frame reached
  // moves on.
  int backtracks = 4;
  int backtrack_commits = 2;
  // Frames simulated in all, × the clip's, after which only the last plan and the plain controller
  // are tried (no more rounds or going back): what bounds the cost of a clip that cannot be kept up.
  double budget = 150;
  uint64_t seed = 1;
  int threads = 0;            // worker threads (0: the hardware's); the result does not depend on it
};

struct PredictiveSummary {
  TrackingTrace trace;
  int nu = 0;
  std::vector<double> target_offset_rad;  // [frame * nu + actuator]: the corrections it ran with
  long rollouts = 0;                      // candidate plans simulated
  int backtracks = 0;
  double seconds = 0;
};

// Called after each committed stretch with the frames done and all of them; return false to stop.
using PredictiveProgress = std::function<bool(int frames_done, int frames)>;

// Arguments as for track(); `tracking.assist` must be off.
PredictiveSummary predictive_tracking(const Creature& creature, const motion::Motion& motion, const TrackingOptions& tracking,
                                      const std::vector<double>* feed_forward, const motion::ContactLabels* contacts,
                                      const PredictiveOptions& options = {}, const PredictiveProgress& progress = {});

}  // namespace puppetry::sim
