// Sampled tracking (after SAMCON, Liu et al. 2010): where plain tracking falls, search for small
// offsets to the servo targets that keep the creature up. The rollout advances a window at a time;
// each window tries random offsets from the best few states so far and keeps the best few by how
// closely they follow the motion. No outside force is ever applied: whatever the search finds, the
// creature's own actuators did.
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include "sim/tracking.h"

namespace puppetry::sim {

struct SearchOptions {
  int window_frames = 6;        // frames committed at a time
  int beam = 8;                 // states kept after each window
  int samples = 8;              // trials from each kept state per window
  double offset_rad = 0.02;     // spread (σ) of a window's new target offset, per hinge
  // … and of the body's shift over its planted feet (servo targets moved by leg Jacobians)
  double shift_m = 0.04;
  double turn_rad = 0.1;
  double offset_decay = 0.5;    // how much of the previous window's offset a trial starts from
  int retries = 8;              // when every trial falls: back one window more each time, twice the trials…
  double retry_spread = 1.3;    // … and spreads this much wider
  uint64_t seed = 1;
  int threads = 0;              // worker threads (0: the hardware's)
};

struct SearchSummary {
  TrackingTrace trace;                    // of the kept rollout (the best at the end)
  int nu = 0;
  std::vector<double> target_offset_rad;  // [frame * nu + actuator]: the offsets it ran with
  long trials = 0;                        // windows simulated in all
  int backtracks = 0;
  double seconds = 0;
};

// Called after each committed window with the frames done and all of them; return false to stop.
using SearchProgress = std::function<bool(int frames_done, int frames)>;

// Arguments as for track(); `tracking.assist` must be off.
SearchSummary search_tracking(const Creature& creature, const motion::Motion& motion, const TrackingOptions& tracking,
                              const std::vector<double>* feed_forward, const motion::ContactLabels* contacts,
                              const SearchOptions& options = {}, const SearchProgress& progress = {});

}  // namespace puppetry::sim
