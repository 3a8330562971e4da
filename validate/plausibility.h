// Plausibility of a motion for its creature: kinematic, dynamic and simulation metrics with
// units and verdicts, computed the same way for a source motion when there is one.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "metrics/phase.h"
#include "models/mjcf.h"
#include "motion/contacts.h"
#include "motion/motion.h"
#include "motion/roles.h"
#include "sim/dynamics.h"
#include "sim/model.h"
#include "sim/predictive.h"
#include "sim/search.h"
#include "sim/support_shift.h"

namespace puppetry::validate {

enum class Verdict { Pass, Warn, Fail };
const char* verdict_name(Verdict v);  // "pass", "warn", "fail"

struct Metric {
  std::string id, unit, description;
  double value = 0;
  double warn = 0, fail = 0;             // thresholds (value above warn warns, above fail fails); 0: none
  bool below = false;                    // the thresholds are lower bounds: a value under them warns or fails
  bool applicable = true;                // false: nothing to measure (no flight, no limits, no stepping); value meaningless
  Verdict verdict = Verdict::Pass;
  std::optional<double> source_value;
  int worst_begin = -1, worst_end = -1;  // frames of the worst window (for failing and warning metrics)
};

// What the clip asks for in the half second before the unassisted rollout fell: the numbers that
// say whether the fall is the motion's (few feet down, outside help needed) or the controller's.
struct FallContext {
  int begin = -1, end = -1;            // frames of that half second, end = the fall; -1: no fall
  bool fell() const { return end >= 0; }
  int fewest_feet_down = 0;            // fewest labelled feet on the floor in it
  double most_residual_force = 0;      // × m·g: largest root force the contacts cannot give there
  double most_zmp_outside_m = 0;       // farthest the clip's zero-moment point lies off its support there
};

// The corrected rollout (predictive sampling, sim/predictive.h, or the window search,
// sim/search.h), run when plain tracking fell.
struct SearchOutcome {
  std::string controller;              // "predictive sampling" or "window search"
  int plain_frames = 0;                // how far plain tracking got
  int frames = 0;                      // how far the search got
  std::string failure;                 // why it ended early ("" when it did not)
  long trials = 0;                     // rollouts (predictive) or trial windows (search) simulated
  int backtracks = 0;
  double seconds = 0;                  // wall clock (not in the report: it would not be deterministic)
  double steps_per_second = 0;         // physics steps, all threads
  double median_tracking_error_m = 0;  // of its rollout, up to where it ended
  double p95_root_error_m = 0;
  int nu = 0;                          // actuators
  std::vector<double> target_offset_rad;  // [frame * nu + actuator]: what it ran with (sim::SearchSummary), to replay it
};

struct ClipAnalysis {
  std::vector<Metric> metrics;
  Verdict verdict = Verdict::Pass;
  // Traces for the report's plots.
  int frames = 0, feet = 0;
  double frame_time_s = 0;
  std::vector<std::string> foot_names;
  std::vector<double> sole_height_m;       // [frame * feet + foot]
  std::vector<uint8_t> contact;            // [frame * feet + foot], the motion core's labels
  std::vector<uint8_t> sim_contact;        // [frame * feet + foot], soles touching in the kinematic replay
  std::vector<uint8_t> rollout_contact;    // [frame * feet + foot], soles pushing on the floor, assisted rollout
  std::vector<metrics::FootPlace> foot_places;      // per foot
  metrics::GaitPhase phase;                         // from the contact labels
  std::optional<metrics::GaitPhase> source_phase;   // the source's, when compared with one
  std::vector<std::string> source_foot_names;
  std::vector<double> residual_force;      // per frame, × m·g
  std::vector<double> tracking_error_m;    // per frame, assisted rollout
  std::vector<double> alone_tracking_error_m, alone_root_error_m;  // per frame, unassisted rollout, 0 after a fall
  std::vector<int> survived_frames;        // {assisted, unassisted}: unassisted is the search's when it ran
  std::string failure;                     // why the unassisted rollout ended
  FallContext fall;
  std::optional<SearchOutcome> search;
  double support_shift_m = 0;              // how far the rollouts' reference was moved over its feet (RolloutReference)
  int support_shift_frames = 0;
  const Metric* find(const std::string& id) const;
};

struct AnalysisOptions {
  bool simulate = true;  // forward tracking rollouts (the slowest part)
  // Where plain tracking falls, the unassisted rollout gets corrections to its servo targets:
  // planned by predictive sampling (sim/predictive.h; the default), or with `search` by the
  // window search (sim/search.h; minutes for a long clip). Survival is then theirs.
  bool predictive = true;
  sim::PredictiveOptions predictive_options;
  bool search = false;
  sim::SearchOptions search_options;
  sim::SearchProgress search_progress;  // of either
  double support_height_m = 0.03;  // the search may stand on soles this close to the floor (sim::support_labels)
  // The Froude scale of the froude metric (a creature's hip height, as gaits and retargets use);
  // 0: the mean limb length of the feet.
  double froude_leg_m = 0;
};

// What the simulated rollouts track: the clip moved over its feet where it stands on three or more
// and its zero-moment point lies off them (sim/support_shift.h), and that motion's inverse dynamics
// (with the clip's labels) as their feed-forward. The metrics of the clip itself are the clip's.
// The viewer replays the same rollouts from the same reference.
struct RolloutReference {
  sim::SupportShift shift;       // shift.motion is what is tracked
  sim::InverseDynamicsTrace id;  // of shift.motion (a copy of the clip's when nothing moved)
};
RolloutReference rollout_reference(const sim::Creature& model, const motion::Motion& motion, const motion::ContactLabels& labels,
                                   const sim::InverseDynamicsTrace& id);

// `motion` canonical (normalise()), `spec` its body (models::body_spec), `roles` its roles with one
// foot per foot of the spec, in order.
ClipAnalysis analyse_clip(const motion::Motion& motion, const models::BodySpec& spec, const motion::Roles& roles,
                          const AnalysisOptions& options = {});

// Adds the source's values and the source-versus-target metrics (stride frequency against the
// Froude prediction, speed ratio, contact correlation) to `target`.
void compare_with_source(ClipAnalysis& target, const ClipAnalysis& source, double target_leg_m, double source_leg_m);

}  // namespace puppetry::validate
