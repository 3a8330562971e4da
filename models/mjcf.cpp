#include "models/mjcf.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "motion/error.h"
#include "motion/file_io.h"
#include "motion/fk.h"

namespace puppetry::models {

using motion::kPi;
using motion::Quat;
using motion::Vec3;

// Y-up facing +Z to Z-up facing +X: x→y, y→z, z→x (a rotation, so it applies to axes as well).
Vec3 to_mujoco(const Vec3& v) { return Vec3(v.z(), v.x(), v.y()); }
Vec3 from_mujoco(const Vec3& v) { return Vec3(v.y(), v.z(), v.x()); }
Quat to_mujoco(const Quat& q) {
  const Vec3 axis = to_mujoco(Vec3(q.x, q.y, q.z));
  return {q.w, axis.x(), axis.y(), axis.z()};
}

namespace {

constexpr double kGravity = 9.81;
constexpr double kFloorClearance_m = 0.002;  // geoms other than soles start this far above the floor

int owner_of(const motion::Skeleton& s, int point) {
  return point < s.joint_count() ? point : s.end_sites[point - s.joint_count()].parent;
}

// One collision shape in its body's frame (Y-up, rest orientation = world).
struct Geom {
  int body = 0;
  bool sphere = false;
  Vec3 a = Vec3::Zero(), b = Vec3::Zero();  // capsule axis ends (sphere: centre in a)
  double radius_m = 0;
  bool sole = false;
  double half_width_m = 0;  // > 0: a flat sole as a box this wide either side of its axis (a capsule can roll sideways)
  Vec3 up = Vec3::UnitY();  // a sole's: the normal of the floor it stands flat on
  double volume_m3() const {
    const double ball = 4.0 / 3.0 * kPi * radius_m * radius_m * radius_m;
    return sphere ? ball : ball + kPi * radius_m * radius_m * (b - a).norm();
  }
  Vec3 centre() const { return sphere ? a : Vec3(0.5 * (a + b)); }
};

// Capsules along the bones, shortened so they neither poke past the joints nor touch the floor
// at rest; a sole under each foot (a flat one from heel to toe, or a paw sphere).
std::vector<Geom> build_geometry(const BodySpec& spec, std::vector<int>* sole_owner, double sole_half_width = 0) {
  const motion::Skeleton& s = spec.skeleton;
  const std::vector<Vec3> rest = s.rest_positions();
  std::vector<Geom> geoms;
  for (int j = 0; j < s.joint_count(); ++j) {
    const double r = spec.radius_m[j];
    std::vector<Vec3> bones;
    for (int k : s.children(j)) bones.push_back(s.joints[k].offset);
    for (int e : s.end_sites_of(j)) bones.push_back(s.end_sites[e].offset);
    bool any = false;
    for (const Vec3& bone : bones) {
      // The whole bone, joint to joint: neighbours overlap at the joints (and do not collide).
      const double length = bone.norm();
      if (length < 1e-3) continue;
      const Vec3 dir = bone / length;
      double t0 = 0, t1 = length;
      // Keep the capsule above the floor at rest: shorten whichever end is too low.
      const double floor_y = r + kFloorClearance_m - rest[j].y();
      auto y_at = [&](double t) { return t * dir.y(); };
      if (y_at(t1) < floor_y && dir.y() < 0) t1 = std::max(t0, floor_y / dir.y());
      if (y_at(t0) < floor_y && dir.y() > 0) t0 = std::min(t1, floor_y / dir.y());
      if (y_at(t0) < floor_y || y_at(t1) < floor_y || t1 - t0 < 1e-4) continue;
      geoms.push_back({j, false, t0 * dir, t1 * dir, r, false});
      any = true;
    }
    // A body without a bone of its own still needs mass: a sphere at the joint, kept clear of
    // the floor, or made too small to matter.
    if (!any) geoms.push_back({j, true, Vec3::Zero(), Vec3::Zero(), std::min(r, std::max(0.002, rest[j].y() - kFloorClearance_m)), false});
  }
  const size_t bone_geoms = geoms.size();
  for (size_t i = 0; i < spec.feet.size(); ++i) {
    const int foot = spec.feet[i];
    int low = foot;
    for (int p : s.subtree_points(foot)) low = rest[p].y() < rest[low].y() ? p : low;
    const double r = std::max(0.005, spec.radius_m[owner_of(s, low)]);
    const Vec3 toe = rest[low];
    // A flat sole's ends in the foot's frame, the floor it lies on and its length; none for a paw.
    struct Flat {
      Vec3 a, b, up;
      double length_m;
    };
    std::optional<Flat> flat;
    if (spec.flat_feet[i] && i < spec.sole_up.size() && spec.sole_up[i].norm() > 0.5) {
      // Square to the floor the foot stands flat on: heel under the foot joint, toe at the lowest point.
      const Vec3 up = spec.sole_up[i].normalized();
      int lowest = foot;
      for (int p : s.subtree_points(foot)) lowest = up.dot(rest[p]) < up.dot(rest[lowest]) ? p : lowest;
      const Vec3 tip = rest[lowest] - rest[foot], heel = up.dot(tip) * up;
      if ((tip - heel).norm() > 0.01) flat = Flat{heel + r * up, tip + r * up, up, (tip - heel).norm() + 2 * r};
    } else if (spec.flat_feet[i] && Vec3(toe.x() - rest[foot].x(), 0, toe.z() - rest[foot].z()).norm() > 0.01) {
      // Heel under the foot joint, toe at the lowest point, resting on the rest pose's floor.
      const Vec3 heel(rest[foot].x(), 0, rest[foot].z());
      flat = Flat{heel + Vec3(0, r, 0) - rest[foot], Vec3(toe.x(), r, toe.z()) - rest[foot], Vec3::UnitY(), (toe - heel).norm() + 2 * r};
    }
    if (flat) {
      geoms.push_back({foot, false, flat->a, flat->b, r, true});
      geoms.back().up = flat->up;
      geoms.back().half_width_m = sole_half_width > 0 ? std::max(r, sole_half_width * flat->length_m) : 0;
      sole_owner->push_back(foot);
    } else {
      const int owner = owner_of(s, low);
      geoms.push_back({owner, true, Vec3(toe.x(), r, toe.z()) - rest[owner], Vec3::Zero(), r, true});
      sole_owner->push_back(owner);
    }
  }
  // Bone capsules stop short of the soles, so where a foot meets the ground only its sole does
  // (a tilted metatarsus would otherwise dip its end into the floor).
  for (size_t g = 0; g < bone_geoms; ++g) {
    Geom& bone = geoms[g];
    if (bone.sphere) continue;
    for (size_t k = bone_geoms; k < geoms.size(); ++k) {
      const Geom& sole = geoms[k];
      const Vec3 centre = rest[sole.body] + sole.centre();
      const Vec3 end = rest[bone.body] + bone.b, dir = (bone.b - bone.a).normalized();
      const double keep = bone.radius_m + sole.radius_m + 0.01 - (end - centre).norm();
      if (keep > 0) bone.b -= std::min(keep, 0.9 * (bone.b - bone.a).norm()) * dir;
    }
    if ((bone.b - bone.a).norm() < 0.002) bone.sphere = true;  // too short to be a capsule
  }
  return geoms;
}

// Closest distance between segments [p0, p1] and [q0, q1].
double segment_distance(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1) {
  const Vec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.dot(d1), e = d2.dot(d2), f = d2.dot(r);
  double s = 0, t = 0;
  if (a < 1e-12 && e < 1e-12) return r.norm();
  if (a < 1e-12) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e < 1e-12) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > 1e-12 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0;
      t = (b * s + f) / e;
      if (t < 0) t = 0, s = std::clamp(-c / a, 0.0, 1.0);
      else if (t > 1) t = 1, s = std::clamp((b - c) / a, 0.0, 1.0);
    }
  }
  return ((p0 + s * d1) - (q0 + t * d2)).norm();
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", std::abs(v) < 1e-12 ? 0.0 : v);
  return buf;
}
std::string vec(const Vec3& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }

int graph_distance(const motion::Skeleton& s, int a, int b) {
  std::vector<int> up_a, up_b;
  for (int j = a; j >= 0; j = s.joints[j].parent) up_a.push_back(j);
  for (int j = b; j >= 0; j = s.joints[j].parent) up_b.push_back(j);
  for (size_t i = 0; i < up_a.size(); ++i) {
    const auto it = std::find(up_b.begin(), up_b.end(), up_a[i]);
    if (it != up_b.end()) return static_cast<int>(i + (it - up_b.begin()));
  }
  return 1 << 20;
}

}  // namespace

BodySpec body_spec(const Creature& c) {
  BodySpec spec;
  spec.name = c.plan.name;
  spec.skeleton = c.skeleton;
  spec.mass_kg = c.plan.mass_kg;
  spec.limits = c.plan.limits;
  for (const motion::Joint& j : c.skeleton.joints) spec.radius_m.push_back(c.plan.segment_radius_m(j.name));
  for (size_t i = 0; i < c.legs.size(); ++i) {
    const bool two_bone = c.plan.legs[i].ik == LegIk::TwoBone;
    // A two-bone leg stands on what hangs below its ankle; other legs on their tip.
    spec.feet.push_back(two_bone ? c.legs[i].joints[2] : owner_of(c.skeleton, c.legs[i].tip));
    spec.flat_feet.push_back(two_bone && c.plan.kind == BodyKind::Biped);
  }
  return spec;
}

std::vector<Vec3> stance_sole_up(const BodySpec& spec, const motion::Motion& clip, const motion::ContactLabels& labels) {
  if (labels.feet.size() != spec.feet.size() || labels.frames != clip.frame_count()) {
    throw motion::Error("stance_sole_up: labels for " + std::to_string(labels.feet.size()) + " feet and " + std::to_string(labels.frames) +
                        " frames, the body has " + std::to_string(spec.feet.size()) + " feet and the clip " + std::to_string(clip.frame_count()) + " frames");
  }
  const motion::Poses poses = motion::forward_kinematics(clip);
  std::vector<Vec3> ups;
  for (size_t i = 0; i < spec.feet.size(); ++i) {
    const int foot = spec.feet[i];
    const std::vector<int> points = spec.skeleton.subtree_points(foot);
    std::vector<std::pair<double, int>> stance;  // (foot joint's height + lowest point's, frame)
    for (int f = 0; f < clip.frame_count(); ++f) {
      if (!labels.in_contact(static_cast<int>(i), f)) continue;
      double low = poses.position(f, foot).y();
      for (int p : points) low = std::min(low, poses.position(f, p).y());
      stance.emplace_back(poses.position(f, foot).y() + low, f);
    }
    Vec3 up = Vec3::Zero();
    std::sort(stance.begin(), stance.end());
    const size_t flattest = stance.empty() ? 0 : std::max<size_t>(1, stance.size() / 5);
    // The foot's world rotation turns its rest frame into the world: the world's up seen from the foot.
    for (size_t k = 0; k < flattest; ++k) up += motion::rotate(motion::conjugate(poses.rotation(stance[k].second, foot)), Vec3::UnitY());
    ups.push_back(up.norm() > 1e-9 ? Vec3(up.normalized()) : Vec3::UnitY());
  }
  return ups;
}

BodySpec body_spec(const motion::Skeleton& s, const motion::Roles& roles, double density) {
  BodySpec spec;
  spec.name = "creature";
  spec.skeleton = s;
  const std::vector<int> feet = roles.feet();
  for (int foot : feet) {
    // Like the contact labels: a short toe segment stands on the foot above it.
    const int parent = s.joints[foot].parent;
    const bool toe = parent > 0 && s.bone_length(foot) < 0.3 * motion::limb_length(s, foot);
    spec.feet.push_back(toe ? parent : foot);
    spec.flat_feet.push_back(feet.size() == 2);
  }
  // Radii in proportion to the legs: quadrupeds carry a thick trunk, bipeds a slimmer one; limbs
  // scale with their bones; head and neck half the trunk, tails thin.
  const double leg = std::max(0.05, motion::leg_length(s, roles));
  const double trunk = (feet.size() == 4 ? 0.28 : feet.size() == 2 ? 0.13 : 0.2) * leg;
  enum Part { kTrunk, kLimb, kHead, kTail };
  std::vector<Part> part(s.joint_count(), kTrunk);
  for (const motion::Effector& e : roles.effectors) {
    const Part p = e.role == motion::Role::Head ? kHead : e.role == motion::Role::Tail ? kTail : kLimb;
    for (int j : s.limb_chain(e.joint)) part[j] = p;
    for (int j : s.subtree_points(e.joint)) {
      if (j < s.joint_count()) part[j] = p;
    }
  }
  for (int j = 0; j < s.joint_count(); ++j) {
    double longest = 0;
    for (int k : s.children(j)) longest = std::max(longest, s.bone_length(k));
    for (int e : s.end_sites_of(j)) longest = std::max(longest, s.end_sites[e].offset.norm());
    const double limb = std::clamp(0.14 * longest, 0.02 * leg, 0.1 * leg);
    spec.radius_m.push_back(part[j] == kTrunk ? trunk : part[j] == kHead ? 0.5 * trunk : part[j] == kTail ? 0.05 * leg : limb);
  }
  std::vector<int> owners;
  double volume = 0;
  for (const Geom& g : build_geometry(spec, &owners)) volume += g.volume_m3();
  spec.mass_kg = density * volume;
  return spec;
}

MjcfModel make_mjcf(const BodySpec& spec, const MjcfOptions& o) {
  const motion::Skeleton& s = spec.skeleton;
  const int J = s.joint_count();
  if (static_cast<int>(spec.radius_m.size()) != J) throw motion::Error("body spec: one radius per joint is needed");
  if (!(spec.mass_kg > 0)) throw motion::Error("body spec: the mass must be positive");
  std::vector<int> sole_owner;
  const std::vector<Geom> geoms = build_geometry(spec, &sole_owner, o.box_soles ? o.sole_half_width : 0);
  double volume = 0;
  for (const Geom& g : geoms) volume += g.volume_m3();
  const double density = spec.mass_kg / volume;
  const std::vector<Vec3> rest = s.rest_positions();

  // Subtree mass and centre (rest pose) for the PD gains.
  std::vector<double> mass(J, 0);
  std::vector<Vec3> moment(J, Vec3::Zero());
  for (const Geom& g : geoms) {
    mass[g.body] += density * g.volume_m3();
    moment[g.body] += density * g.volume_m3() * (rest[g.body] + g.centre());
  }
  for (int j = J - 1; j > 0; --j) {
    mass[s.joints[j].parent] += mass[j];
    moment[s.joints[j].parent] += moment[j];
  }

  // Joints that carry the body: from each foot up to the root.
  std::vector<bool> on_leg(J, false);
  for (int foot : spec.feet) {
    for (int j = foot; j > 0; j = s.joints[j].parent) on_leg[j] = true;
  }
  MjcfModel model;
  model.mass_kg = spec.mass_kg;
  std::string body_xml, actuators;
  std::vector<std::string> names(J);
  for (int j = 0; j < J; ++j) names[j] = motion::xml_escape(s.joints[j].name);
  model.bodies = std::vector<std::string>(names.begin(), names.end());
  // Bodies in joint order (parents first); children nest, so emit depth-first.
  std::vector<std::vector<int>> kids(J);
  for (int j = 1; j < J; ++j) kids[s.joints[j].parent].push_back(j);
  struct Frame {
    int joint;
    size_t next_child;
    int depth;
  };
  std::vector<Frame> stack = {{0, 0, 2}};
  auto indent = [](int depth) { return std::string(2 * depth, ' '); };
  auto open_body = [&](int j, int depth) {
    const std::string in = indent(depth);
    const Vec3 pos = j == 0 ? rest[0] : s.joints[j].offset;
    body_xml += in + "<body name=\"" + names[j] + "\" pos=\"" + vec(to_mujoco(pos)) + "\">\n";
    if (j == 0) {
      body_xml += in + "  <freejoint name=\"root\"/>\n";
    } else {
      const motion::EulerOrder order = s.joints[j].rotation_order();
      // Stiff enough to hold the subtree against gravity with a few degrees of sag, and, on a
      // leg, its share of the body's weight at the leg's length; critically damped; the
      // armature keeps stiff joints on light segments stable at the time step.
      const Vec3 com = moment[j] / std::max(mass[j], 1e-9) - rest[j];
      const double lever = std::max(com.norm(), 0.05 * std::max(0.1, rest[0].y()));
      const double load = on_leg[j] ? std::max(mass[j] * lever, 0.5 * spec.mass_kg * rest[0].y() / spec.feet.size() * 0.5)
                                    : mass[j] * lever;
      const double kp = std::max(1.0, o.stiffness * kGravity * load);
      const double armature = std::max(1e-4 * spec.mass_kg * rest[0].y() * rest[0].y(), kp * 4 * o.timestep_s * o.timestep_s);
      const double inertia = mass[j] * (lever * lever + spec.radius_m[j] * spec.radius_m[j]) + armature;
      const double kv = 2 * o.damping_ratio * std::sqrt(kp * inertia);
      int rotations = 0;
      for (motion::Channel ch : s.joints[j].channels) rotations += ch >= motion::Channel::Xrotation;
      for (int k = 0; k < rotations; ++k) {
        const int axis = order.axes[k];
        const char* axis_name = axis == 0 ? "x" : axis == 1 ? "y" : "z";
        MjcfHinge h{j, axis, k, names[j] + "_r" + axis_name};
        Vec3 local_axis = Vec3::Zero();
        local_axis[axis] = 1;
        std::string range = " limited=\"false\"";
        const auto limit = spec.limits.find(s.joints[j].name);
        if (limit != spec.limits.end()) {
          const std::array<double, 2>& deg = axis == 0 ? limit->second.x_deg : axis == 1 ? limit->second.y_deg : limit->second.z_deg;
          range = " limited=\"true\" range=\"" + num(deg[0] * motion::kDegToRad) + " " + num(deg[1] * motion::kDegToRad) + "\"";
        }
        body_xml += in + "  <joint name=\"" + h.name + "\" type=\"hinge\" axis=\"" + vec(to_mujoco(local_axis)) + "\" armature=\"" +
                    num(armature) + "\"" + range + "/>\n";
        actuators += "    <general name=\"" + h.name + "\" joint=\"" + h.name +
                     "\" gaintype=\"fixed\" biastype=\"affine\" gainprm=\"" + num(kp) + "\" biasprm=\"0 " + num(-kp) + " " +
                     num(-kv) + "\" forcelimited=\"true\" forcerange=\"" + num(-2 * kp) + " " + num(2 * kp) + "\"/>\n";
        model.hinges.push_back(h);
      }
    }
    for (size_t g = 0, sole = 0; g < geoms.size(); ++g) {
      const Geom& geom = geoms[g];
      const std::string name = geom.sole ? "sole" + std::to_string(sole++) + "_geom" : "g" + std::to_string(g);
      if (geom.body != j) continue;
      const std::string cls = geom.sole ? " class=\"sole\"" : "";
      if (geom.sphere) {
        body_xml += in + "  <geom name=\"" + name + "\" type=\"sphere\"" + cls + " pos=\"" + vec(to_mujoco(geom.a)) +
                    "\" size=\"" + num(geom.radius_m) + "\"/>\n";
      } else if (geom.half_width_m > 0) {
        // Its length along the heel-to-toe axis (horizontal at rest), turned about the vertical;
        // the capsule's mass, so the body's mass does not depend on the sole's shape.
        const Vec3 along = to_mujoco(geom.b - geom.a);
        const double yaw = std::atan2(along.y(), along.x());
        const Vec3 up = to_mujoco(geom.up), side = up.cross(along).normalized();
        // A sole flat at rest turns about the vertical alone: as a quaternion, as the files always had it.
        const std::string turn = geom.up == Vec3::UnitY()
                                     ? "quat=\"" + num(std::cos(yaw / 2)) + " 0 0 " + num(std::sin(yaw / 2)) + "\""
                                     : "xyaxes=\"" + vec(along.normalized()) + " " + vec(side) + "\"";
        body_xml += in + "  <geom name=\"" + name + "\" type=\"box\"" + cls + " pos=\"" + vec(to_mujoco(geom.centre())) +
                    "\" " + turn + " size=\"" +
                    num(0.5 * along.norm() + geom.radius_m) + " " + num(geom.half_width_m) + " " + num(geom.radius_m) +
                    "\" mass=\"" + num(density * geom.volume_m3()) + "\"/>\n";
      } else {
        body_xml += in + "  <geom name=\"" + name + "\" type=\"capsule\"" + cls + " fromto=\"" + vec(to_mujoco(geom.a)) + " " +
                    vec(to_mujoco(geom.b)) + "\" size=\"" + num(geom.radius_m) + "\"/>\n";
      }
    }
    body_xml += in + "  <site name=\"" + names[j] + "_origin\" size=\"0.005\"/>\n";
    for (int e : s.end_sites_of(j)) {
      body_xml += in + "  <site name=\"end" + std::to_string(e) + "\" pos=\"" + vec(to_mujoco(s.end_sites[e].offset)) + "\" size=\"0.005\"/>\n";
    }
    // Sole sites: the bottom of each foot's sole, where it meets the floor at rest.
    for (size_t g = 0, f = 0; g < geoms.size(); ++g) {
      if (!geoms[g].sole) continue;
      const Geom& geom = geoms[g];
      if (geom.body == j) {
        const Vec3 bottom = geom.centre() - geom.radius_m * geom.up;
        body_xml += in + "  <site name=\"sole" + std::to_string(f) + "\" pos=\"" + vec(to_mujoco(bottom)) + "\" size=\"0.01\"/>\n";
      }
      ++f;
    }
  };
  for (size_t f = 0; f < sole_owner.size(); ++f) model.sole_sites.push_back("sole" + std::to_string(f));
  open_body(0, 2);
  while (!stack.empty()) {
    Frame& top = stack.back();
    if (top.next_child < kids[top.joint].size()) {
      const int child = kids[top.joint][top.next_child++];
      open_body(child, top.depth + 1);
      stack.push_back({child, 0, top.depth + 1});
    } else {
      body_xml += indent(top.depth) + "</body>\n";
      stack.pop_back();
    }
  }
  // No collisions between bodies two or fewer joints apart, or whose shapes overlap at rest.
  std::string excludes;
  for (int a = 0; a < J; ++a) {
    for (int b = a + 1; b < J; ++b) {
      bool exclude = graph_distance(s, a, b) <= 2 && s.joints[b].parent != a && s.joints[a].parent != b;
      for (size_t ga = 0; ga < geoms.size() && !exclude && graph_distance(s, a, b) > 1; ++ga) {
        for (size_t gb = 0; gb < geoms.size() && !exclude; ++gb) {
          if (geoms[ga].body != a || geoms[gb].body != b) continue;
          const Geom &p = geoms[ga], &q = geoms[gb];
          const Vec3 p0 = rest[a] + p.a, p1 = rest[a] + (p.sphere ? p.a : p.b);
          const Vec3 q0 = rest[b] + q.a, q1 = rest[b] + (q.sphere ? q.a : q.b);
          exclude = segment_distance(p0, p1, q0, q1) < p.radius_m + q.radius_m + 0.005;
        }
      }
      if (exclude) excludes += "    <exclude body1=\"" + names[a] + "\" body2=\"" + names[b] + "\"/>\n";
    }
  }
  std::string& x = model.xml;
  x += "<mujoco model=\"" + motion::xml_escape(spec.name) + "\">\n";
  x += "  <!-- Generated by Puppetry from a skeleton and body plan: Z-up, the creature faces +X. -->\n";
  x += "  <compiler angle=\"radian\" inertiafromgeom=\"true\"/>\n";
  x += "  <option timestep=\"" + num(o.timestep_s) + "\" integrator=\"implicit\"/>\n";
  // 2.2.2 preallocates (dense njmax² arrays among them): room for a few contacts per geom and
  // every joint limit, no more.
  const int nconmax = 40 + 2 * static_cast<int>(geoms.size());
  x += "  <size njmax=\"" + std::to_string(3 * nconmax + static_cast<int>(model.hinges.size())) + "\" nconmax=\"" +
       std::to_string(nconmax) + "\"/>\n";
  x += "  <visual><global offwidth=\"1280\" offheight=\"720\"/></visual>\n";
  if (o.checker_floor) {
    x += "  <asset><texture name=\"checker\" type=\"2d\" builtin=\"checker\" rgb1=\"0.86 0.86 0.86\" rgb2=\"0.74 0.74 0.74\" "
         "width=\"256\" height=\"256\"/><material name=\"checker\" texture=\"checker\" texrepeat=\"2 2\" texuniform=\"true\"/>"
         "<texture type=\"skybox\" builtin=\"gradient\" rgb1=\"0.75 0.82 0.9\" rgb2=\"0.35 0.4 0.5\" width=\"64\" height=\"64\"/></asset>\n";
  }
  x += "  <default>\n";
  // Without self-collision the creature's geoms only meet the floor (contype 1 against the floor's
  // conaffinity 1, never each other).
  x += "    <geom density=\"" + num(density) + "\" friction=\"" + num(o.friction) + " 0.005 0.0001\" condim=\"3\" solref=\"" +
       num(o.contact_timeconst_s) + " 1\"" +
       (o.self_collision ? "" : " contype=\"1\" conaffinity=\"0\"") + " rgba=\"0.75 0.6 0.45 1\"/>\n";
  x += "    <default class=\"sole\"><geom rgba=\"0.3 0.3 0.3 1\"/></default>\n";
  x += "  </default>\n";
  x += "  <worldbody>\n";
  x += "    <light pos=\"0 0 5\" dir=\"0 0 -1\" directional=\"true\"/>\n";
  x += "    <geom name=\"floor\" type=\"plane\" size=\"50 50 0.1\" contype=\"1\" conaffinity=\"1\"" +
       (o.checker_floor ? std::string(" material=\"checker\" rgba=\"1 1 1 1\"") : std::string(" rgba=\"0.85 0.85 0.85 1\"")) + "/>\n";
  x += body_xml;
  x += "  </worldbody>\n";
  if (!excludes.empty()) x += "  <contact>\n" + excludes + "  </contact>\n";
  if (!actuators.empty()) x += "  <actuator>\n" + actuators + "  </actuator>\n";
  x += "</mujoco>\n";
  return model;
}

std::vector<double> motion_qpos(const motion::Motion& m, const MjcfModel& model) {
  const int nq = model.nq(), F = m.frame_count(), J = m.joint_count();
  std::vector<double> qpos(static_cast<size_t>(F) * nq, 0.0);
  std::vector<Vec3> hint(J, Vec3::Zero());
  for (int f = 0; f < F; ++f) {
    double* q = &qpos[static_cast<size_t>(f) * nq];
    const Vec3 p = to_mujoco(m.root_position(f));
    const Quat r = to_mujoco(m.rotation(f, 0));
    q[0] = p.x(), q[1] = p.y(), q[2] = p.z();
    q[3] = r.w, q[4] = r.x, q[5] = r.y, q[6] = r.z;
    int last = -1;
    for (size_t i = 0; i < model.hinges.size(); ++i) {
      const MjcfHinge& h = model.hinges[i];
      if (h.joint != last) {
        hint[h.joint] = motion::to_euler(m.rotation(f, h.joint), m.skeleton.joints[h.joint].rotation_order(), hint[h.joint]);
        last = h.joint;
      }
      q[7 + i] = hint[h.joint][h.order];
    }
  }
  return qpos;
}

}  // namespace puppetry::models
