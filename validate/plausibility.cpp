#include "validate/plausibility.h"

#include <algorithm>
#include <cmath>

#include "validate/body_metrics.h"
#include "metrics/gait_timing.h"
#include "models/gait.h"
#include "validate/grading.h"
#include "motion/fk.h"
#include "motion/stats.h"
#include "sim/dynamics.h"
#include "sim/replay.h"
#include "sim/tracking.h"

namespace puppetry::validate {

const char* verdict_name(Verdict v) { return v == Verdict::Pass ? "pass" : v == Verdict::Warn ? "warn" : "fail"; }

const Metric* ClipAnalysis::find(const std::string& id) const {
  for (const Metric& m : metrics) {
    if (m.id == id) return &m;
  }
  return nullptr;
}

namespace {

constexpr double kG = 9.81;
constexpr double kSlowestCadenceFroude = 0.02;  // a stroll at a third of walking speed

FallContext fall_context(const sim::TrackingTrace& alone, const motion::ContactLabels& labels,
                         const sim::InverseDynamicsTrace& id, double dt) {
  FallContext c;
  if (alone.failure.empty()) return c;
  c.end = std::clamp(alone.survived_frames, 0, std::max(0, alone.frames - 1));
  c.begin = std::max(0, c.end - static_cast<int>(std::lround(0.5 / dt)));
  c.fewest_feet_down = static_cast<int>(labels.feet.size());
  for (int f = c.begin; f <= c.end; ++f) {
    c.fewest_feet_down = std::min(c.fewest_feet_down, labels.feet_down(f));
    c.most_residual_force = std::max(c.most_residual_force, id.residual_force_n[f] / id.weight_n);
    if (std::isfinite(id.zmp_outside_m[f])) c.most_zmp_outside_m = std::max(c.most_zmp_outside_m, id.zmp_outside_m[f]);
  }
  return c;
}

// The corrected rollout where plain tracking (`plain`) fell. It may stand on every sole near the
// floor, and its feed-forward is the inverse dynamics with those soles (what the viewer replays).
struct SearchedRollout : SearchOutcome {
  sim::TrackingTrace trace;
};
SearchedRollout corrected_rollout(const sim::Creature& model, const motion::Motion& m, const motion::ContactLabels& labels,
                                  const sim::ReplayTrace& replay, const AnalysisOptions& o, const sim::TrackingTrace& plain) {
  const motion::ContactLabels support = sim::support_labels(labels, replay, o.support_height_m);
  const sim::InverseDynamicsTrace id = sim::inverse_dynamics(model, m, support);
  SearchedRollout r;
  if (o.search) {
    sim::SearchSummary s = sim::search_tracking(model, m, {}, &id.hinge_torque_nm, &support, o.search_options, o.search_progress);
    r.controller = "window search";
    r.trace = std::move(s.trace), r.trials = s.trials, r.backtracks = s.backtracks, r.seconds = s.seconds;
    r.nu = s.nu, r.target_offset_rad = std::move(s.target_offset_rad);
  } else {
    sim::PredictiveSummary s = sim::predictive_tracking(model, m, {}, &id.hinge_torque_nm, &support, o.predictive_options, o.search_progress);
    r.controller = "predictive sampling";
    r.trace = std::move(s.trace), r.trials = s.rollouts, r.backtracks = s.backtracks, r.seconds = s.seconds;
    r.nu = s.nu, r.target_offset_rad = std::move(s.target_offset_rad);
  }
  r.plain_frames = plain.survived_frames;
  r.frames = r.trace.survived_frames;
  r.failure = r.trace.failure;
  r.steps_per_second = r.trace.steps_per_second;
  const int reached = std::max(1, r.trace.survived_frames);
  const std::vector<double> error(r.trace.tracking_error_m.begin(), r.trace.tracking_error_m.begin() + reached);
  const std::vector<double> root(r.trace.root_error_m.begin(), r.trace.root_error_m.begin() + reached);
  r.median_tracking_error_m = motion::percentile(error, 0.5);
  r.p95_root_error_m = motion::percentile(root, 0.95);
  return r;
}

// What every group of metrics reads: the model, the labels, the replay, the inverse dynamics.
struct Evidence {
  const motion::Motion& m;
  const models::BodySpec& spec;
  const sim::Creature& model;
  const motion::ContactLabels& labels;
  const sim::ReplayTrace& replay;
  const sim::InverseDynamicsTrace& id;
  const motion::Poses& poses;
  double leg_m, dt;
  int half_window;  // frames either side of a metric's worst frame in its window
};

// Kinematic: penetration, float, slip, skate, jitter, joint limits.
void kinematic_metrics(const Evidence& e, ClipAnalysis& a) {
  // Penetration: soles (their real shapes, from the replay) and the skeleton's own points; the
  // trunk's capsules are too rough a shape to judge by.
  std::vector<double> depth(a.frames, 0);
  for (int f = 0; f < a.frames; ++f) {
    for (int k = 0; k < a.feet; ++k) depth[f] = std::max(depth[f], -e.replay.sole_height_m[static_cast<size_t>(f) * a.feet + k]);
    for (int p = 0; p < e.poses.points(); ++p) depth[f] = std::max(depth[f], -e.poses.position(f, p).y());
  }
  Metric pen = grade("penetration", motion::percentile(depth, 0.95));
  mark_worst(pen, depth, e.half_window);
  a.metrics.push_back(pen);
  a.metrics.push_back(float_metric(e.m, e.poses, e.spec, e.replay, e.half_window));
  // Slip from each foot's stillest point among those near the floor: a sliding foot is
  // not labelled in contact (it is too fast), and a rolling foot turns about its heel, then its
  // toe, while the rest of it sweeps (a game rig's toe tip, far ahead of the toe, dips below the
  // floor at toe-off and moves fast there).
  const double speed_scale = std::sqrt(kG * e.leg_m);
  // The floor band scales down for small creatures: 2 cm is a fifth of a 10 cm leg, its whole step.
  const double near_floor_m = std::min(0.02, 0.1 * e.leg_m);
  std::vector<double> slip_speed, slip_per_frame(a.frames, 0);
  for (int k = 0; k < a.feet; ++k) {
    const std::vector<int> points = e.m.skeleton.subtree_points(e.spec.feet[k]);
    for (int f = 1; f + 1 < a.frames; ++f) {
      double v = -1;
      for (int p : points) {
        if (e.poses.position(f, p).y() > near_floor_m || e.poses.position(f - 1, p).y() > near_floor_m) continue;
        const motion::Vec3 step = e.poses.position(f, p) - e.poses.position(f - 1, p);
        const double speed = std::hypot(step.x(), step.z()) / e.dt;
        v = v < 0 ? speed : std::min(v, speed);
      }
      if (v < 0) continue;
      slip_speed.push_back(v);
      slip_per_frame[f] = std::max(slip_per_frame[f], v);
    }
  }
  Metric slip = grade("foot_slip", slip_speed.empty() ? 0 : motion::percentile(slip_speed, 0.5), "", e.leg_m);
  mark_worst(slip, slip_per_frame, e.half_window);
  a.metrics.push_back(slip);
  double skating = 0;
  for (double v : slip_speed) skating += v > 0.1 * speed_scale;
  a.metrics.push_back(grade("skate_ratio", slip_speed.empty() ? 0 : skating / slip_speed.size()));
  // Jitter: joint jerk, in units of g·√(g/leg), the median over frames of the mean over points: noise
  // jerks every frame, a foot striking the floor only a few (a clean run's 95th percentile is 60,
  // its median 8). Differences over about 1/60 s whatever the frame rate, so 120 fps capture noise is
  // not jerk. 1 mm of white noise on every point of a 1 m leg reads about 50.
  const int k = std::max(1, static_cast<int>(std::lround(1.0 / 60 / e.dt)));
  const double h = k * e.dt;
  std::vector<double> jerk(a.frames, 0);
  for (int f = 2 * k; f + k < a.frames; ++f) {
    double sum = 0;
    for (int p = 0; p < e.poses.points(); ++p) {
      const motion::Vec3 j3 = e.poses.position(f + k, p) - 3 * e.poses.position(f, p) + 3 * e.poses.position(f - k, p) -
                              e.poses.position(f - 2 * k, p);
      sum += j3.norm() / (h * h * h);
    }
    jerk[f] = sum / e.poses.points() / (kG * std::sqrt(kG / e.leg_m));
  }
  Metric jit = grade("jitter", motion::percentile(jerk, 0.5));
  mark_worst(jit, jerk, e.half_window);
  a.metrics.push_back(jit);
  a.metrics.push_back(joint_limits_metric(e.replay, e.m.skeleton, e.half_window));
}

// Dynamic: what the contacts cannot explain, and what they and the joints must do.
void dynamic_metrics(const Evidence& e, ClipAnalysis& a) {
  std::vector<double> force(a.frames), moment(a.frames), torque(a.frames);
  for (int f = 0; f < a.frames; ++f) {
    force[f] = e.id.residual_force_n[f] / e.id.weight_n;
    moment[f] = e.id.residual_moment_nm[f] / (e.id.weight_n * e.leg_m);
    torque[f] = e.id.joint_torque_nm[f] / (e.id.weight_n * e.leg_m);
  }
  a.residual_force = force;
  Metric rf = grade("residual_force", motion::percentile(force, 0.9));
  mark_worst(rf, force, e.half_window);
  a.metrics.push_back(rf);
  Metric rm = grade("residual_moment", motion::percentile(moment, 0.9));
  mark_worst(rm, moment, e.half_window);
  a.metrics.push_back(rm);
  a.metrics.push_back(grade("friction_demand", motion::percentile(e.id.friction_demand, 0.95)));
  a.metrics.push_back(grade("torque_demand", motion::percentile(torque, 0.95)));
  a.metrics.push_back(cop_support_metric(e.id, e.replay, e.leg_m, e.half_window));
  a.metrics.push_back(flight_metric(e.m, e.poses, e.spec, e.replay, e.id, e.leg_m, e.half_window));
}

// Simulation: with the root assist (how much help) and without (does it stay up).
void simulation_metrics(const Evidence& e, const AnalysisOptions& o, ClipAnalysis& a) {
  const RolloutReference ref = rollout_reference(e.model, e.m, e.labels, e.id);
  const motion::Motion& tracked = ref.shift.motion;
  a.support_shift_m = ref.shift.largest_shift_m;
  a.support_shift_frames = ref.shift.shifted_frames;
  sim::TrackingOptions assisted;
  assisted.assist = true;
  const sim::TrackingTrace helped = sim::track(e.model, tracked, assisted, &ref.id.hinge_torque_nm, &e.labels);
  sim::TrackingTrace alone = sim::track(e.model, tracked, {}, &ref.id.hinge_torque_nm, &e.labels);
  if ((o.search || o.predictive) && !alone.failure.empty()) {
    // The support labels read the soles of what is tracked: replayed again only where it moved.
    std::optional<sim::ReplayTrace> moved;
    if (ref.shift.shifted_frames) moved = sim::kinematic_replay(e.model, tracked);
    SearchedRollout searched = corrected_rollout(e.model, tracked, e.labels, moved ? *moved : e.replay, o, alone);
    // Kept where it gets further: it stands on other soles, so it can do worse than plain tracking.
    if (searched.frames > alone.survived_frames) {
      alone = std::move(searched.trace);
      a.search = static_cast<const SearchOutcome&>(searched);
    }
  }
  a.tracking_error_m = helped.tracking_error_m;
  a.alone_tracking_error_m = alone.tracking_error_m;
  a.alone_root_error_m = alone.root_error_m;
  a.survived_frames = {helped.survived_frames, alone.survived_frames};
  a.failure = alone.failure;
  a.fall = fall_context(alone, e.labels, e.id, e.dt);
  // Survival warns but never fails: the controller does not yet keep trots, runs or real mocap up.
  a.metrics.push_back(grade("survival", static_cast<double>(alone.survived_frames) / std::max(1, alone.frames),
                            a.search ? "with corrections to its servo targets (" + a.search->controller + ")" : ""));
  a.metrics.back().verdict = alone.survived_frames >= alone.frames - 1 ? Verdict::Pass : Verdict::Warn;
  a.metrics.back().worst_begin = a.fall.begin, a.metrics.back().worst_end = a.fall.end;
  // Tracking error and assist effort warn only, for the same reason: the assisted controller's
  // own shortcomings are part of them.
  a.metrics.push_back(grade("tracking_error", motion::percentile(helped.tracking_error_m, 0.5), "", e.leg_m));
  // The median: where the motion pushes a part into the floor (a sitting rump), the harness fights
  // the contact and a mean would be that fight's.
  std::vector<double> assist(a.frames);
  for (int f = 0; f < a.frames; ++f) assist[f] = helped.assist_force_n[f] / helped.weight_n;
  Metric effort = grade("assist_effort", motion::percentile(assist, 0.5));
  mark_worst(effort, assist, e.half_window);
  a.metrics.push_back(effort);
  // Do the simulated soles push on the floor when the labels say they are down? Warns only, like
  // the tracking error: the assisted controller's own misses are part of it.
  a.rollout_contact = helped.sole_contact;
  int both = 0, labelled = 0, simulated = 0;
  for (int f = 1; f < helped.survived_frames; ++f) {
    for (int k = 0; k < a.feet; ++k) {
      const bool l = e.labels.in_contact(k, f), r = helped.sole_contact[static_cast<size_t>(f) * a.feet + k];
      both += l && r, labelled += l, simulated += r;
    }
  }
  a.metrics.push_back(grade("contact_f1", labelled + simulated ? 2.0 * both / (labelled + simulated) : 1.0));
}

// Gait: informational for one clip; compared when a source is given.
void gait_metrics(const Evidence& e, const motion::Roles& roles, const AnalysisOptions& o, ClipAnalysis& a) {
  const metrics::GaitTiming timing = metrics::gait_timing(e.labels, e.dt);
  double hz = 0, duty = 0;
  int stepping = 0;
  for (const metrics::LimbTiming& limb : timing.limbs) {
    if (limb.stride_hz > 0) hz += limb.stride_hz, ++stepping;
    duty += limb.duty_factor / std::max<size_t>(1, timing.limbs.size());
  }
  const double speed = metrics::path_speed_m_s(e.m);  // along the path travelled, not the net displacement
  a.metrics.push_back(grade("stride_frequency", stepping ? hz / stepping : 0));
  a.metrics.push_back(grade("duty_factor", duty));
  const double froude_leg = o.froude_leg_m > 0 ? o.froude_leg_m : e.leg_m;
  const double froude = speed * speed / (kG * froude_leg);
  a.metrics.push_back(grade("froude", froude));
  // Below a slow walk the prediction means little (stepping in place, turning on the spot).
  a.metrics.push_back(stepping && froude >= kSlowestCadenceFroude
                          ? grade("cadence", hz / stepping / models::similar_stride_hz(speed, froude_leg))
                          : not_applicable("cadence", stepping ? "too slow to predict" : "no stepping feet"));
  a.foot_places = metrics::foot_places(e.m, roles, e.labels.feet);
  a.phase = metrics::analyse_phase(a.contact, a.feet, e.dt, a.foot_places);
  a.metrics.push_back(!a.phase.valid || a.phase.nearest_gait.empty() ? not_applicable("relative_phase")
                                                                      : grade("relative_phase", a.phase.distance_cycles, a.phase.nearest_gait));
}

}  // namespace

RolloutReference rollout_reference(const sim::Creature& model, const motion::Motion& m, const motion::ContactLabels& labels,
                                   const sim::InverseDynamicsTrace& id) {
  RolloutReference r{sim::shift_over_support(m, labels, id, id.leg_length_m), {}};
  r.id = r.shift.shifted_frames ? sim::inverse_dynamics(model, r.shift.motion, labels) : id;
  return r;
}

ClipAnalysis analyse_clip(const motion::Motion& m, const models::BodySpec& spec, const motion::Roles& roles,
                          const AnalysisOptions& o) {
  models::MjcfOptions mo;
  mo.self_collision = false;
  const sim::Creature model = sim::Creature::build(spec, mo);
  sim::check_model_matches_motion(model, m, 0);
  const motion::ContactLabels labels = motion::label_contacts(m, roles);
  const sim::ReplayTrace replay = sim::kinematic_replay(model, m);
  const sim::InverseDynamicsTrace id = sim::inverse_dynamics(model, m, labels);
  const motion::Poses poses = motion::forward_kinematics(m);
  const Evidence e{m, spec, model, labels, replay, id, poses, id.leg_length_m, m.frame_time_s,
                   std::max(1, static_cast<int>(std::lround(0.25 / m.frame_time_s)))};
  ClipAnalysis a;
  a.frames = m.frame_count();
  a.feet = replay.feet;
  a.frame_time_s = m.frame_time_s;
  for (int foot : labels.feet) a.foot_names.push_back(m.skeleton.joints[foot].name);
  a.sole_height_m = replay.sole_height_m;
  // Labels are [foot * frames + frame]; the report wants [frame * feet + foot] like the replay.
  a.contact.assign(static_cast<size_t>(a.frames) * a.feet, 0);
  for (int k = 0; k < a.feet; ++k) {
    for (int f = 0; f < a.frames; ++f) a.contact[static_cast<size_t>(f) * a.feet + k] = labels.in_contact(k, f);
  }
  a.sim_contact = replay.sole_touch;
  kinematic_metrics(e, a);
  dynamic_metrics(e, a);
  if (o.simulate) simulation_metrics(e, o, a);
  gait_metrics(e, roles, o, a);
  for (const Metric& metric : a.metrics) a.verdict = std::max(a.verdict, metric.verdict);
  return a;
}

void compare_with_source(ClipAnalysis& target, const ClipAnalysis& source, double target_leg_m, double source_leg_m) {
  for (Metric& m : target.metrics) {
    if (const Metric* s = source.find(m.id)) m.source_value = s->value;
  }
  const Metric *ft = target.find("stride_frequency"), *fs = source.find("stride_frequency");
  if (ft && fs && fs->value > 0 && ft->value > 0) {
    const double predicted = std::sqrt(source_leg_m / target_leg_m);  // Froude similarity
    target.metrics.push_back(grade("stride_frequency_ratio", ft->value / fs->value / predicted));
  }
  const Metric *vt = target.find("froude"), *vs = source.find("froude");
  // Both standing or shuffling (Froude under 0.01, a human at 0.3 m/s): a ratio of two near-zero speeds says nothing.
  if (vt && vs && (vs->value >= 0.01 || vt->value >= 0.01))
    target.metrics.push_back(grade("speed_ratio", vt->value / std::max(vs->value, 1e-4)));
  // Contact patterns of matching feet, each clip on its own stride cycles.
  auto stride_hz = [](const ClipAnalysis& c) {
    if (c.phase.valid) return c.phase.frequency_hz;
    const Metric* m = c.find("stride_frequency");
    return m ? m->value : 0.0;
  };
  const std::optional<double> correlation =
      metrics::contact_correlation(target.contact, target.foot_places, target.frame_time_s, stride_hz(target), source.contact,
                          source.foot_places, source.frame_time_s, stride_hz(source));
  target.metrics.push_back(correlation ? grade("contact_correlation", *correlation) : not_applicable("contact_correlation"));
  target.source_phase = source.phase;
  target.source_foot_names = source.foot_names;
  for (const Metric& metric : target.metrics) target.verdict = std::max(target.verdict, metric.verdict);
}

}  // namespace puppetry::validate
