#include "sim/predictive.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <random>
#include <thread>

namespace puppetry::sim {

namespace {

// A plan's parameters: the body's twist over its planted feet (x, y, z, then turns), then the
// swinging feet's landing shift (x, y, z).
constexpr int kParams = 9;

// Corrections as a piecewise-linear curve through knots `spacing` frames apart from `first`.
struct Plan {
  int first = 0, spacing = 1;
  std::vector<double> knots;  // [knot * kParams + p]
  int count() const { return static_cast<int>(knots.size()) / kParams; }
  // The parameters at frame g (held at the ends).
  void at(int g, double* p) const {
    const double u = std::clamp(static_cast<double>(g - first) / spacing, 0.0, count() - 1.0);
    const int k = std::min(static_cast<int>(u), count() - 2);
    const double a = count() > 1 ? u - k : 0;
    for (int i = 0; i < kParams; ++i) {
      p[i] = count() > 1 ? (1 - a) * knots[k * kParams + i] + a * knots[(k + 1) * kParams + i] : knots[i];
    }
  }
};

struct Candidate {
  Plan plan;
  double cost = 0;
  int failed_at = -1;                 // frame of a termination, -1 when none
  RolloutPoint committed;             // the state after the committed frames
  std::vector<FrameCheck> checks;     // of the committed frames
  std::vector<uint8_t> sole_contact;  // [i * feet + foot]
  std::vector<double> offset_rad;     // [i * nu + actuator]
};

void check_options(const TrackingOptions& tracking, const PredictiveOptions& o) {
  if (tracking.assist) throw Error("predictive_tracking: the assist must be off (the plans are what the creature can do alone)");
  if (!(o.horizon_s > 0) || !(o.replan_s > 0) || o.replan_s > o.horizon_s) {
    throw Error("predictive_tracking: horizon_s and replan_s must be positive, replan_s no longer than horizon_s");
  }
  if (o.samples < 2) throw Error("predictive_tracking: samples must be at least 2 (the last plan and the plain controller)");
  if (o.threads < 0) throw Error("predictive_tracking: threads must not be negative");
  if (!(o.shift_m >= 0) || !(o.turn_rad >= 0) || !(o.step_m >= 0) || !(o.fall_cost >= 0) || !(o.settled_cost >= 0)) {
    throw Error("predictive_tracking: shift_m, turn_rad, step_m, settled_cost and fall_cost must be 0 or more");
  }
  if (o.escalations < 0 || o.escalation_samples < 1 || !(o.escalation_spread >= 1) || o.backtracks < 0 || o.backtrack_commits < 1) {
    throw Error("predictive_tracking: escalations and backtracks must not be negative, escalation_samples and backtrack_commits at "
                "least 1, escalation_spread at least 1");
  }
  if (!(o.budget > 0)) throw Error("predictive_tracking: budget must be positive");
}

// The servo-target offsets of frame g for parameters p, through the frame's maps.
void offsets_of(const double* p, const double* shift_map, const double* step_map, int nu, double* out) {
  for (int i = 0; i < nu; ++i) {
    double v = 0;
    for (int k = 0; k < 6; ++k) v += shift_map[i * 6 + k] * p[k];
    for (int k = 0; k < 3; ++k) v += step_map[i * 3 + k] * p[6 + k];
    out[i] = v;
  }
}

}  // namespace

PredictiveSummary predictive_tracking(const Creature& c, const motion::Motion& motion, const TrackingOptions& tracking,
                                      const std::vector<double>* feed_forward, const motion::ContactLabels* contacts,
                                      const PredictiveOptions& o, const PredictiveProgress& progress) {
  check_options(tracking, o);
  const auto start_time = std::chrono::steady_clock::now();
  const int threads = std::max(1, o.threads > 0 ? o.threads : static_cast<int>(std::thread::hardware_concurrency()));
  std::vector<std::unique_ptr<Tracker>> trackers;
  std::vector<DataPtr> datas;
  for (int k = 0; k < std::min(threads, o.samples); ++k) {
    trackers.push_back(std::make_unique<Tracker>(c, motion, tracking, feed_forward, contacts));
    datas.push_back(trackers.back()->start());
  }
  const int frames = trackers[0]->frames(), nu = trackers[0]->model()->nu, feet = trackers[0]->feet();
  PredictiveSummary summary;
  summary.nu = nu;
  TrackingTrace& t = summary.trace;
  t.reset(frames, feet);
  t.weight_n = trackers[0]->weight_n();
  summary.target_offset_rad.assign(static_cast<size_t>(frames) * nu, 0);
  if (frames < 2) {
    t.survived_frames = frames;
    return summary;
  }
  std::vector<double> shift_maps(static_cast<size_t>(frames) * nu * 6), step_maps(static_cast<size_t>(frames) * nu * 3);
  for (int g = 0; g < frames; ++g) {
    trackers[0]->body_shift_map(g, &shift_maps[static_cast<size_t>(g) * nu * 6]);
    trackers[0]->step_map(g, &step_maps[static_cast<size_t>(g) * nu * 3]);
  }
  const double dt = motion.frame_time_s;
  const int horizon = std::max(2, static_cast<int>(std::lround(o.horizon_s / dt)));
  const int commit = std::clamp(static_cast<int>(std::lround(o.replan_s / dt)), 1, horizon);
  const int spacing = std::max(1, horizon / 2);
  const double sigma[kParams] = {o.shift_m, o.shift_m, o.shift_m, o.turn_rad, o.turn_rad, o.turn_rad, o.step_m, o.step_m, 0.5 * o.step_m};
  std::mt19937_64 random(o.seed);
  std::normal_distribution<double> normal(0, 1);

  Plan last;  // the plan being carried out: all zero at the start
  last.spacing = spacing;
  last.knots.assign(kParams, 0.0);
  RolloutPoint state = trackers[0]->save(datas[0].get());
  std::atomic<long> frames_simulated{0};
  // Where each committed plan started, to go back to when every candidate ahead falls.
  struct Start {
    int f;
    RolloutPoint state;
    Plan last;
  };
  std::vector<Start> history;
  int f = 0, frontier = 0, retries_left = o.backtracks, depth = 0;
  bool fell = false, stopped = false;
  while (f + 1 < frames && !fell && !stopped) {
    const int end = std::min(frames - 1, f + horizon), keep = std::min(commit, end - f);
    // Candidates: the last plan carried on, the plain controller (corrections eased out), and
    // noisy variants of the last plan; each starts from the corrections applied now. When every
    // one falls within the horizon, more are drawn, wider, before any is committed.
    std::vector<Candidate> candidates;
    double now[kParams];
    last.at(f, now);
    const int knots = 1 + (end - f + spacing - 1) / spacing;
    auto draw = [&](int count, double spread) {
      for (int n = 0; n < count; ++n) {
        const int j = static_cast<int>(candidates.size());
        Candidate& cand = candidates.emplace_back();
        Plan& p = cand.plan;
        p.first = f, p.spacing = spacing;
        p.knots.assign(static_cast<size_t>(knots) * kParams, 0.0);
        std::copy_n(now, kParams, p.knots.begin());
        for (int k = 1; k < knots; ++k) {
          double carried[kParams];
          last.at(f + k * spacing, carried);
          for (int i = 0; i < kParams; ++i) {
            p.knots[k * kParams + i] = j == 1 ? 0.0 : carried[i] + (j >= 2 ? spread * sigma[i] * normal(random) : 0.0);
          }
        }
      }
    };
    std::atomic<size_t> next{0};
    auto work = [&](int worker) {
      Tracker& tracker = *trackers[worker];
      mjData* d = datas[worker].get();
      std::vector<double> offset(nu);
      std::vector<uint8_t> soles(feet);
      double p[kParams];
      for (size_t j = next++; j < candidates.size(); j = next++) {
        Candidate& cand = candidates[j];
        tracker.resume(state, d);
        for (int g = f; g < end; ++g) {
          cand.plan.at(g + 1, p);
          offsets_of(p, &shift_maps[static_cast<size_t>(g + 1) * nu * 6], &step_maps[static_cast<size_t>(g + 1) * nu * 3], nu, offset.data());
          tracker.advance(d, g, offset.data());
          ++frames_simulated;
          const bool committed = g + 1 - f <= keep;
          std::fill(soles.begin(), soles.end(), 0);
          const FrameCheck check = tracker.check(d, g + 1, committed ? soles.data() : nullptr);
          cand.cost += off_motion_cost(tracker, d, g + 1, check);
          if (committed) {
            cand.checks.push_back(check);
            cand.sole_contact.insert(cand.sole_contact.end(), soles.begin(), soles.end());
            cand.offset_rad.insert(cand.offset_rad.end(), offset.begin(), offset.end());
            if (g + 1 - f == keep) cand.committed = tracker.save(d);
          }
          if (!check.failure.empty()) {
            cand.failed_at = g + 1;
            cand.cost += o.fall_cost * (end - g);
            break;
          }
        }
      }
    };
    int best = 0;
    auto run_drawn = [&](int count, double spread) {
      next = candidates.size();
      draw(count, spread);
      std::vector<std::thread> pool;
      for (size_t k = 1; k < trackers.size(); ++k) pool.emplace_back(work, static_cast<int>(k));
      work(0);
      for (std::thread& th : pool) th.join();
      // The cheapest candidate (the first of equals: the same choice whatever the threads).
      for (size_t j = 1; j < candidates.size(); ++j) {
        if (candidates[j].cost < candidates[best].cost) best = static_cast<int>(j);
      }
    };
    // The last plan and the plain controller first: where one of them stays close to the motion
    // over the whole horizon, there is nothing to search for (most of an easy clip).
    run_drawn(2, 1);
    // Past the budget only those two are tried: the rollout goes on, and may fall.
    const bool spent = frames_simulated > o.budget * frames;
    const bool settled = spent || (candidates[best].failed_at < 0 && candidates[best].cost < o.settled_cost * (end - f));
    double spread = 1;
    for (int round = 0; round <= o.escalations && !settled; ++round, spread *= o.escalation_spread) {
      // Behind the frontier (after going back) every round is an escalated one.
      run_drawn(round == 0 && f >= frontier ? o.samples - 2 : o.escalation_samples, spread);
      if (candidates[best].failed_at < 0) break;
    }
    summary.rollouts += static_cast<long>(candidates.size());
    if (candidates[best].failed_at >= 0 && retries_left > 0 && !history.empty() && !spent) {
      // A fall ahead whatever is done now: it may have been decided earlier. Go back further
      // each time, and plan from there with the escalated rounds.
      --retries_left, ++summary.backtracks;
      const int back = std::min(static_cast<int>(history.size()), o.backtrack_commits * ++depth);
      history.resize(history.size() - back + 1);
      f = history.back().f, state = std::move(history.back().state), last = std::move(history.back().last);
      history.pop_back();
      continue;
    }
    Candidate& chosen = candidates[best];
    for (size_t i = 0; i < chosen.checks.size(); ++i) {
      const int g = f + 1 + static_cast<int>(i);
      t.tracking_error_m[g] = chosen.checks[i].tracking_error_m;
      t.root_error_m[g] = chosen.checks[i].root_error_m;
      t.tilt_rad[g] = chosen.checks[i].tilt_rad;
      std::copy_n(&chosen.sole_contact[i * feet], feet, &t.sole_contact[static_cast<size_t>(g) * feet]);
      std::copy_n(&chosen.offset_rad[i * nu], nu, &summary.target_offset_rad[static_cast<size_t>(g) * nu]);
      if (!chosen.checks[i].failure.empty()) {
        t.failure = chosen.checks[i].failure;
        t.survived_frames = g;
        fell = true;
      }
    }
    if (fell) break;
    history.push_back({f, std::move(state), last});
    state = std::move(chosen.committed);
    last = std::move(chosen.plan);
    f += keep;
    if (f > frontier) frontier = f, retries_left = o.backtracks, depth = 0;
    if (progress && !progress(f, frames)) stopped = true;
  }
  if (!fell) t.survived_frames = stopped ? f : frames;
  // Frames past the end that abandoned branches wrote.
  for (int g = t.survived_frames + 1; g < frames; ++g) {
    t.tracking_error_m[g] = t.root_error_m[g] = t.tilt_rad[g] = 0;
    std::fill_n(&t.sole_contact[static_cast<size_t>(g) * feet], feet, 0);
    std::fill_n(&summary.target_offset_rad[static_cast<size_t>(g) * nu], nu, 0.0);
  }
  if (stopped && !fell) t.failure = "stopped";
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  t.steps_per_second = summary.seconds > 0 ? static_cast<double>(frames_simulated) * trackers[0]->substeps() / summary.seconds : 0;
  return summary;
}

}  // namespace puppetry::sim
