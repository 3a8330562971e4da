#include "models/leg_ik.h"

#include <algorithm>
#include <cmath>

namespace puppetry::models {

namespace {

Vec3 perpendicular_part(const Vec3& v, const Vec3& unit_axis) { return v - v.dot(unit_axis) * unit_axis; }

// Any unit vector perpendicular to `u`.
Vec3 any_perpendicular(const Vec3& u) {
  const Vec3 trial = std::abs(u.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  return u.cross(trial).normalized();
}

// Unit normal of the plane through `dir` and `hint`; stable when they are nearly parallel.
Vec3 plane_normal(const Vec3& dir, const Vec3& hint) {
  const Vec3 n = dir.cross(hint);
  return n.norm() > 1e-9 ? n.normalized() : any_perpendicular(dir);
}

// The direction the middle joint bends toward, for a leg whose hip-to-foot direction is `e`.
// Forward and backward knees bend within the body's sagittal plane, square to the leg, so the
// hint never lines up with the leg however far it reaches or folds (standing: forward; sitting
// with the foot out in front: up). Insect knees bend up.
Vec3 bend_hint(Bend bend, const Quat& body, const Vec3& e) {
  if (bend == Bend::Up) return motion::rotate(body, Vec3::UnitY());
  const Vec3 lateral = motion::rotate(body, Vec3::UnitX());
  const Vec3 forward_of_leg = e.cross(lateral);
  return bend == Bend::Forward ? forward_of_leg : Vec3(-forward_of_leg);
}

Quat local_from(const Quat& parent_world, const Quat& world) { return motion::mul(motion::conjugate(parent_world), world); }

}  // namespace

TwoBoneSolution solve_two_bone(const Vec3& root, const Vec3& target, double a, double b, const Vec3& bend_hint,
                               double max_extension) {
  TwoBoneSolution s;
  const Vec3 d = target - root;
  const double want = d.norm();
  const Vec3 e = want > 1e-12 ? Vec3(d / want) : Vec3(-Vec3::UnitY());
  const double lo = std::abs(a - b) * 1.0001 + 1e-9, hi = (a + b) * max_extension;
  const double dist = std::clamp(want, lo, hi);
  s.reached = std::abs(dist - want) < 1e-9;
  const double cos_root = std::clamp((a * a + dist * dist - b * b) / (2 * a * dist), -1.0, 1.0);
  Vec3 up = perpendicular_part(bend_hint, e);
  up = up.norm() > 1e-9 ? Vec3(up.normalized()) : any_perpendicular(e);
  s.knee = root + a * (cos_root * e + std::sqrt(1 - cos_root * cos_root) * up);
  s.end = root + dist * e;
  return s;
}

Quat aim(const Vec3& rest_dir, const Vec3& rest_normal, const Vec3& dir, const Vec3& normal) {
  auto frame = [](const Vec3& d, const Vec3& n) {
    const Vec3 x = d.normalized();
    Vec3 y = perpendicular_part(n, x);
    y = y.norm() > 1e-9 ? Vec3(y.normalized()) : any_perpendicular(x);
    motion::Mat3 m;
    m.col(0) = x;
    m.col(1) = y;
    m.col(2) = x.cross(y);
    return m;
  };
  return motion::from_matrix(frame(dir, normal) * frame(rest_dir, rest_normal).transpose());
}

LegRig make_leg_rig(const Creature& c, int leg) {
  const motion::Skeleton& s = c.skeleton;
  const Creature::Leg& l = c.legs[leg];
  LegRig r;
  r.ik = c.plan.legs[leg].ik;
  r.joints = l.joints;
  r.bend = c.plan.legs[leg].bend;
  r.max_extension = c.plan.legs[leg].max_extension;
  r.bone[0] = s.joints[l.joints[1]].offset;
  r.bone[1] = s.joints[l.joints[2]].offset;
  if (r.ik != LegIk::TwoBone) {
    r.bone[2] = l.tip < s.joint_count() ? s.joints[l.tip].offset : s.end_sites[l.tip - s.joint_count()].offset;
  }
  r.rest_tip_from_hip = r.bone[0] + r.bone[1] + r.bone[2];
  return r;
}

LegSolveOutput solve_leg(const LegRig& r, const LegSolveInput& in) {
  LegSolveOutput out;
  const double a = r.bone[0].norm(), b = r.bone[1].norm(), c = r.bone[2].norm();
  if (r.ik == LegIk::Coxa) {
    // The coxa turns about the body's up axis so its end lines up with the foot, then femur and
    // tibia solve as a two-bone chain from the coxa's end.
    const Vec3 up = motion::rotate(in.body_world, Vec3::UnitY());
    const Vec3 rest_out = perpendicular_part(motion::rotate(in.body_world, r.bone[0]), up);
    const Vec3 want_out = perpendicular_part(in.target - in.hip, up);
    double yaw = 0;
    if (rest_out.norm() > 1e-9 && want_out.norm() > 1e-9) {
      yaw = std::atan2(rest_out.cross(want_out).dot(up), rest_out.dot(want_out));
    }
    const Quat coxa_world = motion::mul(motion::from_angle_axis(yaw, up), in.body_world);
    const Vec3 femur_pos = in.hip + motion::rotate(coxa_world, r.bone[0]);
    const Vec3 hint = bend_hint(r.bend, in.body_world, (in.target - femur_pos).normalized());
    const TwoBoneSolution s = solve_two_bone(femur_pos, in.target, b, c, hint, r.max_extension);
    const Vec3 rest_e = (r.bone[1] + r.bone[2]).normalized();
    const Vec3 n0 = plane_normal(rest_e, bend_hint(r.bend, Quat{}, rest_e));
    const Vec3 n = plane_normal((s.end - femur_pos).normalized(), hint);
    const Quat femur_world = aim(r.bone[1], n0, s.knee - femur_pos, n);
    const Quat tibia_world = aim(r.bone[2], n0, s.end - s.knee, n);
    out.local = {local_from(in.parent_world, coxa_world), local_from(coxa_world, femur_world),
                 local_from(femur_world, tibia_world)};
    out.tip = s.end;
    out.reached = s.reached;
    return out;
  }
  const Vec3 rest_e = r.rest_tip_from_hip.normalized();
  const Vec3 n0 = plane_normal(rest_e, bend_hint(r.bend, Quat{}, rest_e));
  const Vec3 hint = bend_hint(r.bend, in.body_world, (in.target - in.hip).normalized());
  if (r.ik == LegIk::TwoBone) {
    const TwoBoneSolution s = solve_two_bone(in.hip, in.target, a, b, hint, r.max_extension);
    const Vec3 n = plane_normal((s.end - in.hip).normalized(), hint);
    const Quat hip_world = aim(r.bone[0], n0, s.knee - in.hip, n);
    const Quat knee_world = aim(r.bone[1], n0, s.end - s.knee, n);
    out.local = {local_from(in.parent_world, hip_world), local_from(hip_world, knee_world),
                 local_from(knee_world, in.foot_world)};
    out.tip = s.end;
    out.reached = s.reached;
    return out;
  }
  // Pantograph: with the third segment parallel to the first, the leg is a two-bone chain of
  // lengths (a + c, b); a blend toward `distal_dir` lets the metatarsus lie down (sitting).
  const TwoBoneSolution v = solve_two_bone(in.hip, in.target, a + c, b, hint, r.max_extension);
  const Vec3 u = (v.knee - in.hip).normalized();
  Vec3 distal = u;
  Vec3 knee = in.hip + a * u, hock = knee + (v.end - v.knee);
  bool reached = v.reached;
  if (in.distal_blend > 0) {
    distal = ((1 - in.distal_blend) * u + in.distal_blend * in.distal_dir.normalized()).normalized();
    const TwoBoneSolution s = solve_two_bone(in.hip, in.target - c * distal, a, b, hint, r.max_extension);
    knee = s.knee;
    hock = s.end;
    reached = s.reached;
  }
  const Vec3 n = plane_normal((in.target - in.hip).normalized(), hint);
  const Quat hip_world = aim(r.bone[0], n0, knee - in.hip, n);
  const Quat knee_world = aim(r.bone[1], n0, hock - knee, n);
  const Quat hock_world = aim(r.bone[2], n0, distal, n);
  out.local = {local_from(in.parent_world, hip_world), local_from(hip_world, knee_world),
               local_from(knee_world, hock_world)};
  out.tip = hock + c * distal;
  out.reached = reached;
  return out;
}

}  // namespace puppetry::models
