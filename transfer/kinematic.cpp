// The kinematic method (retarget.h): chain rotations about the clip's mean pose, scaled root path,
// foot goals with locking, stepped feet for limbs the source lacks, whole-skeleton IK.
#include <algorithm>
#include <cmath>

#include "metrics/phase.h"
#include "motion/contacts.h"
#include "motion/edit.h"
#include "motion/error.h"
#include "motion/fk.h"
#include "motion/stats.h"
#include "transfer/analysis.h"
#include "transfer/chains.h"
#include "transfer/foot_lock.h"
#include "transfer/retarget.h"

namespace puppetry::transfer {

namespace {

constexpr double kG = 9.81;

// Touchdown phases per target foot (cycles) of the gait the source's Froude number calls for.
std::vector<double> target_touchdowns(const Body& tb, double froude, bool walking, std::string* name) {
  const std::vector<int> feet = tb.roles.feet();
  if (tb.creature) {
    const models::GaitSpec& g = gait_for(tb.creature->plan.kind, froude, walking);
    *name = g.name;
    if (g.touchdown.size() == feet.size()) return g.touchdown;
  }
  const std::vector<metrics::FootPlace> places =
      metrics::foot_places(motion::rest_motion(tb.skeleton, 1, 1.0 / 30), tb.roles, feet);
  const std::vector<metrics::GaitPattern> patterns = metrics::canonical_patterns(places);
  const std::string wanted = walking ? "walk" : "trot";
  for (const metrics::GaitPattern& p : patterns) {
    if (p.name.rfind(wanted, 0) == 0) return *name = p.name, p.touchdown_cycles;
  }
  if (!patterns.empty()) return *name = patterns[0].name, patterns[0].touchdown_cycles;
  *name = "";
  return std::vector<double>(feet.size(), 0.0);
}

double frac(double x) { return x - std::floor(x); }

// The source at the target's pace (time by the Froude factor, resampled), its contact labels
// (taken at its own pace, where its thresholds hold), poses and heading.
struct Paced {
  motion::Motion motion;
  motion::ContactLabels labels;
  motion::Poses poses;
  std::vector<motion::Quat> heading;
  int frames = 0;
  double dt = 0;
};

Paced pace_source(const motion::Motion& source, const Body& sb, const Correspondence& c, double time_scale, double fps) {
  Paced p;
  p.motion = source;
  p.motion.frame_time_s *= time_scale;
  p.motion = motion::resample(p.motion, fps);
  p.frames = p.motion.frame_count(), p.dt = p.motion.frame_time_s;
  // The source's feet (and any other joint a pair drives a target foot from) get contact labels.
  motion::Roles roles = sb.roles;
  for (const EffectorPair& pair : c.pairs) {
    if (!pair.foot || pair.source < 0) continue;
    bool found = false;
    for (motion::Effector& e : roles.effectors) {
      if (e.joint == pair.source) e.foot = true, found = true;
    }
    if (!found) roles.effectors.push_back({pair.source, motion::Role::Other, motion::Side::Center, true, "map"});
  }
  const motion::ContactLabels own_pace = motion::label_contacts(source, roles);
  p.labels = own_pace;
  p.labels.frames = p.frames;
  p.labels.contact.assign(own_pace.feet.size() * static_cast<size_t>(p.frames), 0);
  for (size_t k = 0; k < own_pace.feet.size(); ++k)
    for (int f = 0; f < p.frames; ++f) {
      const int at = std::min(own_pace.frames - 1, static_cast<int>(std::lround(f * p.dt / time_scale / source.frame_time_s)));
      p.labels.contact[k * p.frames + f] = own_pace.in_contact(static_cast<int>(k), at);
    }
  p.poses = motion::forward_kinematics(p.motion);
  for (double yaw : heading_yaw_rad(p.motion, sb.roles, p.poses)) p.heading.push_back(yaw_quat(yaw));
  return p;
}

// The target turned chain by chain and carried along the scaled root path.
motion::Motion turn_chains(const Paced& p, const Body& sb, const Body& tb, const std::vector<int>& driver,
                           const std::vector<motion::Quat>& turns, double length_scale) {
  const int F = p.frames, SJ = p.poses.joints, TJ = tb.skeleton.joint_count();
  motion::Motion out = motion::rest_motion(tb.skeleton, F, p.dt);
  const std::vector<motion::Vec3> rest = tb.skeleton.rest_positions();
  std::vector<double> root_heights(F);
  for (int f = 0; f < F; ++f) root_heights[f] = p.poses.position(f, 0).y();
  // The source's standing root height: high in the clip, so a stride's dips and a crouch come through;
  // above that by as much as its hips are below a standing leg's, if it never stands (a sit stays a sit).
  const double root_ref_m = motion::percentile(root_heights, 0.9) + never_standing_deficit_m(p.motion, sb.roles, p.poses);
  std::vector<motion::Quat> global(TJ);
  for (int f = 0; f < F; ++f) {
    for (int j = 0; j < TJ; ++j) {
      const int parent = tb.skeleton.joints[j].parent;
      if (driver[j] >= 0) global[j] = motion::mul(p.heading[f], turns[static_cast<size_t>(f) * SJ + driver[j]]);
      else global[j] = parent >= 0 ? global[parent] : p.heading[f];
      const motion::Quat local = parent >= 0 ? motion::mul(motion::conjugate(global[parent]), global[j]) : global[j];
      out.rotation(f, j) = tb.skeleton.joints[j].has_rotation() || j == 0 ? motion::normalize(local) : motion::quat_identity();
    }
    const motion::Vec3 r = p.motion.root_position(f);
    // No lower than a deep squat: a lying dog's hips are where a human's legs cannot fold to.
    out.translation(f, 0) = {length_scale * r.x(), std::max(0.5 * rest[0].y(), rest[0].y() + length_scale * (r.y() - root_ref_m)),
                             length_scale * r.z()};
  }
  return out;
}

// Per target foot, the source foot whose steps it takes and how many strides later (0 for a
// paired foot; a stepped foot the nearest paired one ahead of it in the target's gait pattern).
void foot_drivers(const Body& tb, const Correspondence& c, double froude, bool walking, std::vector<int>* driver,
                  std::vector<double>* delay, std::string* pattern) {
  const std::vector<int> feet = tb.roles.feet();
  const int K = static_cast<int>(feet.size());
  driver->assign(K, -1), delay->assign(K, 0.0);
  std::vector<bool> paired(K, false);
  for (int i = 0; i < K; ++i) {
    const EffectorPair* p = c.find_target(feet[i]);
    if (p && p->source >= 0) (*driver)[i] = p->source, paired[i] = true;
  }
  if (std::none_of(paired.begin(), paired.end(), [](bool b) { return b; }))
    throw motion::Error("retarget: no target foot has a source foot to follow (give --map)");
  if (std::all_of(paired.begin(), paired.end(), [](bool b) { return b; })) return;
  const std::vector<double> td = target_touchdowns(tb, froude, walking, pattern);
  for (int i = 0; i < K; ++i) {
    if (paired[i]) continue;
    double best = 2;
    int pick = -1;
    for (int m = 0; m < K; ++m) {
      if (!paired[m]) continue;
      const double d = frac(td[i] - td[m] + 1e-9);
      if (d < best - 1e-6) best = d, pick = m;
    }
    (*driver)[i] = (*driver)[pick], (*delay)[i] = best < 1e-6 ? 0 : best;
  }
}

// Foot goals: each target foot's sole keeps its rest place under the body and adds its driver's
// displacement from its own mean place, scaled; stepped feet read their driver later in its stride.
FootGoals foot_goals(const Paced& p, const Body& sb, const Body& tb, const Correspondence& c, const RetargetOptions& o,
                     const motion::Motion& out, RetargetSummary* sum) {
  const int F = p.frames;
  const double s = sum->length_scale;
  const std::vector<int> tfeet = tb.roles.feet();
  const int K = static_cast<int>(tfeet.size());
  const std::vector<motion::Vec3> trest = tb.skeleton.rest_positions();
  FootGoals goals;
  goals.feet = tfeet;
  goals.soles = tb.soles;
  goals.frames = F;
  goals.goal_m.assign(static_cast<size_t>(F) * K, motion::Vec3::Zero());
  goals.contact.assign(static_cast<size_t>(F) * K, 0);
  std::vector<int> drv;
  std::vector<double> delay;
  const motion::ContactLabels& labels = p.labels;
  double duty = 0;
  for (size_t l = 0; l < labels.feet.size(); ++l) duty += labels.duty_factor(static_cast<int>(l)) / labels.feet.size();
  const bool walking = duty >= kWalkingDutyFactor;
  foot_drivers(tb, c, sum->source_froude, walking, &drv, &delay, &sum->pattern);
  const double step_height_m = tb.creature ? gait_for(tb.creature->plan.kind, sum->source_froude, walking).step_height * tb.leg_length_m
                                           : 0.1 * tb.leg_length_m;
  double default_period_s = sum->time_scale;  // a second of source, for a clip that never steps
  for (size_t l = 0; l < labels.feet.size(); ++l) {
    const StrideClock clock = stride_clock(labels, static_cast<int>(l), p.dt, 1.0);
    if (clock.stepping) default_period_s = (F - 1) * p.dt / std::max(1e-9, clock.phase.back() - clock.phase.front());
  }
  for (int i = 0; i < K; ++i) {
    const int d = drv[i], l = static_cast<int>(std::find(labels.feet.begin(), labels.feet.end(), d) - labels.feet.begin());
    const StrideClock clock = stride_clock(labels, l, p.dt, default_period_s);
    // The driver's place relative to the root in the heading frame, its mean, and its stance height.
    std::vector<motion::Vec3> rel(F);
    std::vector<double> stance_heights;
    motion::Vec3 mean = motion::Vec3::Zero();
    for (int f = 0; f < F; ++f) {
      rel[f] = motion::rotate(motion::conjugate(p.heading[f]), p.poses.position(f, d) - p.poses.position(f, 0));
      rel[f].y() = p.poses.position(f, d).y();
      mean += rel[f] / F;
      if (labels.in_contact(l, f)) stance_heights.push_back(rel[f].y());
    }
    double ground = 1e30;
    if (!stance_heights.empty()) ground = motion::percentile(stance_heights, 0.5);
    else for (const motion::Vec3& r : rel) ground = std::min(ground, r.y());
    // Swing height: the driver's lift scaled by the lengths, but never below the target's own step
    // height (a human's toe clears the floor by centimetres: scaled to a dog it would shuffle).
    std::vector<double> lifts;
    for (int f = 0; f < F; ++f) {
      if (!labels.in_contact(l, f)) lifts.push_back(rel[f].y() - ground);
    }
    const double peak = lifts.empty() ? 0 : motion::percentile(lifts, 0.95);
    const double lift_scale = peak > 1e-4 ? std::clamp(step_height_m / peak, s, 4 * s) : s;
    const int sole = tb.soles[i];
    const motion::Vec3 q = trest[sole] - trest[0];
    goals.ground_height_m.push_back(trest[sole].y());
    for (int f = 0; f < F; ++f) {
      const double at = delay[i] > 0 ? frame_at_phase(clock, clock.phase[f] - delay[i]) : f;
      const int a = std::clamp(static_cast<int>(at), 0, F - 1), b = std::min(a + 1, F - 1);
      const double u = at - a;
      const motion::Vec3 r = (1 - u) * rel[a] + u * rel[b];
      motion::Vec3 local = q + motion::Vec3{s * (r.x() - mean.x()), 0, s * o.stride_warp * (r.z() - mean.z())};
      local.y() = 0;
      motion::Vec3 goal = out.translation(f, 0) + motion::rotate(p.heading[f], local);
      goal.y() = trest[sole].y() + lift_scale * std::max(0.0, r.y() - ground);
      goals.at(f, i) = goal;
      goals.contact[static_cast<size_t>(i) * F + f] = labels.in_contact(l, std::min(F - 1, static_cast<int>(std::lround(at))));
    }
    FootReport fr;
    fr.target = tb.skeleton.joints[tfeet[i]].name;
    fr.driver = sb.skeleton.joints[d].name;
    fr.delay_cycles = delay[i];
    sum->feet.push_back(fr);
  }
  return goals;
}

// Each foot whose sole is its own joint turns as its driver does (a stepped foot stays level under
// the heading) and holds its touchdown orientation through a stance (hold_stance_orientations).
void orient_feet(motion::Motion& out, const Body& tb, const FootGoals& goals, const std::vector<int>& driver,
                 const std::vector<motion::Quat>& turns, const std::vector<motion::Quat>& heading, int source_joints, int release) {
  hold_stance_orientations(out, tb, goals, release, [&](int j, int f) {
    return driver[j] >= 0 ? motion::mul(heading[f], turns[static_cast<size_t>(f) * source_joints + driver[j]]) : heading[f];
  });
}

}  // namespace

RetargetResult retarget_kinematic(const motion::Motion& source, const Body& sb, const Body& tb, const Correspondence& c,
                                  const RetargetOptions& o) {
  RetargetResult result;
  RetargetSummary& sum = result.summary;
  sum.method = "kinematic";
  sum.length_scale = tb.leg_length_m / sb.leg_length_m;
  sum.time_scale = o.froude_time ? std::sqrt(sum.length_scale) : 1.0;
  sum.source_froude = std::pow(path_speed_m_s(source), 2) / (kG * sb.leg_length_m);
  const Paced p = pace_source(source, sb, c, sum.time_scale, o.fps > 0 ? o.fps : source.fps());
  const int F = p.frames;

  // Chains, then the feet: goals locked through their stances, the body lowered where they are out
  // of reach, the legs solved; then again on the output's own contact labels, the ones validation reads.
  const std::vector<int> driver = joint_drivers(sb, tb, c);
  std::vector<bool> used(p.poses.joints, false);
  for (int d : driver)
    if (d >= 0) used[d] = true;
  const std::vector<motion::Quat> turns = turns_about_mean(p.poses, p.heading, used);
  motion::Motion out = turn_chains(p, sb, tb, driver, turns, sum.length_scale);
  FootGoals goals = foot_goals(p, sb, tb, c, o, out, &sum);
  const int release = std::max(1, static_cast<int>(std::lround(0.12 / p.dt)));
  lock_stances(goals, release);
  lower_to_reach(out, goals, std::max(1, static_cast<int>(std::lround(0.1 / p.dt))));
  ReachOptions reach;
  reach.iterations = o.ik_iterations;
  reach.threads = o.threads;
  reach.ranges = tb.joint_ranges;
  reach_goals(out, goals, reach);
  orient_feet(out, tb, goals, driver, turns, p.heading, p.poses.joints, release);

  goals = own_contact_goals(out, tb);
  lock_stances(goals, release);
  const motion::IkSummary ik = reach_goals(out, goals, reach);
  orient_feet(out, tb, goals, driver, turns, p.heading, p.poses.joints, release);
  sum.ik_mean_miss_m = ik.mean_miss_m, sum.ik_max_miss_m = ik.max_miss_m;
  const motion::ContactLabels final_labels = motion::label_contacts(out, tb.roles);
  for (size_t i = 0; i < sum.feet.size(); ++i) {
    sum.feet[i].stances = final_labels.stance_count(static_cast<int>(i));
    sum.feet[i].duty_factor = final_labels.duty_factor(static_cast<int>(i));
  }
  sum.frames = F, sum.fps = 1 / p.dt, sum.seconds = F * p.dt;
  result.motion = std::move(out);
  return result;
}

}  // namespace puppetry::transfer
