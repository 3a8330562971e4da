#include "motion/sample.h"

#include <cmath>

namespace puppetry::motion {

namespace {

constexpr double kThigh = 0.45, kShin = 0.43, kAnkle = 0.08, kPelvis = 0.90;

Skeleton walker_skeleton() {
  const std::vector<Channel> rot = {Channel::Zrotation, Channel::Xrotation, Channel::Yrotation};
  const std::vector<Channel> root = {Channel::Xposition, Channel::Yposition, Channel::Zposition,
                                     Channel::Zrotation, Channel::Xrotation, Channel::Yrotation};
  Skeleton s;
  auto add = [&](const char* name, int parent, Vec3 offset) {
    s.joints.push_back({name, parent, offset, parent < 0 ? root : rot});
    return s.joint_count() - 1;
  };
  const int hips = add("Hips", -1, Vec3(0, kPelvis, 0));
  const int spine = add("Spine", hips, Vec3(0, 0.10, 0));
  const int chest = add("Chest", spine, Vec3(0, 0.25, 0));
  const int neck = add("Neck", chest, Vec3(0, 0.20, 0));
  const int head = add("Head", neck, Vec3(0, 0.10, 0));
  s.end_sites.push_back({head, Vec3(0, 0.15, 0)});
  for (int side = 0; side < 2; ++side) {
    const double x = side == 0 ? 1 : -1;
    const std::string p = side == 0 ? "Left" : "Right";
    const int shoulder = add((p + "Shoulder").c_str(), chest, Vec3(x * 0.05, 0.17, 0));
    const int arm = add((p + "Arm").c_str(), shoulder, Vec3(x * 0.13, 0, 0));
    const int fore = add((p + "ForeArm").c_str(), arm, Vec3(0, -0.28, 0));
    const int hand = add((p + "Hand").c_str(), fore, Vec3(0, -0.25, 0));
    s.end_sites.push_back({hand, Vec3(0, -0.08, 0)});
  }
  for (int side = 0; side < 2; ++side) {
    const double x = side == 0 ? 1 : -1;
    const std::string p = side == 0 ? "Left" : "Right";
    const int up = add((p + "UpLeg").c_str(), hips, Vec3(x * 0.09, -0.06, 0));
    const int leg = add((p + "Leg").c_str(), up, Vec3(0, -kThigh, 0));
    const int foot = add((p + "Foot").c_str(), leg, Vec3(0, -kShin, 0));
    const int toe = add((p + "Toe").c_str(), foot, Vec3(0, -kAnkle, 0.12));
    s.end_sites.push_back({toe, Vec3(0, 0, 0.06)});
  }
  return s;
}

double smoothstep(double s) { return s * s * (3 - 2 * s); }

}  // namespace

Motion sample_walk(const SampleWalkOptions& o) {
  Skeleton skel = walker_skeleton();
  const int frames = std::max(1, static_cast<int>(std::lround(o.seconds * o.fps)));
  Motion m = rest_motion(skel, frames, 1 / o.fps);
  const double stride_m = o.speed_m_s / o.stride_hz;
  const int left_up = skel.find("LeftUpLeg"), right_up = skel.find("RightUpLeg");
  const int left_arm = skel.find("LeftArm"), right_arm = skel.find("RightArm");
  const int chest = skel.find("Chest"), neck = skel.find("Neck");
  for (int f = 0; f < frames; ++f) {
    const double t = f / o.fps;
    const double cycle = o.stride_hz * t;
    const double pelvis_y = kPelvis - 0.015 + 0.015 * std::cos(4 * kPi * cycle);  // bobs twice per stride
    m.translation(f, 0) = Vec3(0, pelvis_y, o.speed_m_s * t);
    for (int side = 0; side < 2; ++side) {
      const double offset = side == 0 ? 0.0 : 0.5;
      const double phase = cycle + offset;
      const double n = std::floor(phase), p = phase - n;
      // Planted at the spot under the hip at mid-stance; between plantings, an arc one stride on.
      double z = (n + o.duty_factor / 2 - offset) * stride_m, lift = 0;
      if (p >= o.duty_factor) {
        const double s = (p - o.duty_factor) / (1 - o.duty_factor);
        z += stride_m * smoothstep(s);
        lift = 0.08 * std::sin(kPi * s);
      }
      // Two-bone IK in the sagittal plane (z forward, y up); the knee bends forward.
      const int up = side == 0 ? left_up : right_up;
      const double hip_y = pelvis_y + skel.joints[up].offset.y(), hip_z = o.speed_m_s * t;
      const double dz = z - hip_z, dy = (kAnkle + lift) - hip_y;
      const double reach = std::min(std::hypot(dz, dy), (kThigh + kShin) * 0.999);
      const double knee_inner = std::acos(std::clamp((kThigh * kThigh + kShin * kShin - reach * reach) / (2 * kThigh * kShin), -1.0, 1.0));
      const double thigh_off = std::acos(std::clamp((kThigh * kThigh + reach * reach - kShin * kShin) / (2 * kThigh * reach), -1.0, 1.0));
      // Rotation about +X by a turns "down" (0,-1,0) to (0,-cos a,-sin a): positive a swings backward.
      const double target = std::atan2(-dz, -dy);
      const double thigh = target - thigh_off, knee = kPi - knee_inner;
      m.rotation(f, up) = from_angle_axis(thigh, Vec3::UnitX());
      m.rotation(f, up + 1) = from_angle_axis(knee, Vec3::UnitX());
      m.rotation(f, up + 2) = from_angle_axis(-(thigh + knee), Vec3::UnitX());  // foot stays level
      // The arm on this side swings with the opposite leg.
      const int arm = side == 0 ? left_arm : right_arm;
      m.rotation(f, arm) = from_angle_axis(0.35 * std::sin(2 * kPi * (phase + 0.5 - o.duty_factor / 2)), Vec3::UnitX());
      m.rotation(f, arm + 1) = from_angle_axis(-0.25, Vec3::UnitX());
    }
    const double sway = 0.04 * std::sin(2 * kPi * cycle);
    m.rotation(f, 0) = from_angle_axis(sway, Vec3::UnitY());
    m.rotation(f, chest) = from_angle_axis(-2 * sway, Vec3::UnitY());
    m.rotation(f, neck) = from_angle_axis(sway, Vec3::UnitY());  // head keeps looking ahead
  }
  return m;
}

}  // namespace puppetry::motion
