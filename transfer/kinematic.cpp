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
#include "transfer/foot_lock.h"
#include "transfer/retarget.h"

namespace puppetry::transfer {

namespace {

constexpr double kG = 9.81;

// Root-first chain of the limb or axial effector `tip`: limbs up to where they leave the body,
// head and tail up to (not including) the root.
std::vector<int> drive_chain(const motion::Skeleton& s, const motion::Effector& e) {
  std::vector<int> chain = (e.role == motion::Role::Head || e.role == motion::Role::Tail) ? s.chain(e.joint, 0)
                                                                                          : s.limb_chain(e.joint);
  if (!chain.empty() && chain.back() == 0) chain.pop_back();
  std::reverse(chain.begin(), chain.end());
  return chain;
}

// Each joint's place along a root-first chain: the bone length from the chain's base to its end
// (the joint's own bone included), over the whole chain's; 1 for the tip.
std::vector<double> chain_fractions(const motion::Skeleton& s, const std::vector<int>& chain) {
  std::vector<double> u(chain.size());
  double total = 0;
  for (size_t i = 0; i < chain.size(); ++i) u[i] = total += s.bone_length(chain[i]);
  for (double& x : u) x = total > 0 ? x / total : 1;
  return u;
}

const motion::Effector* effector(const motion::Roles& roles, int joint) {
  for (const motion::Effector& e : roles.effectors) {
    if (e.joint == joint) return &e;
  }
  return nullptr;
}

// Per target joint, the source joint whose turning it copies (-1: it keeps its rest pose on its parent).
std::vector<int> joint_drivers(const Body& sb, const Body& tb, const Correspondence& c) {
  std::vector<int> driver(tb.skeleton.joint_count(), -1);
  driver[0] = 0;
  for (const EffectorPair& p : c.pairs) {
    // Legs are the IK's, from the target's own rest bend: a human's leg turning does not fit a
    // dog's folded one (copied, the dog's hocks left their joint limits in 16 % of a walk's frames).
    if (p.source < 0 || p.foot) continue;
    const motion::Effector* te = effector(tb.roles, p.target);
    const motion::Effector* se = effector(sb.roles, p.source);
    motion::Effector tfake{p.target, motion::Role::Other, motion::Side::Center, false, ""};
    motion::Effector sfake{p.source, te ? te->role : motion::Role::Other, motion::Side::Center, false, ""};
    const std::vector<int> tc = drive_chain(tb.skeleton, te ? *te : tfake);
    const std::vector<int> sc = drive_chain(sb.skeleton, se ? *se : sfake);
    if (tc.empty() || sc.empty()) continue;
    // By place along the chain (bone length from the root end, as a fraction of the chain's), so
    // a long-spined dog's neck drives a human's neck, not its upper back.
    const std::vector<double> tu = chain_fractions(tb.skeleton, tc), su = chain_fractions(sb.skeleton, sc);
    for (size_t i = 0; i < tc.size(); ++i) {
      if (driver[tc[i]] >= 0) continue;  // a shared spine is driven by the first chain that claims it
      size_t best = 0;
      for (size_t k = 1; k < sc.size(); ++k) {
        if (std::abs(su[k] - tu[i]) < std::abs(su[best] - tu[i])) best = k;
      }
      driver[tc[i]] = sc[best];
    }
  }
  return driver;
}

// Sign-aligned mean of unit quaternions.
motion::Quat mean_rotation(const std::vector<motion::Quat>& q) {
  motion::Quat ref = q.front();
  for (int pass = 0; pass < 2; ++pass) {
    double w = 0, x = 0, y = 0, z = 0;
    for (motion::Quat r : q) {
      if (motion::dot(r, ref) < 0) r = motion::negate(r);
      w += r.w, x += r.x, y += r.y, z += r.z;
    }
    ref = motion::normalize({w, x, y, z});
  }
  return ref;
}

// A foot's stride clock from its touchdowns: phase in strides at every frame, extrapolated past
// the first and last with their strides' lengths.
struct StrideClock {
  std::vector<double> phase;  // per frame
  bool stepping = false;
};

StrideClock stride_clock(const motion::ContactLabels& labels, int foot, double frame_time_s, double default_period_s) {
  StrideClock c;
  const int F = labels.frames;
  std::vector<int> td;
  for (int f = 1; f < F; ++f) {
    if (labels.in_contact(foot, f) && !labels.in_contact(foot, f - 1)) td.push_back(f);
  }
  c.phase.resize(F);
  if (td.size() < 2) {
    const double first = td.empty() ? 0 : td[0];
    for (int f = 0; f < F; ++f) c.phase[f] = (f - first) * frame_time_s / default_period_s;
    return c;
  }
  c.stepping = true;
  size_t i = 0;
  for (int f = 0; f < F; ++f) {
    while (i + 2 < td.size() && f >= td[i + 1]) ++i;
    c.phase[f] = i + static_cast<double>(f - td[i]) / (td[i + 1] - td[i]);
  }
  return c;
}

// The frame (fractional) at which the clock reads `phase`, within the clip: earlier than the
// clip's start wraps by whole strides.
double frame_at_phase(const StrideClock& c, double phase) {
  const int F = static_cast<int>(c.phase.size());
  const double span = c.phase.back() - c.phase.front();
  if (span > 1) {
    while (phase < c.phase.front()) phase += std::floor(span);
    while (phase > c.phase.back()) phase -= std::floor(span);
  }
  phase = std::clamp(phase, c.phase.front(), c.phase.back());
  const auto it = std::lower_bound(c.phase.begin(), c.phase.end(), phase);
  const int b = std::clamp(static_cast<int>(it - c.phase.begin()), 1, F - 1), a = b - 1;
  const double d = c.phase[b] - c.phase[a];
  return a + (d > 0 ? (phase - c.phase[a]) / d : 0);
}

// Touchdown phases per target foot (cycles) of the gait the source's Froude number calls for.
std::vector<double> target_touchdowns(const Body& tb, double froude, std::string* name) {
  const std::vector<int> feet = tb.roles.feet();
  if (tb.creature) {
    const models::GaitSpec& g = gait_for_froude(tb.creature->plan.kind, froude);
    *name = g.name;
    if (g.touchdown.size() == feet.size()) return g.touchdown;
  }
  const std::vector<metrics::FootPlace> places =
      metrics::foot_places(motion::rest_motion(tb.skeleton, 1, 1.0 / 30), tb.roles, feet);
  const std::vector<metrics::GaitPattern> patterns = metrics::canonical_patterns(places);
  const std::string wanted = froude < 0.35 ? "walk" : "trot";
  for (const metrics::GaitPattern& p : patterns) {
    if (p.name.rfind(wanted, 0) == 0) return *name = p.name, p.touchdown_cycles;
  }
  if (!patterns.empty()) return *name = patterns[0].name, patterns[0].touchdown_cycles;
  *name = "";
  return std::vector<double>(feet.size(), 0.0);
}

double frac(double x) { return x - std::floor(x); }

// Where a foot's goal is beyond its leg's reach (97 % of it) from the hip, the body sinks until it
// is not (by a fifth of the leg at most), as the gait generator does; the sinking is a moving
// maximum, smoothed, so it never jerks.
void lower_to_reach(motion::Motion& out, const FootGoals& goals, int half_window) {
  const motion::Skeleton& sk = out.skeleton;
  const motion::Poses p = motion::forward_kinematics(out);
  std::vector<double> drop(goals.frames, 0.0);
  for (size_t i = 0; i < goals.feet.size(); ++i) {
    const std::vector<int> chain = sk.limb_chain(goals.feet[i]);
    double reach = 0;
    for (size_t k = 0; k + 1 < chain.size(); ++k) reach += sk.bone_length(chain[k]);
    const int J = sk.joint_count();
    if (goals.soles[i] >= J) reach += sk.end_sites[goals.soles[i] - J].offset.norm();
    reach *= 0.97;
    for (int f = 0; f < goals.frames; ++f) {
      const motion::Vec3 hip = p.position(f, chain.back()), goal = goals.goal_m[static_cast<size_t>(f) * goals.feet.size() + i];
      const double h = std::hypot(hip.x() - goal.x(), hip.z() - goal.z()), up = hip.y() - goal.y();
      const double vertical = h < reach ? std::sqrt(reach * reach - h * h) : 0;
      // Sinking helps only so far (a goal beyond the reach sideways is not reached by crouching): a fifth of the leg.
      drop[f] = std::max(drop[f], std::clamp(up - vertical, 0.0, 0.2 * reach));
    }
  }
  std::vector<double> held(drop.size(), 0.0);
  const int n = goals.frames;
  for (int f = 0; f < n; ++f)
    for (int g = std::max(0, f - half_window); g <= std::min(n - 1, f + half_window); ++g) held[f] = std::max(held[f], drop[g]);
  for (int f = 0; f < n; ++f) {
    double sum = 0;
    int count = 0;
    for (int g = std::max(0, f - half_window); g <= std::min(n - 1, f + half_window); ++g) sum += held[g], ++count;
    out.translation(f, 0).y() -= sum / count;
  }
}

}  // namespace

RetargetResult retarget_kinematic(const motion::Motion& source, const Body& sb, const Body& tb, const Correspondence& c,
                                  const RetargetOptions& o) {
  RetargetResult result;
  RetargetSummary& sum = result.summary;
  sum.method = "kinematic";
  const double s = tb.leg_length_m / sb.leg_length_m;
  const double k = o.froude_time ? std::sqrt(s) : 1.0, k_time = k;
  sum.length_scale = s, sum.time_scale = k;
  motion::Motion src = source;
  src.frame_time_s *= k;
  src = motion::resample(src, o.fps > 0 ? o.fps : source.fps());
  const int F = src.frame_count(), SJ = src.joint_count(), TJ = tb.skeleton.joint_count();
  const double dt = src.frame_time_s;

  // The source's feet (and any other joint a pair drives a target foot from) get contact labels.
  motion::Roles sroles = sb.roles;
  for (const EffectorPair& p : c.pairs) {
    if (!p.foot || p.source < 0) continue;
    bool found = false;
    for (motion::Effector& e : sroles.effectors) {
      if (e.joint == p.source) e.foot = true, found = true;
    }
    if (!found) sroles.effectors.push_back({p.source, motion::Role::Other, motion::Side::Center, true, "map"});
  }
  // Labelled at the source's own pace (its thresholds are its leg's speeds), then read at the output's times.
  const motion::ContactLabels own_pace = motion::label_contacts(source, sroles);
  motion::ContactLabels labels = own_pace;
  labels.frames = F;
  labels.contact.assign(own_pace.feet.size() * static_cast<size_t>(F), 0);
  for (size_t k = 0; k < own_pace.feet.size(); ++k)
    for (int f = 0; f < F; ++f) {
      const int at = std::min(own_pace.frames - 1, static_cast<int>(std::lround(f * dt / k_time / source.frame_time_s)));
      labels.contact[k * F + f] = own_pace.in_contact(static_cast<int>(k), at);
    }
  const motion::Poses sp = motion::forward_kinematics(src);
  const std::vector<double> yaw = heading_yaw_rad(src, sb.roles, sp);
  std::vector<motion::Quat> heading(F);
  for (int f = 0; f < F; ++f) heading[f] = yaw_quat(yaw[f]);
  sum.source_froude = std::pow(path_speed_m_s(source), 2) / (kG * sb.leg_length_m);

  // Each driven target joint turns, in the heading frame, as its source joint turns about the
  // source's mean heading-free pose; the target's zero pose is its standing rest.
  const std::vector<int> driver = joint_drivers(sb, tb, c);
  std::vector<motion::Quat> delta(static_cast<size_t>(F) * SJ);
  {
    std::vector<motion::Quat> h(F);
    for (int j = 0; j < SJ; ++j) {
      if (std::find(driver.begin(), driver.end(), j) == driver.end()) continue;
      for (int f = 0; f < F; ++f) h[f] = motion::mul(motion::conjugate(heading[f]), sp.rotation(f, j));
      const motion::Quat mean_inv = motion::conjugate(mean_rotation(h));
      for (int f = 0; f < F; ++f) delta[static_cast<size_t>(f) * SJ + j] = motion::normalize(motion::mul(h[f], mean_inv));
    }
  }
  motion::Motion out = motion::rest_motion(tb.skeleton, F, dt);
  const std::vector<motion::Vec3> trest = tb.skeleton.rest_positions();
  std::vector<double> root_heights(F);
  for (int f = 0; f < F; ++f) root_heights[f] = sp.position(f, 0).y();
  // The source's standing root height: high in the clip, so a stride's dips and a crouch come through.
  const double root_ref_m = motion::percentile(root_heights, 0.9);
  std::vector<motion::Quat> global(TJ);
  for (int f = 0; f < F; ++f) {
    for (int j = 0; j < TJ; ++j) {
      const int parent = tb.skeleton.joints[j].parent;
      if (driver[j] >= 0) global[j] = motion::mul(heading[f], delta[static_cast<size_t>(f) * SJ + driver[j]]);
      else global[j] = parent >= 0 ? global[parent] : heading[f];
      const motion::Quat local = parent >= 0 ? motion::mul(motion::conjugate(global[parent]), global[j]) : global[j];
      out.rotation(f, j) = tb.skeleton.joints[j].has_rotation() || j == 0 ? motion::normalize(local) : motion::quat_identity();
    }
    const motion::Vec3 r = src.root_position(f);
    // No lower than a deep squat: a lying dog's hips are where a human's legs cannot fold to.
    out.translation(f, 0) = {s * r.x(), std::max(0.5 * trest[0].y(), trest[0].y() + s * (r.y() - root_ref_m)), s * r.z()};
  }

  // Foot goals: each target foot keeps its rest place under the body and adds its driver's
  // displacement from its own mean place, scaled; stepped feet read their driver later in its stride.
  const std::vector<int> tfeet = tb.roles.feet();
  const int K = static_cast<int>(tfeet.size());
  FootGoals goals;
  goals.feet = tfeet;
  goals.soles = tb.soles;
  goals.frames = F;
  goals.goal_m.assign(static_cast<size_t>(F) * K, motion::Vec3::Zero());
  goals.contact.assign(static_cast<size_t>(F) * K, 0);
  std::vector<int> drv(K, -1);
  std::vector<double> delay(K, 0.0);
  for (int i = 0; i < K; ++i) {
    const EffectorPair* p = c.find_target(tfeet[i]);
    if (p && p->source >= 0) drv[i] = p->source;
  }
  const bool any_driver = std::any_of(drv.begin(), drv.end(), [](int d) { return d >= 0; });
  if (!any_driver) throw motion::Error("retarget: no target foot has a source foot to follow (give --map)");
  if (std::find(drv.begin(), drv.end(), -1) != drv.end()) {
    const std::vector<double> td = target_touchdowns(tb, sum.source_froude, &sum.pattern);
    for (int i = 0; i < K; ++i) {
      if (drv[i] >= 0) continue;
      double best = 2;
      int pick = -1;
      for (int m = 0; m < K; ++m) {
        if (drv[m] < 0 || c.find_target(tfeet[m])->reason.rfind("stepped", 0) == 0) continue;
        const double d = frac(td[i] - td[m] + 1e-9);
        if (d < best - 1e-6) best = d, pick = m;
      }
      drv[i] = drv[pick], delay[i] = best < 1e-6 ? 0 : best;
    }
  }
  const double step_height_m =
      tb.creature ? gait_for_froude(tb.creature->plan.kind, sum.source_froude).step_height * tb.leg_length_m : 0.1 * tb.leg_length_m;
  auto label_index = [&](int joint) {
    return static_cast<int>(std::find(labels.feet.begin(), labels.feet.end(), joint) - labels.feet.begin());
  };
  double default_period_s = 1.0 * k;
  for (size_t l = 0; l < labels.feet.size(); ++l) {
    const StrideClock clock = stride_clock(labels, static_cast<int>(l), dt, 1.0);
    if (clock.stepping) default_period_s = (F - 1) * dt / std::max(1e-9, clock.phase.back() - clock.phase.front());
  }
  for (int i = 0; i < K; ++i) {
    const int d = drv[i], l = label_index(d);
    const StrideClock clock = stride_clock(labels, l, dt, default_period_s);
    // The driver's place relative to the root in the heading frame, its mean, and its stance height.
    std::vector<motion::Vec3> rel(F);
    std::vector<double> stance_heights;
    motion::Vec3 mean = motion::Vec3::Zero();
    for (int f = 0; f < F; ++f) {
      rel[f] = motion::rotate(motion::conjugate(heading[f]), sp.position(f, d) - sp.position(f, 0));
      rel[f].y() = sp.position(f, d).y();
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
      motion::Vec3 offset{s * (r.x() - mean.x()), 0, s * o.stride_warp * (r.z() - mean.z())};
      motion::Vec3 local = q + offset;
      local.y() = 0;
      motion::Vec3 goal = out.translation(f, 0) + motion::rotate(heading[f], local);
      goal.y() = trest[sole].y() + lift_scale * std::max(0.0, r.y() - ground);
      goals.at(f, i) = goal;
      goals.contact[static_cast<size_t>(i) * F + f] = labels.in_contact(l, std::min(F - 1, static_cast<int>(std::lround(at))));
    }
    FootReport fr;
    fr.target = tb.skeleton.joints[tfeet[i]].name;
    fr.driver = sb.skeleton.joints[d].name;
    fr.delay_cycles = delay[i];
    sum.feet.push_back(fr);
  }
  const int release = std::max(1, static_cast<int>(std::lround(0.12 / dt)));
  lock_stances(goals, release);
  lower_to_reach(out, goals, std::max(1, static_cast<int>(std::lround(0.1 / dt))));
  ReachOptions reach;
  reach.iterations = o.ik_iterations;
  reach.threads = o.threads;
  reach.ranges = tb.joint_ranges;
  reach_goals(out, goals, reach);
  // Each foot turns as its driver does (a stepped foot stays level under the heading) and holds
  // its touchdown orientation through a stance, so its toes do not skate while its joint is locked.
  auto orient_feet = [&]() {
    const motion::Poses fk = motion::forward_kinematics(out);
    for (int i = 0; i < K; ++i) {
      const int j = tfeet[i], parent = tb.skeleton.joints[j].parent;
      if (tb.soles[i] != j) continue;  // a sole below the foot joint: the IK turns the foot to place it
      motion::Quat hold;
      int since_liftoff = release;
      for (int f = 0; f < F; ++f) {
        motion::Quat w = driver[j] >= 0 ? motion::mul(heading[f], delta[static_cast<size_t>(f) * SJ + driver[j]]) : heading[f];
        if (goals.down(i, f)) {
          if (f == 0 || !goals.down(i, f - 1)) hold = w;
          w = hold, since_liftoff = 0;
        } else if (since_liftoff < release) {
          const double u = (++since_liftoff) / (release + 1.0);
          w = motion::slerp(hold, w, u * u * (3 - 2 * u));
        }
        out.rotation(f, j) = motion::normalize(motion::mul(motion::conjugate(fk.rotation(f, parent)), w));
      }
    }
  };
  orient_feet();

  // Second pass: the output's own contact labels are the ones validation reads; lock those.
  const motion::ContactLabels own = motion::label_contacts(out, tb.roles);
  const motion::Poses op = motion::forward_kinematics(out);
  for (int i = 0; i < K; ++i) {
    const int l = static_cast<int>(std::find(own.feet.begin(), own.feet.end(), tfeet[i]) - own.feet.begin());
    for (int f = 0; f < F; ++f) {
      goals.contact[static_cast<size_t>(i) * F + f] = l < static_cast<int>(own.feet.size()) && own.in_contact(l, f);
      goals.at(f, i) = op.position(f, tb.soles[i]);
    }
  }
  lock_stances(goals, release);
  const motion::IkSummary ik = reach_goals(out, goals, reach);
  orient_feet();
  sum.ik_mean_miss_m = ik.mean_miss_m, sum.ik_max_miss_m = ik.max_miss_m;
  const motion::ContactLabels final_labels = motion::label_contacts(out, tb.roles);
  for (int i = 0; i < K; ++i) {
    sum.feet[i].stances = final_labels.stance_count(i);
    sum.feet[i].duty_factor = final_labels.duty_factor(i);
  }
  sum.frames = F, sum.fps = 1 / dt, sum.seconds = F * dt;
  result.motion = std::move(out);
  return result;
}

}  // namespace puppetry::transfer
