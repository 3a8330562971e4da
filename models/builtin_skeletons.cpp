#include "models/builtin_skeletons.h"

#include "motion/error.h"

namespace puppetry::models {

namespace {

using motion::Channel;
using motion::Vec3;

// Appends joints with ZXY rotation channels (the root also gets positions).
struct SkeletonBuilder {
  motion::Skeleton skeleton;
  int add(const std::string& name, int parent, Vec3 offset) {
    static const std::vector<Channel> rot = {Channel::Zrotation, Channel::Xrotation, Channel::Yrotation};
    static const std::vector<Channel> root = {Channel::Xposition, Channel::Yposition, Channel::Zposition,
                                              Channel::Zrotation, Channel::Xrotation, Channel::Yrotation};
    skeleton.joints.push_back({name, parent, offset, parent < 0 ? root : rot});
    return skeleton.joint_count() - 1;
  }
  void end(int joint, Vec3 offset) { skeleton.end_sites.push_back({joint, offset}); }
};

// x for the left side (+X is the creature's left when it faces +Z with Y up).
double side_x(int side) { return side == 0 ? 1.0 : -1.0; }
std::string side_prefix(int side) { return side == 0 ? "Left" : "Right"; }

}  // namespace

motion::Skeleton human_skeleton() {
  SkeletonBuilder b;
  const int hips = b.add("Hips", -1, Vec3(0, 0.96, 0));
  const int spine = b.add("Spine", hips, Vec3(0, 0.10, 0));
  const int spine1 = b.add("Spine1", spine, Vec3(0, 0.12, 0));
  const int spine2 = b.add("Spine2", spine1, Vec3(0, 0.12, 0));
  const int neck = b.add("Neck", spine2, Vec3(0, 0.16, 0.0));
  const int head = b.add("Head", neck, Vec3(0, 0.10, 0.01));
  b.end(head, Vec3(0, 0.19, 0));
  for (int side = 0; side < 2; ++side) {
    const double x = side_x(side);
    const std::string p = side_prefix(side);
    const int shoulder = b.add(p + "Shoulder", spine2, Vec3(x * 0.04, 0.12, 0));
    const int arm = b.add(p + "Arm", shoulder, Vec3(x * 0.15, 0.0, 0));
    const int fore = b.add(p + "ForeArm", arm, Vec3(x * 0.01, -0.29, 0));
    const int hand = b.add(p + "Hand", fore, Vec3(0, -0.26, 0.01));
    b.end(hand, Vec3(0, -0.17, 0));
  }
  for (int side = 0; side < 2; ++side) {
    const double x = side_x(side);
    const std::string p = side_prefix(side);
    const int up = b.add(p + "UpLeg", hips, Vec3(x * 0.09, -0.06, 0));
    // The ankle sits a few centimetres behind the hip, so standing weight falls over the foot.
    const int leg = b.add(p + "Leg", up, Vec3(0, -0.42, 0.0));
    const int foot = b.add(p + "Foot", leg, Vec3(0, -0.40, -0.04));
    const int toe = b.add(p + "ToeBase", foot, Vec3(0, -0.06, 0.13));
    b.end(toe, Vec3(0, -0.02, 0.06));
  }
  return b.skeleton;
}

motion::Skeleton dog_skeleton() {
  SkeletonBuilder b;
  const int hips = b.add("Hips", -1, Vec3(0, 0.46, 0));
  const int spine = b.add("Spine", hips, Vec3(0, 0.02, 0.17));
  const int spine1 = b.add("Spine1", spine, Vec3(0, 0.03, 0.20));
  const int neck = b.add("Neck", spine1, Vec3(0, 0.06, 0.10));
  const int head = b.add("Head", neck, Vec3(0, 0.12, 0.08));
  b.end(head, Vec3(0, -0.02, 0.18));
  // Forelimb: scapula, humerus, radius, metacarpus; the elbow points back.
  for (int side = 0; side < 2; ++side) {
    const double x = side_x(side);
    const std::string p = side_prefix(side);
    const int shoulder = b.add(p + "Shoulder", spine1, Vec3(x * 0.06, 0.03, 0.02));
    const int arm = b.add(p + "Arm", shoulder, Vec3(0, -0.09, 0.05));
    const int fore = b.add(p + "ForeArm", arm, Vec3(0, -0.13, -0.08));
    const int hand = b.add(p + "Hand", fore, Vec3(0, -0.19, 0.0));
    b.end(hand, Vec3(0, -0.13, 0.03));
  }
  // Hindlimb: femur, tibia, metatarsus; the metatarsus parallel to the femur at rest (pantograph).
  for (int side = 0; side < 2; ++side) {
    const double x = side_x(side);
    const std::string p = side_prefix(side);
    const int up = b.add(p + "UpLeg", hips, Vec3(x * 0.07, -0.06, -0.04));
    const int leg = b.add(p + "Leg", up, Vec3(0, -0.1445, 0.0896));
    const int foot = b.add(p + "Foot", leg, Vec3(0, -0.1577, -0.1058));
    b.end(foot, Vec3(0, -0.0978, 0.0606));
  }
  const int tail = b.add("Tail", hips, Vec3(0, 0.02, -0.08));
  const int tail1 = b.add("Tail1", tail, Vec3(0, -0.02, -0.14));
  b.end(tail1, Vec3(0, -0.04, -0.14));
  return b.skeleton;
}

motion::Skeleton hexapod_skeleton() {
  SkeletonBuilder b;
  const int thorax = b.add("Thorax", -1, Vec3(0, 0.10, 0));
  const int head = b.add("Head", thorax, Vec3(0, 0.01, 0.10));
  b.end(head, Vec3(0, 0, 0.04));
  // Legs front to back; the coxa points outward and splays toward its end of the body.
  const char* rows[] = {"Front", "Middle", "Hind"};
  const double attach_z[] = {0.07, 0.0, -0.07}, splay[] = {0.5, 0.0, -0.5};
  for (int row = 0; row < 3; ++row) {
    for (int side = 0; side < 2; ++side) {
      const double x = side_x(side);
      const std::string p = side_prefix(side) + rows[row];
      const Vec3 out(x * std::cos(splay[row]), 0, std::sin(splay[row]));  // unit, horizontal
      const int coxa = b.add(p + "Coxa", thorax, Vec3(x * 0.05, 0, attach_z[row]));
      const int femur = b.add(p + "Femur", coxa, 0.03 * out);
      const int tibia = b.add(p + "Tibia", femur, 0.06 * out + Vec3(0, 0.035, 0));
      b.end(tibia, 0.05 * out + Vec3(0, -0.135, 0));
    }
  }
  return b.skeleton;
}

motion::Skeleton builtin_skeleton(const std::string& name) {
  if (name == "builtin:human") return human_skeleton();
  if (name == "builtin:dog") return dog_skeleton();
  if (name == "builtin:hexapod") return hexapod_skeleton();
  throw motion::Error("unknown built-in skeleton '" + name + "' (builtin:human, builtin:dog, builtin:hexapod)");
}

}  // namespace puppetry::models
