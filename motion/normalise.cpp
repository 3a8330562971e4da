#include "motion/normalise.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "motion/edit.h"
#include "motion/error.h"
#include "motion/fk.h"
#include "motion/floor.h"
#include "motion/roles.h"

namespace puppetry::motion {

const char* unit_name(LengthUnit unit) {
  static const char* names[] = {"m", "cm", "mm", "inch", "cmu"};
  return names[static_cast<int>(unit)];
}

double meters_per_unit(LengthUnit unit) {
  static const double scale[] = {1.0, 0.01, 0.001, 0.0254, 0.0564};
  return scale[static_cast<int>(unit)];
}

LengthUnit parse_unit(const std::string& text) {
  for (LengthUnit u : {LengthUnit::Meter, LengthUnit::Centimeter, LengthUnit::Millimeter, LengthUnit::Inch, LengthUnit::Cmu})
    if (text == unit_name(u)) return u;
  if (text == "in") return LengthUnit::Inch;
  throw Error("unknown length unit '" + text + "' (expected m, cm, mm, inch or cmu)");
}

std::string UpAxis::name() const { return std::string(sign > 0 ? "+" : "-") + static_cast<char>('X' + axis); }

UpAxis UpAxis::parse(const std::string& text) {
  std::string t = text;
  UpAxis up;
  if (!t.empty() && (t[0] == '+' || t[0] == '-')) {
    up.sign = t[0] == '-' ? -1 : 1;
    t = t.substr(1);
  }
  if (t.size() != 1 || std::toupper(static_cast<unsigned char>(t[0])) < 'X' || std::toupper(static_cast<unsigned char>(t[0])) > 'Z')
    throw Error("unknown up axis '" + text + "' (expected x, y, z, optionally signed: -z)");
  up.axis = std::toupper(static_cast<unsigned char>(t[0])) - 'X';
  return up;
}

double rest_height(const Skeleton& skel, const UpAxis& up) {
  double lo = 0, hi = 0;
  bool first = true;
  for (const Vec3& p : skel.rest_positions()) {
    const double h = up.sign * p[up.axis];
    lo = first ? h : std::min(lo, h);
    hi = first ? h : std::max(hi, h);
    first = false;
  }
  return hi - lo;
}

namespace {

// Rotation taking the file's up direction to +Y (right-handed, no mirroring).
Mat3 to_y_up(const UpAxis& up) {
  Vec3 from = Vec3::Zero();
  from[up.axis] = up.sign;
  return to_matrix(from_to(from, Vec3::UnitY()));
}

// Tips of limbs whose names say leg (feet, toes, paws …) or, with `with_hands`, hand or arm.
std::vector<int> limb_tips(const Skeleton& skel, bool with_hands) {
  std::vector<int> out;
  for (int leaf : skel.leaves()) {
    const NameGuess g = guess_from_names(limb_names(skel, leaf));
    if (g.leg || g.role == Role::Hindlimb || (with_hands && g.role == Role::Forelimb && !g.wing)) out.push_back(leaf);
  }
  return out;
}

// Mean number of points per frame lying within a thin slab of the lowest point along `dir`: the
// floor holds many (paws, hips, belly), a side of the bounding box only one or two.
double floor_support(const Poses& poses, const Vec3& dir) {
  if (poses.frames == 0) return 0;
  double total = 0;
  for (int f = 0; f < poses.frames; ++f) {
    double lo = 1e300, hi = -1e300;
    for (int i = 0; i < poses.points(); ++i) {
      const double h = poses.position(f, i).dot(dir);
      lo = std::min(lo, h);
      hi = std::max(hi, h);
    }
    const double slab = 0.03 * (hi - lo);
    for (int i = 0; i < poses.points(); ++i) total += poses.position(f, i).dot(dir) < lo + slab;
  }
  return total / poses.frames;
}

bool looks_like_cmu(const Skeleton& skel) { return skel.find("LHipJoint") >= 0 && skel.find("LowerBack") >= 0; }

}  // namespace

Floor Floor::parse(const std::string& text) {
  if (text == "detect" || text.empty()) return {};
  if (text == "file") return {FloorMode::File, 0};
  char* end = nullptr;
  const double h = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !std::isfinite(h))
    throw Error("--floor: '" + text + "' is not detect, file or a height in the file's unit");
  return {FloorMode::Height, h};
}

std::string Floor::name() const {
  if (mode == FloorMode::Detect) return "detect";
  if (mode == FloorMode::File) return "file";
  std::ostringstream s;
  s << height;
  return s.str();
}

UpAxis detect_up_axis(const Motion& m, std::string* reason) {
  // Legs only: hands (with ten finger tips) wave about, legs hang below the root.
  const std::vector<int> legs = limb_tips(m.skeleton, false);
  if (legs.empty()) {
    if (reason) *reason = "assumed (no legs to tell which way is down)";
    return {};
  }
  // Up is where the root stands above its legs' tips, on average over the clip (the rest pose if empty).
  // A leg's tip is its end site where it has one: an insect's last joint is a knee held above its
  // body, its foot below.
  std::vector<int> tips;
  for (int l : legs) {
    const int site = m.skeleton.end_site_of(l);
    tips.push_back(site >= 0 ? m.skeleton.joint_count() + site : l);
  }
  Vec3 above = Vec3::Zero();
  const Poses poses = forward_kinematics(m);
  if (m.frame_count() > 0) {
    for (int f = 0; f < poses.frames; ++f)
      for (int t : tips) above += poses.position(f, 0) - poses.position(f, t);
    above /= static_cast<double>(poses.frames * tips.size());
  } else {
    const std::vector<Vec3> rest = m.skeleton.rest_positions();
    for (int t : tips) above += rest[0] - rest[t];
  }
  UpAxis up;
  above.cwiseAbs().maxCoeff(&up.axis);
  up.sign = above[up.axis] >= 0 ? 1 : -1;
  // Leave BVH's usual +Y only when the floor agrees: a creature lying still can hold its limbs
  // all to one side, but it still rests its weight on the floor (a clear majority decides).
  bool kept_y = false;
  if (up.axis != 1) {
    Vec3 dir = Vec3::Zero();
    dir[up.axis] = up.sign;
    if (1.5 * floor_support(poses, Vec3::UnitY()) >= floor_support(poses, dir)) {
      up = UpAxis{};
      kept_y = true;
    }
  }
  if (reason) {
    std::ostringstream s;
    s << "the root is " << std::abs(above[up.axis]) << " units above the " << legs.size() << " limb tips along "
      << up.name();
    if (kept_y) s.str("limbs point elsewhere, but more points rest on the +Y floor");
    *reason = s.str();
  }
  return up;
}

LengthUnit detect_unit(const Motion& m, const UpAxis& up, std::string* reason, bool* unsure) {
  if (unsure) *unsure = false;
  const Skeleton& skel = m.skeleton;
  const double h = rest_height(skel, up);
  auto say = [&](LengthUnit u, const std::string& why) {
    if (reason) {
      std::ostringstream s;
      s << "rest height " << h << " units = " << h * meters_per_unit(u) << " m in " << unit_name(u) << " (" << why << ")";
      *reason = s.str();
    }
    return u;
  };
  if (looks_like_cmu(skel) && h > 15 && h < 50) return say(LengthUnit::Cmu, "CMU cgspeed joint names");
  // An upright creature with head above hips and legs below is a human: pick the unit giving 1–2.3 m.
  const std::vector<Vec3> rest = skel.rest_positions();
  int head = 0;
  while (head < skel.joint_count() && guess_from_names({skel.joints[head].name}).role != Role::Head) ++head;
  const size_t legs = limb_tips(skel, false).size();
  bool upright = false;
  if (head < skel.joint_count() && legs > 0) {
    const Vec3 d = rest[head] - rest[0];
    const double vertical = up.sign * d[up.axis];
    const double horizontal = std::sqrt(std::max(0.0, d.squaredNorm() - vertical * vertical));
    upright = vertical > 0 && horizontal < 0.35 * vertical;
  }
  constexpr LengthUnit kUnits[] = {LengthUnit::Centimeter, LengthUnit::Meter, LengthUnit::Inch, LengthUnit::Millimeter, LengthUnit::Cmu};
  if (upright)
    for (LengthUnit c : kUnits)
      if (h * meters_per_unit(c) >= 1.0 && h * meters_per_unit(c) <= 2.3) return say(c, "upright biped, 1-2.3 m tall");
  // No unit makes a two-legged upright body a human's size (a rig exported at twice its scale): the
  // nearest, flagged. (Four legs with the head held high are a horse, not a doubt.)
  if (upright && legs == 2) {
    LengthUnit best = LengthUnit::Centimeter;
    double best_off = 1e300;
    for (LengthUnit c : kUnits) {
      const double tall = h * meters_per_unit(c);
      const double off = tall < 1.0 ? std::log(1.0 / tall) : std::log(tall / 2.3);
      if (off < best_off) best_off = off, best = c;
    }
    if (unsure) *unsure = true;
    std::ostringstream why;
    why << "UNSURE: an upright biped, but " << h * meters_per_unit(best) << " m tall in the nearest unit; give --unit "
        << "(or rescale the file) if that is wrong";
    return say(best, why.str());
  }
  if (h < 10) return say(LengthUnit::Meter, "under 10 units");
  if (h < 1000) return say(LengthUnit::Centimeter, "10 to 1000 units");
  return say(LengthUnit::Millimeter, "over 1000 units");
}

Motion normalise(const Motion& m, const NormaliseOptions& options, NormaliseReport* report) {
  NormaliseReport r;
  r.up_detected = !options.up;
  r.up = options.up ? *options.up : detect_up_axis(m, &r.up_reason);
  if (options.up) r.up_reason = "given";
  r.unit_detected = !options.unit;
  r.unit = options.unit ? *options.unit : detect_unit(m, r.up, &r.unit_reason, &r.unit_unsure);
  if (options.unit) r.unit_reason = "given";
  r.scale_factor = meters_per_unit(r.unit);

  Motion out = rescale(m, r.scale_factor);
  if (r.up.axis != 1 || r.up.sign != 1) out = change_basis(out, to_y_up(r.up));
  r.height_m = rest_height(out.skeleton);
  r.floor = options.floor;
  r.floor_tilt = fit_floor_tilt(out);
  if (options.to_floor && options.floor.mode == FloorMode::Detect && why_not_levelled(r.floor_tilt).empty()) {
    out = level_floor(out, r.floor_tilt);
    r.floor_levelled = true;
  }
  if (out.frame_count() > 0) r.detected_floor_m = floor_height(forward_kinematics(out));
  if (options.to_floor && out.frame_count() > 0) {
    r.ground_offset_m = options.floor.mode == FloorMode::Detect ? -r.detected_floor_m
                        : options.floor.mode == FloorMode::Height ? -options.floor.height * r.scale_factor
                                                                   : 0.0;
    out = translate(out, Vec3(0, r.ground_offset_m, 0));
  }
  if (report) *report = r;
  return out;
}

std::string floor_tilt_text(const NormaliseReport& r) {
  const FloorTilt& t = r.floor_tilt;
  if (!t.fitted) return "not fitted (" + why_not_levelled(t) + ")";
  char deg[48];
  std::snprintf(deg, sizeof deg, "%.2f° ± %.2f°", t.angle_rad * 180 / kPi, t.uncertainty_rad * 180 / kPi);
  if (r.floor_levelled) return std::string(deg) + ", levelled";
  const std::string why = why_not_levelled(t);
  return std::string(deg) + ", not levelled (" + (why.empty() ? "floor " + r.floor.name() : why) + ")";
}

}  // namespace puppetry::motion
