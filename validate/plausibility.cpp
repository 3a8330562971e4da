#include "validate/plausibility.h"

#include <algorithm>
#include <cmath>

#include "validate/body_metrics.h"
#include "metrics/gait_timing.h"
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

FallContext fall_context(const sim::TrackingTrace& alone, const motion::ContactLabels& labels,
                         const sim::InverseDynamicsTrace& id, double dt) {
  FallContext c;
  if (alone.failure.empty()) return c;
  c.end = std::clamp(alone.survived_frames, 0, std::max(0, alone.frames - 1));
  c.begin = std::max(0, c.end - static_cast<int>(std::lround(0.5 / dt)));
  c.fewest_feet_down = static_cast<int>(labels.feet.size());
  for (int f = c.begin; f <= c.end; ++f) {
    int down = 0;
    for (size_t k = 0; k < labels.feet.size(); ++k) down += labels.in_contact(static_cast<int>(k), f);
    c.fewest_feet_down = std::min(c.fewest_feet_down, down);
    c.most_residual_force = std::max(c.most_residual_force, id.residual_force_n[f] / id.weight_n);
    if (std::isfinite(id.zmp_outside_m[f])) c.most_zmp_outside_m = std::max(c.most_zmp_outside_m, id.zmp_outside_m[f]);
  }
  return c;
}

// The search's rollout where plain tracking (`plain`) fell. It may stand on every sole near the
// floor, and its feed-forward is the inverse dynamics with those soles.
struct SearchedRollout : SearchOutcome {
  sim::TrackingTrace trace;
};
SearchedRollout search_rollout(const sim::Creature& model, const motion::Motion& m, const motion::ContactLabels& labels,
                               const sim::ReplayTrace& replay, const AnalysisOptions& o, const sim::TrackingTrace& plain) {
  const motion::ContactLabels support = sim::support_labels(labels, replay, o.support_height_m);
  const sim::InverseDynamicsTrace id = sim::inverse_dynamics(model, m, support);
  sim::SearchSummary s = sim::search_tracking(model, m, {}, &id.hinge_torque_nm, &support, o.search_options, o.search_progress);
  SearchedRollout r;
  r.plain_frames = plain.survived_frames;
  r.frames = s.trace.survived_frames;
  r.failure = s.trace.failure;
  r.trials = s.trials;
  r.backtracks = s.backtracks;
  r.seconds = s.seconds;
  r.steps_per_second = s.trace.steps_per_second;
  const int reached = std::max(1, s.trace.survived_frames);
  const std::vector<double> error(s.trace.tracking_error_m.begin(), s.trace.tracking_error_m.begin() + reached);
  const std::vector<double> root(s.trace.root_error_m.begin(), s.trace.root_error_m.begin() + reached);
  r.median_tracking_error_m = motion::percentile(error, 0.5);
  r.p95_root_error_m = motion::percentile(root, 0.95);
  r.trace = std::move(s.trace);
  return r;
}

}  // namespace

ClipAnalysis analyse_clip(const motion::Motion& m, const models::BodySpec& spec, const motion::Roles& roles,
                          const AnalysisOptions& o) {
  models::MjcfOptions mo;
  mo.self_collision = false;
  const sim::Creature model = sim::Creature::build(spec, mo);
  sim::check_model_matches_motion(model, m, 0);
  const motion::ContactLabels labels = motion::label_contacts(m, roles);
  const sim::ReplayTrace replay = sim::kinematic_replay(model, m);
  const sim::InverseDynamicsTrace id = sim::inverse_dynamics(model, m, labels);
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
  const double leg = id.leg_length_m, speed_scale = std::sqrt(kG * leg), dt = m.frame_time_s;
  const int half_window = std::max(1, static_cast<int>(std::lround(0.25 / dt)));

  // Kinematic: penetration, float, slip, skate, jitter. Thresholds: warn where clean procedural
  // gaits stay below, fail above the worst of the real mocap in ../shared/data (MANN dog, CMU
  // human), as measured when they were set; the table is in README.md.
  // Penetration: soles (their real shapes, from the replay) and the skeleton's own points; the
  // trunk's capsules are too rough a shape to judge by.
  const motion::Poses poses = motion::forward_kinematics(m);
  std::vector<double> depth(a.frames, 0);
  for (int f = 0; f < a.frames; ++f) {
    for (int k = 0; k < a.feet; ++k) depth[f] = std::max(depth[f], -replay.sole_height_m[static_cast<size_t>(f) * a.feet + k]);
    for (int p = 0; p < poses.points(); ++p) depth[f] = std::max(depth[f], -poses.position(f, p).y());
  }
  Metric pen = graded("penetration", "m", "95th percentile over frames of the deepest sole or joint below the floor",
                      motion::percentile(depth, 0.95), 0.03, 0.2);
  mark_worst(pen, depth, half_window);
  // Slip from each foot's stillest point among those within 2 cm of the floor: a sliding foot is
  // not labelled in contact (it is too fast), and a rolling foot turns about its heel, then its
  // toe, while the rest of it sweeps (a game rig's toe tip, far ahead of the toe, dips below the
  // floor at toe-off and moves fast there).
  std::vector<double> slip_speed;
  std::vector<double> slip_per_frame(a.frames, 0);
  for (int k = 0; k < a.feet; ++k) {
    const std::vector<int> points = m.skeleton.subtree_points(spec.feet[k]);
    for (int f = 1; f + 1 < a.frames; ++f) {
      double v = -1;
      for (int p : points) {
        if (poses.position(f, p).y() > 0.02 || poses.position(f - 1, p).y() > 0.02) continue;
        const motion::Vec3 step = poses.position(f, p) - poses.position(f - 1, p);
        const double speed = std::hypot(step.x(), step.z()) / dt;
        v = v < 0 ? speed : std::min(v, speed);
      }
      if (v < 0) continue;
      slip_speed.push_back(v);
      slip_per_frame[f] = std::max(slip_per_frame[f], v);
    }
  }
  a.metrics.push_back(pen);
  a.metrics.push_back(float_metric(m, poses, spec, replay, half_window));
  Metric slip = graded("foot_slip", "m/s", "median horizontal speed of each foot's stillest point within 2 cm of the floor",
                       slip_speed.empty() ? 0 : motion::percentile(slip_speed, 0.5),
                       0.05 * speed_scale, 0.35 * speed_scale);
  mark_worst(slip, slip_per_frame, half_window);
  a.metrics.push_back(slip);
  double skating = 0;
  for (double v : slip_speed) skating += v > 0.1 * speed_scale;
  a.metrics.push_back(graded("skate_ratio", "", "fraction of those frames in which it slides faster than 0.1·√(g·leg)",
                             slip_speed.empty() ? 0 : skating / slip_speed.size(), 0.15, 0.85));
  // Jitter: joint jerk, in units of g·√(g/leg), 95th percentile over frames of the mean over points.
  // Differences over about 1/60 s whatever the frame rate, so 120 fps capture noise is not jerk.
  const int k = std::max(1, static_cast<int>(std::lround(1.0 / 60 / dt)));
  const double h = k * dt;
  std::vector<double> jerk(a.frames, 0);
  for (int f = 2 * k; f + k < a.frames; ++f) {
    double sum = 0;
    for (int p = 0; p < poses.points(); ++p) {
      const motion::Vec3 j3 = poses.position(f + k, p) - 3 * poses.position(f, p) + 3 * poses.position(f - k, p) -
                              poses.position(f - 2 * k, p);
      sum += j3.norm() / (h * h * h);
    }
    jerk[f] = sum / poses.points() / (kG * std::sqrt(kG / leg));
  }
  Metric jit = graded("jitter", "g·√(g/leg)", "95th percentile of the mean joint jerk", motion::percentile(jerk, 0.95), 40, 150);
  mark_worst(jit, jerk, half_window);
  a.metrics.push_back(jit);
  a.metrics.push_back(joint_limits_metric(replay, m.skeleton, half_window));

  // Dynamic: what the contacts cannot explain, and what they and the joints must do.
  std::vector<double> force(a.frames), moment(a.frames), torque(a.frames);
  for (int f = 0; f < a.frames; ++f) {
    force[f] = id.residual_force_n[f] / id.weight_n;
    moment[f] = id.residual_moment_nm[f] / (id.weight_n * leg);
    torque[f] = id.joint_torque_nm[f] / (id.weight_n * leg);
  }
  a.residual_force = force;
  Metric rf = graded("residual_force", "m·g", "90th percentile of the root force the contacts cannot provide",
                     motion::percentile(force, 0.9), 0.35, 1.5);
  mark_worst(rf, force, half_window);
  a.metrics.push_back(rf);
  Metric rm = graded("residual_moment", "m·g·leg", "90th percentile of the root moment the contacts cannot provide",
                     motion::percentile(moment, 0.9), 0.35, 1.0);
  mark_worst(rm, moment, half_window);
  a.metrics.push_back(rm);
  a.metrics.push_back(graded("friction_demand", "", "95th percentile of the tangential/normal force ratio the feet need (μ = 0.9)",
                             motion::percentile(id.friction_demand, 0.95), 0.7, 0));
  a.metrics.push_back(graded("torque_demand", "m·g·leg", "95th percentile of the largest joint torque",
                             motion::percentile(torque, 0.95), 1.0, 2.5));
  a.metrics.push_back(cop_support_metric(id, replay, leg, half_window));
  a.metrics.push_back(flight_metric(m, poses, spec, replay, id, leg, half_window));

  // Simulation: with the root assist (how much help) and without (does it stay up).
  if (o.simulate) {
    sim::TrackingOptions assisted;
    assisted.assist = true;
    const sim::TrackingTrace helped = sim::track(model, m, assisted, &id.hinge_torque_nm, &labels);
    sim::TrackingTrace alone = sim::track(model, m, {}, &id.hinge_torque_nm, &labels);
    if (o.search && !alone.failure.empty()) {
      SearchedRollout searched = search_rollout(model, m, labels, replay, o, alone);
      alone = std::move(searched.trace);
      a.search = static_cast<const SearchOutcome&>(searched);
    }
    a.tracking_error_m = helped.tracking_error_m;
    a.alone_tracking_error_m = alone.tracking_error_m;
    a.alone_root_error_m = alone.root_error_m;
    a.survived_frames = {helped.survived_frames, alone.survived_frames};
    a.failure = alone.failure;
    a.fall = fall_context(alone, labels, id, dt);
    std::vector<double> assist(a.frames);
    for (int f = 0; f < a.frames; ++f) assist[f] = helped.assist_force_n[f] / helped.weight_n;
    // Survival warns but never fails: the controller does not yet keep trots, runs or real mocap up.
    a.metrics.push_back(graded("survival", "", a.search ? "fraction of the clip the creature tracks without help before it falls, searching for corrections to its servo targets"
                                                        : "fraction of the clip the creature tracks without help before it falls",
                               static_cast<double>(alone.survived_frames) / std::max(1, alone.frames), 0, 0));
    a.metrics.back().verdict = alone.survived_frames >= alone.frames - 1 ? Verdict::Pass : Verdict::Warn;
    a.metrics.back().worst_begin = a.fall.begin, a.metrics.back().worst_end = a.fall.end;
    // Tracking error and assist effort warn only, for the same reason: the assisted controller's
    // own shortcomings are part of them.
    a.metrics.push_back(graded("tracking_error", "m", "median distance of the bodies from the motion, assisted",
                               motion::percentile(helped.tracking_error_m, 0.5), 0.1 * leg, 0));
    // The median: where the motion pushes a part into the floor (a sitting rump), the harness fights
    // the contact and a mean would be that fight's.
    Metric effort = graded("assist_effort", "m·g", "median force of the assist harness needed to follow the motion",
                           motion::percentile(assist, 0.5), 0.6, 0);
    mark_worst(effort, assist, half_window);
    a.metrics.push_back(effort);
    // Do the simulated soles push on the floor when the labels say they are down? Warns only, like
    // the tracking error: the assisted controller's own misses are part of it.
    a.rollout_contact = helped.sole_contact;
    int both = 0, labelled = 0, simulated = 0;
    for (int f = 1; f < helped.survived_frames; ++f) {
      for (int k = 0; k < a.feet; ++k) {
        const bool l = labels.in_contact(k, f), r = helped.sole_contact[static_cast<size_t>(f) * a.feet + k];
        both += l && r, labelled += l, simulated += r;
      }
    }
    a.metrics.push_back(graded_below("contact_f1", "", "F1 of the assisted rollout's sole contacts against the labels",
                                     labelled + simulated ? 2.0 * both / (labelled + simulated) : 1.0, 0.8, 0));
  }

  // Gait: informational for one clip; compared when a source is given.
  const metrics::GaitTiming timing = metrics::gait_timing(labels, dt);
  double hz = 0, duty = 0;
  int stepping = 0;
  for (const metrics::LimbTiming& limb : timing.limbs) {
    if (limb.stride_hz > 0) hz += limb.stride_hz, ++stepping;
    duty += limb.duty_factor / std::max<size_t>(1, timing.limbs.size());
  }
  const double speed = metrics::path_speed_m_s(m);  // along the path travelled, not the net displacement
  a.metrics.push_back(graded("stride_frequency", "Hz", "mean stride frequency of the stepping feet", stepping ? hz / stepping : 0, 0, 0));
  a.metrics.push_back(graded("duty_factor", "", "mean fraction of the time each foot is down", duty, 0, 0));
  const double froude_leg = o.froude_leg_m > 0 ? o.froude_leg_m : leg;
  a.metrics.push_back(graded("froude", "", "v²/(g·leg) from the root's mean speed along its path, leg the hip height",
                             speed * speed / (kG * froude_leg), 0, 0));
  a.foot_places = metrics::foot_places(m, roles, labels.feet);
  a.phase = metrics::analyse_phase(a.contact, a.feet, dt, a.foot_places);
  if (!a.phase.valid || a.phase.nearest_gait.empty()) {
    a.metrics.push_back(not_applicable("relative_phase", "cycles", "distance of the feet's relative phases to the nearest canonical gait"));
  } else {
    a.metrics.push_back(graded("relative_phase", "cycles", "RMS distance of the feet's relative phases to the nearest canonical gait (" +
                                                               a.phase.nearest_gait + ")",
                               a.phase.distance_cycles, 0.1, 0));
  }
  for (const Metric& metric : a.metrics) a.verdict = std::max(a.verdict, metric.verdict);
  return a;
}

void compare_with_source(ClipAnalysis& target, const ClipAnalysis& source, double target_leg_m, double source_leg_m) {
  for (Metric& m : target.metrics) {
    if (const Metric* s = source.find(m.id)) m.source_value = s->value;
  }
  auto band = [](const std::string& id, const std::string& description, double ratio) {
    Metric m = graded(id, "", description, ratio, 0, 0);
    const double off = std::abs(std::log(std::max(ratio, 1e-9)));
    m.verdict = off > std::log(2.0) ? Verdict::Fail : off > std::log(1.4) ? Verdict::Warn : Verdict::Pass;
    return m;
  };
  const Metric *ft = target.find("stride_frequency"), *fs = source.find("stride_frequency");
  if (ft && fs && fs->value > 0 && ft->value > 0) {
    const double predicted = std::sqrt(source_leg_m / target_leg_m);  // Froude similarity
    target.metrics.push_back(band("stride_frequency_ratio", "target/source stride frequency over the Froude prediction √(Ls/Lt)",
                                  ft->value / fs->value / predicted));
  }
  const Metric *vt = target.find("froude"), *vs = source.find("froude");
  // Both standing or shuffling (Froude under 0.01, a human at 0.3 m/s): a ratio of two near-zero speeds says nothing.
  if (vt && vs && (vs->value >= 0.01 || vt->value >= 0.01))
    target.metrics.push_back(band("speed_ratio", "target/source Froude number", vt->value / std::max(vs->value, 1e-4)));
  // Contact patterns of matching feet, each clip on its own stride cycles.
  auto stride_hz = [](const ClipAnalysis& c) {
    if (c.phase.valid) return c.phase.frequency_hz;
    const Metric* m = c.find("stride_frequency");
    return m ? m->value : 0.0;
  };
  const std::optional<double> correlation =
      metrics::contact_correlation(target.contact, target.foot_places, target.frame_time_s, stride_hz(target), source.contact,
                          source.foot_places, source.frame_time_s, stride_hz(source));
  const std::string what = "best mean correlation of matching feet's contacts (same side, same place from the back) "
                           "over a lag, on stride-normalised time";
  target.metrics.push_back(correlation ? graded_below("contact_correlation", "", what, *correlation, 0.6, 0.3)
                                       : not_applicable("contact_correlation", "", what));
  target.source_phase = source.phase;
  target.source_foot_names = source.foot_names;
  for (const Metric& metric : target.metrics) target.verdict = std::max(target.verdict, metric.verdict);
}

}  // namespace puppetry::validate
