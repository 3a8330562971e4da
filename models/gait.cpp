#include "models/gait.h"

#include <algorithm>
#include <cmath>

#include "models/gait_path.h"
#include "models/leg_ik.h"
#include "models/mass.h"
#include "motion/error.h"
#include "motion/fk.h"

namespace puppetry::models {

using motion::Error;
using motion::kPi;
using motion::Quat;

void GaitOptions::validate() const {
  auto fail = [](const std::string& field, const std::string& why) { throw Error("gait option " + field + ": " + why); };
  auto finite_or_unset = [&](double v, const char* field) {
    if (std::isinf(v)) fail(field, "must be finite");
  };
  finite_or_unset(froude, "froude");
  finite_or_unset(speed_m_s, "speed");
  finite_or_unset(stride_hz, "stride frequency");
  finite_or_unset(duty_factor, "duty factor");
  finite_or_unset(step_height_m, "step height");
  if (!std::isnan(froude) && !std::isnan(speed_m_s)) fail("froude", "give the Froude number or the speed, not both");
  if (!std::isnan(froude) && !(froude > 0 && froude <= 10)) fail("froude", "must be in (0, 10]");
  if (!std::isnan(speed_m_s) && !(speed_m_s > 0 && speed_m_s <= 30)) fail("speed", "must be in (0, 30] m/s");
  if (!std::isnan(stride_hz) && !(stride_hz > 0 && stride_hz <= 20)) fail("stride frequency", "must be in (0, 20] Hz");
  if (!std::isnan(duty_factor) && !(duty_factor >= 0.1 && duty_factor <= 0.95)) fail("duty factor", "must be in [0.1, 0.95]");
  if (!std::isnan(step_height_m) && !(step_height_m >= 0 && step_height_m <= 2)) fail("step height", "must be in [0, 2] m");
  if (!std::isfinite(phase)) fail("phase", "must be finite");
  if (!(seconds > 0 && seconds <= 3600)) fail("seconds", "must be in (0, 3600]");
  if (!(fps >= 1 && fps <= 1000)) fail("fps", "must be in [1, 1000]");
  if (!(std::abs(yaw_rate_rad_s) <= 2 * kPi)) fail("yaw rate", "must be at most one turn per second");
}

namespace {

constexpr double kGravity = 9.81;
constexpr double kSwingLinear = 0.45;

double smoothstep(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * (3 - 2 * s);
}
double lerp(double a, double b, double s) { return a + (b - a) * s; }
Quat rot_x(double a) { return motion::from_angle_axis(a, Vec3::UnitX()); }
Quat rot_y(double a) { return motion::from_angle_axis(a, Vec3::UnitY()); }
Quat rot_z(double a) { return motion::from_angle_axis(a, Vec3::UnitZ()); }

// Everything the posing needs to know about the creature, found once.
struct Rig {
  std::vector<LegRig> legs;
  std::vector<Vec3> neutral;           // per leg: the foot's ground point relative to the root, rest frame
  std::vector<double> anchor_height;   // per leg: height of the IK target above the ground point
  std::vector<Vec3> toe_from_anchor;   // per leg: rest vector from a two-bone leg's ankle to its foot's lowest point
  std::vector<int> leg_of_joint;       // joint → leg whose first joint it is, or -1
  std::vector<int> leg_of_tip;         // joint → leg whose tip it is (a foot below a three-segment leg), or -1
  std::vector<int> spine;              // root-side first, the joints between the root and the neck
  std::vector<int> head_chain;         // neck first
  std::vector<int> tail_chain;         // base first
  std::vector<int> scapula_leg;        // joint → forelimb whose root hangs from it (a shoulder blade), or -1
  std::vector<double> scapula_rest_rad;  // per joint: rest angle from the blade's top to that leg's foot
  std::vector<std::pair<int, int>> arms;  // biped: upper arm and forearm of each non-leg forelimb (left first)
  std::vector<double> arm_side;        // +1 left, -1 right
  double root_height = 0;
};

std::vector<int> reversed(std::vector<int> v) {
  std::reverse(v.begin(), v.end());
  return v;
}

Rig make_rig(const Creature& c) {
  const motion::Skeleton& s = c.skeleton;
  Rig rig;
  const std::vector<Vec3> rest = s.rest_positions();
  rig.root_height = rest[0].y();
  rig.leg_of_joint.assign(s.joint_count(), -1);
  rig.leg_of_tip.assign(s.joint_count(), -1);
  for (size_t i = 0; i < c.legs.size(); ++i) {
    rig.legs.push_back(make_leg_rig(c, static_cast<int>(i)));
    const Vec3 anchor = rest[c.legs[i].tip];
    rig.neutral.push_back(Vec3(anchor.x() - rest[0].x(), 0, anchor.z() - rest[0].z()));
    rig.anchor_height.push_back(anchor.y());
    Vec3 toe = anchor;
    for (int p : s.subtree_points(c.legs[i].tip)) toe = rest[p].y() < toe.y() ? rest[p] : toe;
    rig.toe_from_anchor.push_back(toe - anchor);
    rig.leg_of_joint[c.legs[i].joints[0]] = static_cast<int>(i);
    if (c.plan.legs[i].ik != LegIk::TwoBone && c.legs[i].tip < s.joint_count()) rig.leg_of_tip[c.legs[i].tip] = static_cast<int>(i);
  }
  const motion::Roles roles = c.roles();
  if (const motion::Effector* head = roles.find(motion::Role::Head)) {
    rig.head_chain = reversed(s.limb_chain(head->joint));
    for (int j = s.joints[rig.head_chain.front()].parent; j > 0; j = s.joints[j].parent) rig.spine.push_back(j);
    rig.spine = reversed(rig.spine);
  }
  if (const motion::Effector* tail = roles.find(motion::Role::Tail)) rig.tail_chain = reversed(s.limb_chain(tail->joint));
  rig.scapula_leg.assign(s.joint_count(), -1);
  rig.scapula_rest_rad.assign(s.joint_count(), 0);
  for (size_t i = 0; i < c.legs.size(); ++i) {
    const int parent = s.joints[c.legs[i].joints[0]].parent;
    if (c.plan.kind == BodyKind::Quadruped && c.plan.legs[i].role == motion::Role::Forelimb && parent > 0 &&
        std::find(rig.spine.begin(), rig.spine.end(), parent) == rig.spine.end()) {
      rig.scapula_leg[parent] = static_cast<int>(i);
      const Vec3 d = rest[c.legs[i].tip] - rest[parent];
      rig.scapula_rest_rad[parent] = std::atan2(d.z(), -d.y());
    }
  }
  if (c.plan.kind == BodyKind::Biped) {
    for (const motion::Effector& e : roles.effectors) {
      if (e.role != motion::Role::Forelimb || e.foot) continue;
      const std::vector<int> chain = s.limb_chain(e.joint);  // hand first
      if (chain.size() < 2) continue;
      const int upper = chain.size() >= 3 ? chain[chain.size() - 2] : chain.back();
      const int fore = chain.size() >= 3 ? chain[chain.size() - 3] : chain[0];
      rig.arms.push_back({upper, fore});
      rig.arm_side.push_back(e.side == motion::Side::Right ? -1 : 1);
    }
  }
  return rig;
}

}  // namespace

double similar_stride_hz(double speed_m_s, double leg_m) {
  if (!(speed_m_s > 0 && leg_m > 0)) return 0;
  const double froude = speed_m_s * speed_m_s / (kGravity * leg_m);
  return speed_m_s / (2.3 * std::pow(froude, 0.3) * leg_m);
}

namespace {

// The gait's parameters after defaults and the Froude relation.
struct Resolved {
  const GaitSpec* spec = nullptr;
  double leg_m = 0, speed = 0, froude = 0, stride_hz = 1, stride_m = 0, duty = 1, step_height = 0;
};

Resolved resolve(const Creature& c, const GaitOptions& o) {
  Resolved r;
  r.spec = &find_gait(c.plan.kind, o.gait);
  r.leg_m = c.leg_length_m;
  if (!r.spec->stepping) return r;
  r.froude = !std::isnan(o.froude) ? o.froude : r.spec->froude;
  r.speed = !std::isnan(o.speed_m_s) ? o.speed_m_s : std::sqrt(r.froude * kGravity * r.leg_m);
  r.froude = r.speed * r.speed / (kGravity * r.leg_m);
  r.stride_hz = !std::isnan(o.stride_hz) ? o.stride_hz : similar_stride_hz(r.speed, r.leg_m);
  r.stride_m = r.speed / r.stride_hz;
  r.duty = !std::isnan(o.duty_factor) ? o.duty_factor : r.spec->duty_factor;
  r.step_height = !std::isnan(o.step_height_m) ? o.step_height_m : r.spec->step_height * r.leg_m;
  return r;
}

// How far a swinging foot is folded: smoothly in after liftoff, and out again by three quarters
// of the swing so it lands flat and still.
double swing_fold(double s) {
  if (s <= 0 || s >= 0.75) return 0;
  const double w = std::sin(kPi * s / 0.75);
  return w * w;
}

// Sitting down: 0 standing (the first half second), 1 seated (three seconds later). Over two
// seconds a biped's seat met the floor at 0.9 m/s and the simulated body rolled over backwards.
double sit_progress(double t_s) { return smoothstep((t_s - 0.5) / 3.0); }

// Where a foot is at time t: planted, or on its swing arc between two stances.
struct FootState {
  Vec3 ground = Vec3::Zero();  // point on (or above) the floor under the anchor
  double yaw_rad = 0;
  bool planted = true;
  double swing = 0;            // progress through the swing, 0 … 1 (0 while planted)
  double heel = 0;             // planted: how far the heel has risen toward lift-off, 0 … 1
};

// How far a foot is pitched heel-up: rising on its toe at the end of a walking stance (the push-off;
// a flat foot leaving the floor dragged its toe, and the simulated human fell twice as soon), then
// folding back through the swing (what it rose to eases out by mid-swing). Not in running gaits:
// their short stances flicked the heel, and the run fell sooner.
double foot_pitch_rad(const LegPlan& leg, const FootState& f, bool bouncing) {
  const double rise = bouncing ? 0 : leg.heel_rise_rad;
  if (f.planted) return rise * f.heel;
  return std::max(leg.swing_flex_rad * swing_fold(f.swing), rise * (1 - smoothstep(f.swing / 0.5)));
}

class FootTrack {
 public:
  FootTrack(std::vector<Stance> stances, double step_height_m, uint64_t seed, int leg)
      : stances_(std::move(stances)), step_height_m_(step_height_m), seed_(seed), leg_(leg) {}
  // Times must not decrease between calls.
  FootState at(double t) {
    while (cursor_ + 1 < stances_.size() && stances_[cursor_ + 1].on_s <= t) ++cursor_;
    const Stance& a = stances_[cursor_];
    if (cursor_ + 1 >= stances_.size()) return {a.plant, a.yaw_rad, true};
    if (t <= a.off_s) {
      // The heel rises over the stance's last third (a quarter second at most) for the push-off.
      const double rise_s = std::min(0.35 * (a.off_s - a.on_s), 0.25);
      return {a.plant, a.yaw_rad, true, 0, rise_s > 0 ? smoothstep((t - (a.off_s - rise_s)) / rise_s) : 0};
    }
    const Stance& b = stances_[cursor_ + 1];
    const double s = (t - a.off_s) / (b.on_s - a.off_s);
    // Part linear, so the foot leaves and lands with some speed, as real feet do (and contact
    // labels see crisp touchdowns); part smooth, so it swings through rather than snapping.
    const double e = (1 - kSwingLinear) * smoothstep(s) + kSwingLinear * s;
    const double height = step_height_m_ * (1 + 0.1 * seeded_noise(seed_, 100 + leg_, cursor_));
    FootState f;
    f.ground = a.plant + e * (b.plant - a.plant);
    // Off and onto the floor at twice a sine arc's speed, flatter on top: a foot that skimmed the
    // floor while it swung forward was sliding (the dog's trot: skate_ratio 0.21).
    const double arc = std::sin(kPi * s);
    f.ground.y() += height * arc * (2 - arc);
    f.yaw_rad = lerp(a.yaw_rad, b.yaw_rad, e);
    f.planted = false;
    f.swing = s;
    return f;
  }
  const std::vector<Stance>& stances() const { return stances_; }

 private:
  std::vector<Stance> stances_;
  double step_height_m_;
  uint64_t seed_;
  int leg_;
  size_t cursor_ = 0;
};

// The mean over `half` samples either side (fewer at the ends).
std::vector<double> moving_mean(const std::vector<double>& x, int half) {
  const int n = static_cast<int>(x.size());
  std::vector<double> prefix(n + 1, 0), out(n);
  for (int i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + x[i];
  for (int i = 0; i < n; ++i) {
    const int a = std::max(0, i - half), b = std::min(n - 1, i + half);
    out[i] = (prefix[b + 1] - prefix[a]) / (b - a + 1);
  }
  return out;
}

std::vector<double> minus_moving_mean(std::vector<double> x, int half) {
  const std::vector<double> mean = moving_mean(x, half);
  for (size_t i = 0; i < x.size(); ++i) x[i] -= mean[i];
  return x;
}

// The body's vertical bounce in a running gait, from its own footfalls: each stance pushes with a
// half-sine force (flat-topped when it outlasts a stance of the gait), the forces are scaled to
// carry the weight over each stride, and between stances the body falls freely (y'' = −g), as a
// body in flight must. A cosine bob is not ballistic: a run's flights looked held up, a trot needed
// 0.6 m·g of outside force. The canter and gallop keep the bob: their footfalls also pitch the body,
// and without the pitch their zero-moment point left the feet (the gallop's cop_support 0.69 → 0.90
// when tried).
class Bounce {
 public:
  Bounce() = default;
  Bounce(const std::vector<FootTrack>& tracks, double t0_s, double t1_s, double stride_s, double duty) {
    step_s_ = stride_s / 256;
    t0_s_ = t0_s;
    const int n = std::max(2, static_cast<int>(std::ceil((t1_s - t0_s) / step_s_)) + 1);
    const double ramp_s = 0.5 * duty * stride_s;
    std::vector<double> force(n, 0);
    for (const FootTrack& track : tracks) {
      for (const Stance& st : track.stances()) {
        const double d = st.off_s - st.on_s, r = std::min(0.5 * d, ramp_s);
        if (d <= 0) continue;
        const int a = std::max(0, static_cast<int>(std::ceil((st.on_s - t0_s) / step_s_)));
        const int b = std::min(n - 1, static_cast<int>(std::floor((st.off_s - t0_s) / step_s_)));
        for (int i = a; i <= b; ++i) {
          const double tau = t0_s + i * step_s_ - st.on_s;
          force[i] += std::sin(0.5 * kPi * std::min({1.0, tau / r, (d - tau) / r}));
        }
      }
    }
    const int half = std::max(1, static_cast<int>(std::lround(0.5 * stride_s / step_s_)));
    const std::vector<double> mean_force = moving_mean(force, half);
    std::vector<double> v(n, 0);
    for (int i = 1; i < n; ++i) {
      const double accel = mean_force[i] > 0 ? kGravity * (force[i] / mean_force[i] - 1) : 0;
      v[i] = v[i - 1] + accel * step_s_;
    }
    v = minus_moving_mean(v, half);  // integration drift: no net rise or fall over a stride
    y_.assign(n, 0);
    for (int i = 1; i < n; ++i) y_[i] = y_[i - 1] + v[i] * step_s_;
    y_ = minus_moving_mean(y_, half);
  }
  // Height above the body's mean, meters.
  double at(double t_s) const {
    if (y_.empty()) return 0;
    const double x = std::clamp((t_s - t0_s_) / step_s_, 0.0, static_cast<double>(y_.size() - 1));
    const size_t i = std::min(y_.size() - 2, static_cast<size_t>(x));
    return lerp(y_[i], y_[i + 1], x - i);
  }

 private:
  double t0_s_ = 0, step_s_ = 1;
  std::vector<double> y_;
};

// One frame's body pose before the legs: root placement and the local rotations of the trunk,
// head, tail and arms. Head and tail hold world orientations; they resolve in the FK pass.
struct BodyPose {
  Vec3 root = Vec3::Zero();
  Quat root_rot;
  double heading_rad = 0;      // where the head looks (world yaw)
  double head_pitch_rad = 0;
  double tail_raise_rad = 0, tail_wag_rad = 0;
  double sit = 0;              // 0 standing … 1 seated
  double trunk_lean_rad = 0;   // sitting biped: forward lean spread over the spine
};

class Poser {
 public:
  Poser(const Creature& c, const Rig& rig, const Resolved& r, const GaitOptions& o, Bounce bounce)
      : c_(c), rig_(rig), r_(r), o_(o), bounce_(std::move(bounce)), J_(c.skeleton.joint_count()) {
    world_rot_.resize(J_);
    world_pos_.resize(J_);
  }

  // Pose of frame t: fills the local rotations of the trunk joints and the root placement.
  // `trunk_lean_rad` overrides a sitting biped's trunk lean (the balance solve sets it).
  BodyPose body(double t, const BodyPath& path, std::vector<Quat>& local, double trunk_lean_rad = kUnset) const {
    std::fill(local.begin(), local.end(), Quat{});
    const GaitSpec& g = *r_.spec;
    const BodyKind kind = c_.plan.kind;
    const double L = r_.leg_m, rf = path.speed_factor(t);
    const double cycle = r_.stride_hz * t + o_.phase, beta = r_.duty;
    BodyPose p;
    const double heading = path.heading_rad(t);
    p.heading_rad = heading;
    Vec3 offset = Vec3::Zero();  // in the heading frame: x left, y up, z forward
    double yaw = 0, pitch = 0, roll = 0;
    const double spine_n = std::max<size_t>(1, rig_.spine.size());
    auto spine_all = [&](const Quat& q_total) {
      for (int j : rig_.spine) local[j] = motion::slerp(Quat{}, q_total, 1.0 / spine_n);
    };
    if (g.stepping) {
      const double rise = g.bouncing ? bounce_.at(t)
                                     : (g.vaulting ? 1 : -1) * g.bob * L * std::cos(2 * kPi * g.bob_beats * (cycle - beta / 2));
      offset.y() = (rise - g.crouch * L) * rf;
      if (kind == BodyKind::Biped) {
        // Toward the stance leg, hips turning with the legs, the chest turning against them.
        offset.x() = g.bob * L * std::cos(2 * kPi * (cycle - beta / 2)) * rf;
        yaw = -0.07 * std::cos(2 * kPi * cycle) * rf;
        spine_all(motion::mul(rot_y(0.12 * std::cos(2 * kPi * cycle) * rf), rot_x(g.lean_rad * rf)));
        for (size_t a = 0; a < rig_.arms.size(); ++a) {
          const double side_phase = rig_.arm_side[a] > 0 ? 0.0 : 0.5;
          const double swing = g.arm_swing_rad * std::cos(2 * kPi * (cycle - side_phase)) * rf;
          local[rig_.arms[a].first] = motion::mul(rot_z(rig_.arm_side[a] * 0.08), rot_x(swing));
          local[rig_.arms[a].second] = rot_x(-g.elbow_rad * (0.4 + 0.6 * rf));
        }
      } else if (kind == BodyKind::Quadruped) {
        roll = 0.03 * std::sin(2 * kPi * cycle) * rf;
        spine_all(motion::mul(rot_y(0.05 * std::sin(2 * kPi * cycle) * rf),
                              rot_x(g.spine_flex_rad * std::sin(2 * kPi * (cycle - 0.25)) * rf)));
        p.tail_raise_rad = 0.25 * rf;
        p.tail_wag_rad = 0.25 * std::sin(2 * kPi * cycle) * rf;
      }
    } else if (g.gait_class == GaitClass::Idle) {
      // Weight shift, breathing, looking around; rhythms vary with the seed.
      const double f_shift = 0.12 * (1 + 0.15 * seeded_noise(o_.seed, 7, 0)), shift0 = seeded_noise(o_.seed, 7, 1);
      offset.x() = 0.025 * L * std::sin(2 * kPi * (f_shift * t) + 3 * shift0);
      offset.z() = 0.01 * L * std::sin(2 * kPi * (0.7 * f_shift * t) + 2 * shift0);
      offset.y() = -0.01 * L + 0.004 * L * std::sin(2 * kPi * 0.25 * t);
      spine_all(rot_x(0.015 * std::sin(2 * kPi * 0.25 * t)));
      p.heading_rad += 0.3 * std::sin(2 * kPi * 0.06 * (1 + 0.2 * seeded_noise(o_.seed, 7, 2)) * t + 5 * shift0);
      for (size_t a = 0; a < rig_.arms.size(); ++a) {
        local[rig_.arms[a].first] = rot_z(rig_.arm_side[a] * 0.06);
        local[rig_.arms[a].second] = rot_x(-0.15);
      }
      p.tail_wag_rad = 0.3 * std::sin(2 * kPi * 1.6 * t);
    } else {  // sit
      p.sit = sit_progress(t);
      sit_pose(p.sit, offset, pitch, local, p, trunk_lean_rad);
    }
    p.root = path.position(t) + Vec3(0, rig_.root_height, 0) + motion::rotate(rot_y(heading), offset);
    p.root_rot = motion::mul(rot_y(heading + yaw), motion::mul(rot_x(pitch), rot_z(roll)));
    return p;
  }

  // FK over the skeleton in joint order; leg roots solve their legs from the feet when asked
  // (shoulder blades follow the feet either way). Returns false when a planted foot was out of reach.
  bool pose(const BodyPose& p, std::vector<Quat>& local, const std::vector<FootState>& feet, bool solve_legs) {
    const motion::Skeleton& s = c_.skeleton;
    bool reached = true;
    const Quat head_world = motion::mul(rot_y(p.heading_rad), rot_x(p.head_pitch_rad));
    const Quat tail_world = motion::mul(rot_y(p.heading_rad + p.tail_wag_rad), rot_x(p.tail_raise_rad));
    for (int j = 0; j < J_; ++j) {
      const int parent = s.joints[j].parent;
      if (parent < 0) {
        world_rot_[j] = p.root_rot;
        world_pos_[j] = p.root;
        local[j] = p.root_rot;
        continue;
      }
      world_pos_[j] = world_pos_[parent] + motion::rotate(world_rot_[parent], s.joints[j].offset);
      if (rig_.scapula_leg[j] >= 0) swing_scapula(j, parent, feet[rig_.scapula_leg[j]], local);
      hold_world(rig_.head_chain, j, parent, head_world, local);
      hold_world(rig_.tail_chain, j, parent, tail_world, local);
      const int leg = rig_.leg_of_joint[j];
      if (leg >= 0 && solve_legs) {
        const FootState& f = feet[leg];
        LegSolveInput in;
        in.parent_world = world_rot_[parent];
        in.hip = world_pos_[j];
        in.body_world = world_rot_[parent];
        // A swinging foot folds back (a dog's carpus, a foot after toe-off) and unfolds to land;
        // the ankle moves so the foot's lowest point keeps to the planned arc.
        const Quat level = rot_y(f.yaw_rad);
        in.foot_world = motion::mul(level, rot_x(foot_pitch_rad(c_.plan.legs[leg], f, r_.spec->bouncing)));
        const Vec3& toe = rig_.toe_from_anchor[leg];
        in.target = f.ground + Vec3(0, rig_.anchor_height[leg], 0) + motion::rotate(level, toe) - motion::rotate(in.foot_world, toe);
        if (c_.plan.legs[leg].ik == LegIk::Pantograph && p.sit > 0 && c_.plan.legs[leg].role == motion::Role::Hindlimb) {
          in.distal_blend = p.sit;  // sitting: the metatarsus lies down, the hock near the floor
          // Lying nearly flat, but high enough at the hock that the whole segment (its radius
          // thick) stays clear of the floor.
          const LegRig& rig = rig_.legs[leg];
          const double clear = 2.5 * c_.plan.segment_radius_m(c_.skeleton.joints[rig.joints[2]].name) + 0.005;
          const double tilt = std::asin(std::min(0.9, clear / std::max(1e-6, rig.bone[2].norm())));
          in.distal_dir = motion::rotate(rot_y(f.yaw_rad), Vec3(0, -std::sin(tilt), std::cos(tilt)));
        }
        const LegSolveOutput out = solve_leg(rig_.legs[leg], in);
        for (int k = 0; k < 3; ++k) local[rig_.legs[leg].joints[k]] = out.local[k];
        if (!f.planted) keep_within_limits(rig_.legs[leg].joints[2], local);
        reached = reached && (out.reached || !f.planted);
      }
      // A foot hanging below a three-segment leg's tip stays level, as a two-bone leg's does.
      if (rig_.leg_of_tip[j] >= 0 && solve_legs) {
        local[j] = motion::mul(motion::conjugate(world_rot_[parent]), rot_y(feet[rig_.leg_of_tip[j]].yaw_rad));
      }
      world_rot_[j] = motion::mul(world_rot_[parent], local[j]);
    }
    return reached;
  }

  Vec3 center_of_mass(const MassModel& mass) const {
    return models::center_of_mass(mass, world_pos_.data(), world_rot_.data());
  }

  // How far the root may rise (negative: must sink) so every foot target stays within reach.
  double max_root_lift(const std::vector<FootState>& feet) const {
    double lift = 1e9;
    for (size_t i = 0; i < feet.size(); ++i) {
      // A foot lifting off may fall short of its arc (it would peel off the toes); one reaching
      // for its next foothold must get there.
      if (!feet[i].planted && feet[i].swing < 0.5) continue;
      const LegRig& leg = rig_.legs[i];
      const Vec3 hip = world_pos_[leg.joints[0]];
      const Vec3 target = feet[i].ground + Vec3(0, rig_.anchor_height[i], 0);
      double reach = 0, horizontal = Vec3(hip.x() - target.x(), 0, hip.z() - target.z()).norm();
      if (leg.ik == LegIk::Coxa) {
        reach = (leg.bone[1].norm() + leg.bone[2].norm()) * leg.max_extension;
        horizontal = std::max(0.0, horizontal - leg.bone[0].norm());
      } else {
        reach = (leg.bone[0].norm() + leg.bone[1].norm() + leg.bone[2].norm()) * leg.max_extension;
      }
      reach *= 0.999;
      const double vertical = horizontal < reach ? std::sqrt(reach * reach - horizontal * horizontal) : 0.2 * reach;
      lift = std::min(lift, target.y() + vertical - hip.y());
    }
    return lift;
  }

 private:
  // A swinging leg's last joint holds the foot's planned orientation only as far as its limits
  // allow: a running human's knee folds the shin back until a level foot would overbend the ankle.
  void keep_within_limits(int j, std::vector<Quat>& local) const {
    const auto it = c_.plan.limits.find(c_.skeleton.joints[j].name);
    if (it == c_.plan.limits.end()) return;
    const motion::EulerOrder order = c_.skeleton.joints[j].rotation_order();
    Vec3 angles = motion::to_euler(local[j], order);
    bool changed = false;
    for (int k = 0; k < 3; ++k) {
      const int axis = order.axes[k];
      const std::array<double, 2>& range = axis == 0 ? it->second.x_deg : axis == 1 ? it->second.y_deg : it->second.z_deg;
      const double clamped = std::clamp(angles[k], range[0] * motion::kDegToRad, range[1] * motion::kDegToRad);
      changed = changed || clamped != angles[k];
      angles[k] = clamped;
    }
    if (changed) local[j] = motion::from_euler(angles, order);
  }

  // A shoulder blade turns about its top toward the foot, half as far as the limb does: the
  // shoulder joint moves with the leg, which lengthens a quadruped's forelimb stride as in life.
  void swing_scapula(int j, int parent, const FootState& foot, std::vector<Quat>& local) const {
    const int leg = rig_.scapula_leg[j];
    const Vec3 target = foot.ground + Vec3(0, rig_.anchor_height[leg], 0);
    const Vec3 d = motion::rotate(motion::conjugate(world_rot_[parent]), target - world_pos_[j]);
    const double angle = std::atan2(d.z(), -d.y());
    local[j] = rot_x(-0.5 * (angle - rig_.scapula_rest_rad[j]));
  }

  // Sets the local rotation of chain joint j so the chain reaches `world` at its end, spreading
  // the correction over the chain (the neck takes part, the head the rest).
  void hold_world(const std::vector<int>& chain, int j, int parent, const Quat& world, std::vector<Quat>& local) const {
    const auto it = std::find(chain.begin(), chain.end(), j);
    if (it == chain.end()) return;
    const size_t k = it - chain.begin(), remaining = chain.size() - k;
    const Quat needed = motion::mul(motion::conjugate(world_rot_[parent]), world);
    local[j] = motion::slerp(Quat{}, needed, 1.0 / remaining);
  }

  // Sitting: a quadruped folds its hind legs and pitches nose-up; a biped squats with its trunk
  // leaning forward for balance, then sits back on the floor.
  void sit_pose(double s, Vec3& offset, double& pitch, std::vector<Quat>& local, BodyPose& p, double lean_rad) const {
    const double y0 = rig_.root_height;
    if (c_.plan.kind == BodyKind::Quadruped) {
      const double drop = 0.55 * y0 * s;
      offset = Vec3(0, -drop, -0.12 * r_.leg_m * s);
      pitch = -quadruped_sit_pitch(drop) * 1.0;
      p.head_pitch_rad = 0;
      p.tail_raise_rad = 0.2 * s;
      return;
    }
    // Biped: squat (s < 0.6), then sit down behind the feet.
    const double squat = smoothstep(s / 0.6), seat = smoothstep((s - 0.6) / 0.4);
    const double seat_height = c_.plan.segment_radius_m(c_.skeleton.joints[0].name) + 0.02;
    offset.y() = lerp(0, 0.55 * y0 - y0, squat) + lerp(0, seat_height - 0.55 * y0, seat);
    // Seated just behind the heels, knees up: the body's weight between its seat and its feet.
    offset.z() = -0.15 * r_.leg_m * squat - 0.12 * r_.leg_m * seat;
    const double lean = std::isnan(lean_rad) ? lerp(0, 0.9, squat) - 0.55 * seat : lean_rad;
    p.trunk_lean_rad = lean;
    for (int j : rig_.spine) local[j] = rot_x(lean / std::max<size_t>(1, rig_.spine.size()));
    pitch = 0.35 * squat - 0.7 * seat;  // the pelvis tilts back once seated
    for (size_t a = 0; a < rig_.arms.size(); ++a) {
      // Reaching forward for balance, then raised over the knees (the leaning trunk took the hands to the floor).
      local[rig_.arms[a].first] = motion::mul(rot_z(rig_.arm_side[a] * 0.1), rot_x(-1.5 * squat - 1.0 * seat));
      local[rig_.arms[a].second] = rot_x(-0.3 - 0.4 * seat);
    }
  }

  // Nose-up pitch that keeps the shoulders near their standing height when the hips drop by `drop`.
  double quadruped_sit_pitch(double drop) const {
    double along = 0;
    const std::vector<Vec3> rest = c_.skeleton.rest_positions();
    for (size_t i = 0; i < c_.legs.size(); ++i) {
      if (c_.plan.legs[i].role == motion::Role::Forelimb) along = std::max(along, rest[c_.legs[i].joints[0]].z() - rest[0].z());
    }
    return along > 0 ? std::asin(std::clamp(0.85 * drop / along, 0.0, 0.9)) : 0;
  }

  const Creature& c_;
  const Rig& rig_;
  const Resolved& r_;
  const GaitOptions& o_;
  Bounce bounce_;
  int J_;
  std::vector<Quat> world_rot_;
  std::vector<Vec3> world_pos_;
};

// Lowers `lift` to a smooth curve that never exceeds it: a moving minimum over 3·`half` frames
// either side, then three moving means over `half` (a cubic B-spline's kernel, so the root's
// acceleration stays continuous; one mean left a velocity kink and a jerk spike at every step).
std::vector<double> smooth_below(const std::vector<double>& lift, int half) {
  const int n = static_cast<int>(lift.size());
  std::vector<double> out(n);
  for (int f = 0; f < n; ++f) {
    double m = lift[f];
    for (int k = std::max(0, f - 3 * half); k <= std::min(n - 1, f + 3 * half); ++k) m = std::min(m, lift[k]);
    out[f] = m;
  }
  for (int pass = 0; pass < 3; ++pass) out = moving_mean(out, half);
  return out;
}

// A squatting biped leans its trunk forward just enough to keep its centre of mass over its
// feet, away from heel and toe (bisection: more lean, further forward); once it sits, the lean
// becomes the seated one, the trunk over the knees (leaning back to 0.35 rad, the body rolled over
// its seat).
double balanced_trunk_lean(Poser& poser, const MassModel& mass, const Rig& rig, double t, const BodyPath& path,
                           const std::vector<FootState>& feet, std::vector<Quat>& local) {
  const double seat = smoothstep((sit_progress(t) - 0.6) / 0.4), seated_lean = 1.2;
  if (seat >= 1) return seated_lean;
  const double heading = path.heading_rad(t);
  const Vec3 forward(std::sin(heading), 0, std::cos(heading));
  double heel = 0, toe = 0;
  for (size_t i = 0; i < feet.size(); ++i) {
    heel += feet[i].ground.dot(forward) / feet.size();
    toe += (feet[i].ground + motion::rotate(rot_y(feet[i].yaw_rad), rig.toe_from_anchor[i])).dot(forward) / feet.size();
  }
  const double lo = heel + 0.25 * (toe - heel), hi = heel + 0.75 * (toe - heel);
  auto com_forward = [&](double lean) {
    poser.pose(poser.body(t, path, local, lean), local, feet, true);
    return poser.center_of_mass(mass).dot(forward);
  };
  const BodyPose natural = poser.body(t, path, local);
  double lean = natural.trunk_lean_rad;
  const double at = com_forward(lean);
  if (at < lo || at > hi) {
    const double goal = at < lo ? lo : hi;
    double a = 0, b = 1.4;
    for (int k = 0; k < 24; ++k) {
      const double mid = 0.5 * (a + b);
      (com_forward(mid) < goal ? a : b) = mid;
    }
    lean = 0.5 * (a + b);
  }
  // Balanced until the seat nearly touches the floor: leaning back earlier tips the body over backwards.
  return lerp(lean, seated_lean, smoothstep((seat - 0.8) / 0.2));
}

}  // namespace

GaitResult generate_gait(const Creature& c, const GaitOptions& o) {
  o.validate();
  const Resolved r = resolve(c, o);
  const GaitSpec& g = *r.spec;
  if (g.stepping && g.touchdown.size() != c.legs.size()) {
    throw Error("gait " + g.name + " has phases for " + std::to_string(g.touchdown.size()) + " legs, the creature has " +
                std::to_string(c.legs.size()));
  }
  const Rig rig = make_rig(c);
  const double pad = g.stepping ? 3 / r.stride_hz : 1;
  // A stop leaves a stride and a bit for the last feet to land on their final footholds.
  const BodyPath path(o, r.speed, g.stepping ? 0.3 + 1.2 / r.stride_hz : 0, -pad, o.seconds + pad);
  std::vector<FootTrack> tracks;
  for (size_t i = 0; i < c.legs.size(); ++i) {
    tracks.emplace_back(plan_stances(g, o, path, static_cast<int>(i), rig.neutral[i], r.stride_hz, r.duty, r.stride_m, r.leg_m),
                        r.step_height, o.seed, static_cast<int>(i));
  }
  const int frames = std::max(1, static_cast<int>(std::lround(o.seconds * o.fps)));
  const double dt = 1 / o.fps;
  GaitResult result;
  motion::Motion& m = result.motion;
  m = motion::rest_motion(c.skeleton, frames, dt);
  const int J = c.skeleton.joint_count();
  Poser poser(c, rig, r, o, g.bouncing ? Bounce(tracks, -pad, o.seconds + pad, 1 / r.stride_hz, r.duty) : Bounce());
  std::vector<Quat> local(J);
  std::vector<std::vector<FootState>> feet(frames, std::vector<FootState>(c.legs.size()));
  // Pass 1: body and feet per frame, and how far the body must sink so every foot stays in reach.
  // Sinking moves the shoulder blades (they follow the feet), so the check runs again on the
  // lowered body until nothing is out of reach.
  const bool balance = g.gait_class == GaitClass::Sit && c.plan.kind == BodyKind::Biped;
  const MassModel mass = mass_model(c);
  std::vector<double> lean(frames, kUnset), lowered(frames, 0.0), lift(frames);
  for (int f = 0; f < frames; ++f) {
    const double t = f * dt;
    for (size_t i = 0; i < tracks.size(); ++i) feet[f][i] = tracks[i].at(t);
    if (balance) lean[f] = balanced_trunk_lean(poser, mass, rig, t, path, feet[f], local);
  }
  const int half_window = std::max(1, static_cast<int>(std::lround(0.08 * o.fps)));
  for (int round = 0; round < 4; ++round) {
    bool sink = false;
    for (int f = 0; f < frames; ++f) {
      BodyPose body = poser.body(f * dt, path, local, lean[f]);
      body.root.y() += lowered[f];
      poser.pose(body, local, feet[f], false);
      lift[f] = std::min(0.0, poser.max_root_lift(feet[f]));
      sink = sink || lift[f] < -1e-6;
    }
    if (!sink) break;
    const std::vector<double> more = smooth_below(lift, half_window);
    for (int f = 0; f < frames; ++f) lowered[f] += more[f];
  }
  // Pass 2: the final pose with the legs solved.
  for (int f = 0; f < frames; ++f) {
    const double t = f * dt;
    BodyPose body = poser.body(t, path, local, lean[f]);
    body.root.y() += lowered[f];
    if (!poser.pose(body, local, feet[f], true)) ++result.summary.unreachable_frames;
    m.translation(f, 0) = body.root;
    for (int j = 0; j < J; ++j) m.rotation(f, j) = local[j];
  }
  GaitSummary& s = result.summary;
  s.creature = c.plan.name;
  s.gait = g.name;
  s.gait_class = g.gait_class;
  s.leg_length_m = r.leg_m;
  s.froude = r.froude;
  s.speed_m_s = r.speed;
  s.stride_hz = g.stepping ? r.stride_hz : 0;
  s.duty_factor = r.duty;
  s.step_height_m = r.step_height;
  s.phase = o.phase;
  s.seconds = frames * dt;
  s.fps = o.fps;
  s.yaw_rate_rad_s = o.yaw_rate_rad_s;
  s.touchdown = g.touchdown;
  for (const FootTrack& track : tracks) {
    std::vector<std::pair<double, double>> stances;
    for (const Stance& st : track.stances()) {
      const double on = std::max(0.0, st.on_s), off = std::min(s.seconds, st.off_s);
      if (off > on) stances.push_back({on, off});
    }
    s.stances_s.push_back(stances);
  }
  return result;
}

}  // namespace puppetry::models
