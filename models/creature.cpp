#include "models/creature.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <toml++/toml.h>

#include "models/builtin_skeletons.h"
#include "motion/bvh.h"
#include "motion/edit.h"
#include "motion/error.h"
#include "motion/file_io.h"
#include "motion/normalise.h"

namespace puppetry::models {

using motion::Error;

const char* body_kind_name(BodyKind kind) {
  switch (kind) {
    case BodyKind::Biped: return "biped";
    case BodyKind::Quadruped: return "quadruped";
    case BodyKind::Hexapod: return "hexapod";
  }
  return "?";
}

const char* leg_ik_name(LegIk ik) {
  switch (ik) {
    case LegIk::TwoBone: return "two_bone";
    case LegIk::Pantograph: return "pantograph";
    case LegIk::Coxa: return "coxa";
  }
  return "?";
}

const char* bend_name(Bend bend) {
  switch (bend) {
    case Bend::Forward: return "forward";
    case Bend::Backward: return "backward";
    case Bend::Up: return "up";
  }
  return "?";
}

double BodyPlan::segment_radius_m(const std::string& joint) const {
  const auto it = radius_m.find(joint);
  return it == radius_m.end() ? default_radius_m : it->second;
}

namespace {

// Typed access to a TOML table with errors that name the text, the line and the key.
struct TomlReader {
  const std::string& origin;
  std::string where(const toml::node& node, const std::string& key) const {
    return origin + ":" + std::to_string(node.source().begin.line) + ": " + key;
  }
  const toml::node& required(const toml::table& t, const std::string& key) const {
    const toml::node* n = t.get(key);
    if (!n) throw Error(origin + ": missing key '" + key + "'");
    return *n;
  }
  std::string string(const toml::node& n, const std::string& key) const {
    if (!n.is_string()) throw Error(where(n, key) + ": expected a string");
    return n.as_string()->get();
  }
  double number(const toml::node& n, const std::string& key) const {
    const std::optional<double> v = n.value<double>();
    if (!v || !std::isfinite(*v)) throw Error(where(n, key) + ": expected a finite number");
    return *v;
  }
  double positive(const toml::node& n, const std::string& key) const {
    const double v = number(n, key);
    if (!(v > 0)) throw Error(where(n, key) + ": must be positive");
    return v;
  }
  std::array<double, 2> range(const toml::node& n, const std::string& key) const {
    const toml::array* a = n.as_array();
    if (!a || a->size() != 2) throw Error(where(n, key) + ": expected [min, max] in degrees");
    std::array<double, 2> r{number(*a->get(0), key), number(*a->get(1), key)};
    if (!(r[0] <= r[1])) throw Error(where(n, key) + ": min is above max");
    return r;
  }
  template <typename Enum, size_t N>
  Enum choice(const toml::node& n, const std::string& key, const std::array<std::pair<const char*, Enum>, N>& options) const {
    const std::string s = string(n, key);
    std::string names;
    for (const auto& [name, value] : options) {
      if (s == name) return value;
      names += names.empty() ? name : std::string(", ") + name;
    }
    throw Error(where(n, key) + ": '" + s + "' is not one of " + names);
  }
};

constexpr std::array<std::pair<const char*, BodyKind>, 3> kKinds{
    {{"biped", BodyKind::Biped}, {"quadruped", BodyKind::Quadruped}, {"hexapod", BodyKind::Hexapod}}};
constexpr std::array<std::pair<const char*, LegIk>, 3> kIks{
    {{"two_bone", LegIk::TwoBone}, {"pantograph", LegIk::Pantograph}, {"coxa", LegIk::Coxa}}};
constexpr std::array<std::pair<const char*, Bend>, 3> kBends{
    {{"forward", Bend::Forward}, {"backward", Bend::Backward}, {"up", Bend::Up}}};

LegPlan parse_leg(const TomlReader& r, const toml::table& t, const std::string& key) {
  LegPlan leg;
  leg.name = r.string(r.required(t, "name"), key + ".name");
  const toml::node& joints = r.required(t, "joints");
  const toml::array* list = joints.as_array();
  if (!list || list->size() != 3) throw Error(r.where(joints, key + ".joints") + ": expected three joint names from the hip down");
  for (const toml::node& n : *list) leg.joints.push_back(r.string(n, key + ".joints"));
  if (const toml::node* n = t.get("ik")) leg.ik = r.choice(*n, key + ".ik", kIks);
  if (const toml::node* n = t.get("bend")) leg.bend = r.choice(*n, key + ".bend", kBends);
  if (const toml::node* n = t.get("role")) {
    try {
      leg.role = motion::parse_role(r.string(*n, key + ".role"));
    } catch (const Error& e) {
      throw Error(r.where(*n, key + ".role") + ": " + e.what());
    }
  }
  if (const toml::node* n = t.get("side")) {
    try {
      leg.side = motion::parse_side(r.string(*n, key + ".side"));
    } catch (const Error& e) {
      throw Error(r.where(*n, key + ".side") + ": " + e.what());
    }
  }
  if (const toml::node* n = t.get("max_extension")) {
    leg.max_extension = r.positive(*n, key + ".max_extension");
    if (leg.max_extension > 1) throw Error(r.where(*n, key + ".max_extension") + ": must be at most 1");
  }
  if (const toml::node* n = t.get("swing_flex_deg")) {
    const double deg = r.number(*n, key + ".swing_flex_deg");
    if (!(deg >= 0 && deg <= 150)) throw Error(r.where(*n, key + ".swing_flex_deg") + ": must be in [0, 150] degrees");
    leg.swing_flex_rad = deg * motion::kDegToRad;
  }
  if (const toml::node* n = t.get("heel_rise_deg")) {
    const double deg = r.number(*n, key + ".heel_rise_deg");
    if (!(deg >= 0 && deg <= 90)) throw Error(r.where(*n, key + ".heel_rise_deg") + ": must be in [0, 90] degrees");
    leg.heel_rise_rad = deg * motion::kDegToRad;
  }
  return leg;
}

size_t expected_legs(BodyKind kind) { return kind == BodyKind::Biped ? 2 : kind == BodyKind::Quadruped ? 4 : 6; }

}  // namespace

BodyPlan parse_body_plan(const std::string& text, const std::string& origin) {
  toml::table table;
  try {
    table = toml::parse(text, origin);
  } catch (const toml::parse_error& e) {
    throw Error(origin + ":" + std::to_string(e.source().begin.line) + ": " + std::string(e.description()));
  }
  const TomlReader r{origin};
  BodyPlan plan;
  plan.name = r.string(r.required(table, "name"), "name");
  if (const toml::node* n = table.get("description")) plan.description = r.string(*n, "description");
  plan.kind = r.choice(r.required(table, "kind"), "kind", kKinds);
  plan.skeleton = r.string(r.required(table, "skeleton"), "skeleton");
  plan.mass_kg = r.positive(r.required(table, "mass_kg"), "mass_kg");
  if (const toml::node* n = table.get("rest_frame")) {
    const std::optional<int64_t> v = n->value<int64_t>();
    if (!v || *v < 0) throw Error(r.where(*n, "rest_frame") + ": expected a frame number (0 or more)");
    plan.rest_frame = static_cast<int>(*v);
  }
  if (const toml::node* n = table.get("facing")) {
    plan.facing = r.string(*n, "facing");
    if (plan.facing != "+z" && plan.facing != "-z" && plan.facing != "+x" && plan.facing != "-x") {
      throw Error(r.where(*n, "facing") + ": '" + plan.facing + "' is not one of +z, -z, +x, -x");
    }
  }
  if (const toml::node* n = table.get("unit")) plan.unit = r.string(*n, "unit");
  if (const toml::node* n = table.get("up")) plan.up = r.string(*n, "up");
  if (const toml::node* n = table.get("default_radius_m")) plan.default_radius_m = r.positive(*n, "default_radius_m");
  if (const toml::node* n = table.get("radius_m")) {
    const toml::table* radii = n->as_table();
    if (!radii) throw Error(r.where(*n, "radius_m") + ": expected a table of joint = meters");
    for (const auto& [key, value] : *radii) {
      plan.radius_m[std::string(key.str())] = r.positive(value, "radius_m." + std::string(key.str()));
    }
  }
  const toml::node& legs = r.required(table, "legs");
  const toml::array* list = legs.as_array();
  if (!list) throw Error(r.where(legs, "legs") + ": expected [[legs]] tables");
  for (size_t i = 0; i < list->size(); ++i) {
    const std::string key = "legs[" + std::to_string(i) + "]";
    const toml::table* t = list->get(i)->as_table();
    if (!t) throw Error(r.where(*list->get(i), key) + ": expected a table");
    plan.legs.push_back(parse_leg(r, *t, key));
  }
  if (plan.legs.size() != expected_legs(plan.kind)) {
    throw Error(r.where(legs, "legs") + ": a " + body_kind_name(plan.kind) + " has " +
                std::to_string(expected_legs(plan.kind)) + " legs, the plan lists " + std::to_string(plan.legs.size()));
  }
  if (const toml::node* n = table.get("limits")) {
    const toml::table* limits = n->as_table();
    if (!limits) throw Error(r.where(*n, "limits") + ": expected a table of joint = { x = [min, max], … }");
    for (const auto& [key, value] : *limits) {
      const std::string name = "limits." + std::string(key.str());
      const toml::table* axes = value.as_table();
      if (!axes) throw Error(r.where(value, name) + ": expected { x = [min, max], y = …, z = … }");
      JointLimit limit;
      for (const auto& [axis, range] : *axes) {
        const std::string a(axis.str());
        std::array<double, 2>* slot = a == "x" ? &limit.x_deg : a == "y" ? &limit.y_deg : a == "z" ? &limit.z_deg : nullptr;
        if (!slot) throw Error(r.where(range, name + "." + a) + ": axes are x, y and z");
        *slot = r.range(range, name + "." + a);
      }
      plan.limits[std::string(key.str())] = limit;
    }
  }
  return plan;
}

std::vector<std::string> builtin_creature_names() { return {"human", "dog", "hexapod"}; }

namespace {

// The leaf below `joint` when the subtree is a single chain (the foot's toe), else `joint`.
int chain_leaf(const motion::Skeleton& s, int joint) {
  for (;;) {
    const std::vector<int> kids = s.children(joint);
    if (kids.size() != 1) return joint;
    joint = kids[0];
  }
}

}  // namespace

Creature make_creature(BodyPlan plan, motion::Skeleton skeleton, const std::string& origin) {
  skeleton.validate();
  Creature c;
  c.skeleton = std::move(skeleton);
  const motion::Skeleton& s = c.skeleton;
  for (const auto& [joint, radius] : plan.radius_m) {
    if (s.find(joint) < 0) throw Error(origin + ": radius_m." + joint + ": no such joint in the skeleton");
  }
  for (const auto& [joint, limit] : plan.limits) {
    if (s.find(joint) < 0) throw Error(origin + ": limits." + joint + ": no such joint in the skeleton");
  }
  const std::vector<motion::Vec3> rest = s.rest_positions();
  double floor_y = rest[0].y();
  for (const motion::Vec3& p : rest) floor_y = std::min(floor_y, p.y());
  double hip_height_sum = 0;
  for (size_t i = 0; i < plan.legs.size(); ++i) {
    const LegPlan& lp = plan.legs[i];
    const std::string key = origin + ": legs[" + std::to_string(i) + "] (" + lp.name + ")";
    Creature::Leg leg;
    for (int k = 0; k < 3; ++k) {
      leg.joints[k] = s.find(lp.joints[k]);
      if (leg.joints[k] < 0) throw Error(key + ": no joint named '" + lp.joints[k] + "'");
      if (k > 0 && s.joints[leg.joints[k]].parent != leg.joints[k - 1]) {
        throw Error(key + ": '" + lp.joints[k] + "' is not a child of '" + lp.joints[k - 1] + "'");
      }
    }
    if (leg.joints[0] == 0) throw Error(key + ": the root cannot be a leg joint");
    // The sole point: for a two-bone leg the ankle itself (its foot is carried rigidly); otherwise
    // the end of the third segment (its child joint or end site).
    if (lp.ik == LegIk::TwoBone) {
      leg.tip = leg.joints[2];
    } else {
      const std::vector<int> kids = s.children(leg.joints[2]);
      const int site = s.end_site_of(leg.joints[2]);
      if (!kids.empty()) {
        leg.tip = kids[0];
      } else if (site >= 0) {
        leg.tip = s.joint_count() + site;
      } else {
        throw Error(key + ": '" + lp.joints[2] + "' needs a child joint or end site to mark the foot's tip");
      }
    }
    hip_height_sum += rest[leg.joints[0]].y() - floor_y;
    c.legs.push_back(leg);
  }
  c.leg_length_m = hip_height_sum / plan.legs.size();
  if (!(c.leg_length_m > 0)) throw Error(origin + ": the legs' hips are not above the feet in the rest pose");
  c.plan = std::move(plan);
  return c;
}

motion::Roles Creature::roles() const {
  motion::Roles detected = motion::detect_roles(motion::rest_motion(skeleton, 1, 1.0 / 60));
  motion::Roles out;
  out.root = detected.root;
  std::vector<bool> in_leg(skeleton.joint_count(), false);
  for (const Leg& leg : legs) {
    for (int j = leg.joints[0]; j >= 0; j = skeleton.joints[j].parent) in_leg[j] = false;
    std::vector<int> stack = {leg.joints[0]};
    while (!stack.empty()) {
      const int j = stack.back();
      stack.pop_back();
      in_leg[j] = true;
      for (int k : skeleton.children(j)) stack.push_back(k);
    }
  }
  for (const motion::Effector& e : detected.effectors) {
    if (in_leg[e.joint]) continue;
    out.effectors.push_back(e);
    out.effectors.back().foot = false;  // the plan's legs are the feet
  }
  for (size_t i = 0; i < legs.size(); ++i) {
    const LegPlan& lp = plan.legs[i];
    out.effectors.push_back({chain_leaf(skeleton, legs[i].joints[2]), lp.role, lp.side, true, "body plan"});
  }
  return out;
}

namespace {

// A BVH file's skeleton in the canonical frame (meters, Y-up), resting in the plan's rest frame,
// turned to face +Z, standing at the origin with its lowest point on the floor.
motion::Skeleton skeleton_from_bvh(const BodyPlan& plan, const std::string& path, const std::string& origin) {
  motion::NormaliseOptions no;
  try {
    if (!plan.unit.empty()) no.unit = motion::parse_unit(plan.unit);
    if (!plan.up.empty()) no.up = motion::UpAxis::parse(plan.up);
  } catch (const Error& e) {
    throw Error(origin + ": " + e.what());
  }
  const motion::Motion m = motion::normalise(motion::read_bvh(path), no);
  if (plan.rest_frame >= m.frame_count()) {
    throw Error(origin + ": rest_frame " + std::to_string(plan.rest_frame) + " is past the end of " + path + " (" +
                std::to_string(m.frame_count()) + " frames)");
  }
  motion::Motion rest = plan.rest_frame >= 0 ? motion::crop(m, plan.rest_frame, plan.rest_frame + 1)
                                             : motion::rest_motion(m.skeleton, 1, m.frame_time_s);
  const double turn = plan.facing == "-z" ? motion::kPi : plan.facing == "+x" ? -motion::kPi / 2
                    : plan.facing == "-x" ? motion::kPi / 2 : 0;
  rest = motion::rest_from_frame(motion::rotate_about_up(rest, turn), 0);
  motion::Skeleton s = rest.skeleton;
  motion::stand_at_origin(s);
  return s;
}

}  // namespace

Creature load_creature(const std::string& name_or_path) {
  std::string text, origin = name_or_path, base_dir;
  const std::vector<std::string> names = builtin_creature_names();
  if (std::find(names.begin(), names.end(), name_or_path) != names.end()) {
    text = builtin_body_plan_text(name_or_path);
    origin = "builtin:" + name_or_path;
  } else if (name_or_path.size() > 5 && name_or_path.substr(name_or_path.size() - 5) == ".toml") {
    text = motion::read_file(name_or_path);
    base_dir = std::filesystem::path(name_or_path).parent_path().string();
  } else {
    std::string list;
    for (const std::string& n : names) list += " " + n;
    throw Error("unknown creature '" + name_or_path + "': built in are" + list + ", or give a body plan file (.toml)");
  }
  BodyPlan plan = parse_body_plan(text, origin);
  motion::Skeleton skeleton;
  if (plan.skeleton.rfind("builtin:", 0) == 0) {
    try {
      skeleton = builtin_skeleton(plan.skeleton);
    } catch (const Error& e) {
      throw Error(origin + ": skeleton: " + e.what());
    }
  } else {
    std::filesystem::path bvh(plan.skeleton);
    if (bvh.is_relative() && !base_dir.empty()) bvh = std::filesystem::path(base_dir) / bvh;
    skeleton = skeleton_from_bvh(plan, bvh.string(), origin);
  }
  return make_creature(std::move(plan), std::move(skeleton), origin);
}

}  // namespace puppetry::models
