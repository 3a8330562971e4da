#include "sim/search.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <random>
#include <thread>

namespace puppetry::sim {

namespace {

// One window's frames of a rollout, linked back to the windows before it.
struct Segment {
  std::shared_ptr<const Segment> before;
  int first = 0;                          // the frame these entries start at
  std::vector<FrameCheck> checks;
  std::vector<uint8_t> sole_contact;      // [i * feet + foot]
  std::vector<double> offset_rad;         // [i * nu + actuator]
};

struct Branch {
  RolloutPoint state;
  std::vector<double> offset_rad;         // the offset it ended its window with
  std::array<double, 6> shift{};          // and the body shift
  double cost = 0;
  bool plain = false;                     // the plain controller's own rollout, offsets all zero
  std::shared_ptr<const Segment> path;
};

struct Trial {
  int from = 0;                           // the branch it starts from
  bool plain = false;
  std::vector<double> target_rad;         // the offset it moves to by the window's end
  std::array<double, 6> target_shift{};
  Branch result;
  int failed_at = -1;                     // frame of a termination, -1 when none
};

// Impossible options are bad input, named.
void check_options(const TrackingOptions& tracking, const SearchOptions& o) {
  if (tracking.assist) throw Error("search_tracking: the assist must be off (the search looks for what the creature can do alone)");
  if (o.window_frames < 1 || o.beam < 1 || o.samples < 1) throw Error("search_tracking: window_frames, beam and samples must be at least 1");
  if (o.retries < 0 || o.threads < 0) throw Error("search_tracking: retries and threads must not be negative");
  if (!(o.offset_rad >= 0) || !(o.shift_m >= 0) || !(o.turn_rad >= 0)) throw Error("search_tracking: offset_rad, shift_m and turn_rad must be 0 or more");
  if (!(o.offset_decay >= 0 && o.offset_decay <= 1) || !(o.retry_spread >= 1)) {
    throw Error("search_tracking: offset_decay must be within [0, 1] and retry_spread at least 1");
  }
}

// The trials of one window, `samples` from each branch of `beam`, drawn up front from one
// generator so that the result does not depend on the threads.
std::vector<Trial> draw_trials(const std::vector<Branch>& beam, int samples, double spread, const SearchOptions& o, int nu,
                               std::mt19937_64& random) {
  std::normal_distribution<double> normal(0, 1);
  std::vector<Trial> trials;
  for (size_t b = 0; b < beam.size(); ++b) {
    for (int k = 0; k < samples; ++k) {
      Trial t;
      t.from = static_cast<int>(b);
      // The plain rollout carries on untouched, so the search never ends up worse than it.
      t.plain = beam[b].plain && k == 0;
      t.target_rad.resize(nu);
      for (int i = 0; i < nu; ++i) t.target_rad[i] = t.plain ? 0 : o.offset_decay * beam[b].offset_rad[i] + spread * o.offset_rad * normal(random);
      for (int i = 0; i < 6; ++i) {
        t.target_shift[i] = t.plain ? 0 : o.offset_decay * beam[b].shift[i] + spread * (i < 3 ? o.shift_m : o.turn_rad) * normal(random);
      }
      trials.push_back(std::move(t));
    }
  }
  return trials;
}

// Runs trial `t` from its branch over frames f0 → f1 on `tracker` and `d`; the servo offsets move
// linearly from the branch's to the trial's over the window. Returns the frames simulated.
int run_trial(Trial& t, const Branch& from, int f0, int f1, const std::vector<double>& shift_map, Tracker& tracker, mjData* d) {
  const int nu = tracker.model()->nu, feet = tracker.feet();
  tracker.resume(from.state, d);
  auto segment = std::make_shared<Segment>();
  segment->before = from.path;
  segment->first = f0 + 1;
  std::vector<double> offset(nu);
  double cost = 0;
  int simulated = 0;
  for (int f = f0; f < f1; ++f, ++simulated) {
    const double a = static_cast<double>(f - f0 + 1) / (f1 - f0);
    double shift[6];
    for (int i = 0; i < 6; ++i) shift[i] = (1 - a) * from.shift[i] + a * t.target_shift[i];
    const double* map = &shift_map[static_cast<size_t>(f + 1) * nu * 6];
    for (int i = 0; i < nu; ++i) {
      offset[i] = (1 - a) * from.offset_rad[i] + a * t.target_rad[i];
      for (int k = 0; k < 6; ++k) offset[i] += map[i * 6 + k] * shift[k];
    }
    tracker.advance(d, f, offset.data());
    segment->sole_contact.resize(segment->sole_contact.size() + feet, 0);
    const FrameCheck check = tracker.check(d, f + 1, segment->sole_contact.data() + segment->sole_contact.size() - feet);
    segment->checks.push_back(check);
    segment->offset_rad.insert(segment->offset_rad.end(), offset.begin(), offset.end());
    cost += off_motion_cost(tracker, d, f + 1, check);
    if (!check.failure.empty()) {
      t.failed_at = f + 1;
      ++simulated;
      break;
    }
  }
  t.result.state = tracker.save(d);
  t.result.offset_rad = t.target_rad;
  t.result.shift = t.target_shift;
  t.result.plain = t.plain;
  // Earlier windows count, fading: a branch is judged mostly on where it is now.
  t.result.cost = 0.5 * from.cost + cost;
  t.result.path = segment;
  return simulated;
}

// The `beam` cheapest standing trials, and the plain rollout whatever its cost while it stands.
std::vector<Branch> keep_best(std::vector<Trial*> alive, int beam) {
  std::stable_sort(alive.begin(), alive.end(), [](const Trial* a, const Trial* b) { return a->result.cost < b->result.cost; });
  std::vector<Branch> kept;
  for (size_t k = 0; k < alive.size() && static_cast<int>(k) < beam; ++k) kept.push_back(std::move(alive[k]->result));
  const bool plain_kept = std::any_of(kept.begin(), kept.end(), [](const Branch& b) { return b.plain; });
  for (Trial* t : alive) {
    if (t->result.plain && !plain_kept) kept.back() = std::move(t->result);
  }
  return kept;
}

// The rollout along `path` as a trace, and its offsets into `summary`.
void trace_path(const Segment* path, int frames, int feet, SearchSummary& summary) {
  const int nu = summary.nu;
  TrackingTrace& t = summary.trace;
  t.reset(frames, feet);
  summary.target_offset_rad.assign(static_cast<size_t>(frames) * nu, 0);
  t.survived_frames = 0;
  for (const Segment* s = path; s; s = s->before.get()) {
    for (size_t i = 0; i < s->checks.size(); ++i) {
      const int g = s->first + static_cast<int>(i);
      t.tracking_error_m[g] = s->checks[i].tracking_error_m;
      t.root_error_m[g] = s->checks[i].root_error_m;
      t.tilt_rad[g] = s->checks[i].tilt_rad;
      if (!s->checks[i].failure.empty()) t.failure = s->checks[i].failure;
      std::copy_n(&s->sole_contact[i * feet], feet, &t.sole_contact[static_cast<size_t>(g) * feet]);
      std::copy_n(&s->offset_rad[i * nu], nu, &summary.target_offset_rad[static_cast<size_t>(g) * nu]);
      t.survived_frames = std::max(t.survived_frames, g);
    }
  }
}

}  // namespace

SearchSummary search_tracking(const Creature& c, const motion::Motion& motion, const TrackingOptions& tracking,
                              const std::vector<double>* feed_forward, const motion::ContactLabels* contacts,
                              const SearchOptions& o, const SearchProgress& progress) {
  check_options(tracking, o);
  const auto start_time = std::chrono::steady_clock::now();
  const int threads = std::max(1, o.threads > 0 ? o.threads : static_cast<int>(std::thread::hardware_concurrency()));
  // One tracker and one mjData per worker: a tracker schedules gains on its own model.
  std::vector<std::unique_ptr<Tracker>> trackers;
  std::vector<DataPtr> datas;
  for (int k = 0; k < threads; ++k) {
    trackers.push_back(std::make_unique<Tracker>(c, motion, tracking, feed_forward, contacts));
    datas.push_back(trackers.back()->start());
  }
  const mjModel* m = trackers[0]->model();
  const int frames = trackers[0]->frames(), nu = m->nu;
  SearchSummary summary;
  summary.nu = nu;
  std::vector<double> shift_map(static_cast<size_t>(frames) * nu * 6);
  for (int g = 0; g < frames; ++g) trackers[0]->body_shift_map(g, &shift_map[static_cast<size_t>(g) * nu * 6]);
  std::mt19937_64 random(o.seed);
  // The kept branches at the start of each committed window, and where those windows start.
  std::vector<std::vector<Branch>> beams = {{Branch{trackers[0]->save(datas[0].get()), std::vector<double>(nu, 0), {}, 0, true, nullptr}}};
  std::vector<int> window_start = {0};
  int samples = o.samples, retries_left = o.retries;
  double spread = 1;  // × the offsets' σ: wider after each retry, when small changes were not enough
  int frontier = 0;   // the furthest frame committed: trials, retries and spread reset once past it
  // The fallen trial that got furthest: what is kept when no branch gets through.
  std::shared_ptr<const Segment> farthest_path;
  int farthest_frame = 0;
  std::atomic<long> frames_simulated{0};
  bool stopped = false;
  while (window_start.back() + 1 < frames && !stopped) {
    const int f0 = window_start.back(), f1 = std::min(frames - 1, f0 + o.window_frames);
    const std::vector<Branch>& beam = beams.back();
    std::vector<Trial> trials = draw_trials(beam, samples, spread, o, nu, random);
    std::atomic<size_t> next{0};
    auto work = [&](int worker) {
      for (size_t n = next++; n < trials.size(); n = next++) {
        frames_simulated += run_trial(trials[n], beam[trials[n].from], f0, f1, shift_map, *trackers[worker], datas[worker].get());
      }
    };
    std::vector<std::thread> pool;
    for (int k = 1; k < threads; ++k) pool.emplace_back(work, k);
    work(0);
    for (std::thread& th : pool) th.join();
    summary.trials += static_cast<long>(trials.size());
    std::vector<Trial*> alive;
    for (Trial& t : trials) {
      if (t.failed_at < 0) alive.push_back(&t);
      else if (t.failed_at > farthest_frame) farthest_frame = t.failed_at, farthest_path = t.result.path;
    }
    if (alive.empty()) {
      if (retries_left-- == 0) break;
      // Every trial fell: go back a window more each time (the fall may have been decided
      // earlier), with more trials spread wider.
      ++summary.backtracks;
      samples = std::min(samples * 2, 8 * o.samples);
      spread *= o.retry_spread;
      for (int k = 0; k < o.retries - retries_left && beams.size() > 1; ++k) beams.pop_back(), window_start.pop_back();
      continue;
    }
    beams.push_back(keep_best(alive, o.beam));
    window_start.push_back(f1);
    if (f1 > frontier) frontier = f1, samples = o.samples, retries_left = o.retries, spread = 1;
    if (progress && !progress(f1, frames)) stopped = true;
  }
  // The kept rollout: the best branch of the last window, or the trial that got furthest.
  const bool finished = window_start.back() + 1 >= frames;
  trace_path((!finished && farthest_frame > window_start.back() ? farthest_path : beams.back()[0].path).get(), frames,
             static_cast<int>(c.sole_geom.size()), summary);
  TrackingTrace& t = summary.trace;
  t.weight_n = trackers[0]->weight_n();
  if (finished) t.survived_frames = frames;
  if (!finished && t.failure.empty()) t.failure = stopped ? "stopped" : "every trial fell";
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  t.steps_per_second = summary.seconds > 0 ? static_cast<double>(frames_simulated) * trackers[0]->substeps() / summary.seconds : 0;
  return summary;
}

}  // namespace puppetry::sim
