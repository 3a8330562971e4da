#include "motion/roles.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <set>
#include <toml++/toml.h>

#include "motion/error.h"
#include "motion/fk.h"
#include "motion/stats.h"

namespace puppetry::motion {

namespace {

const std::set<std::string> kDecorationWords = {"feather", "stomach", "belly", "rib", "ribcage", "chest", "breast",
                                                "hair", "weapon", "prop", "cloth", "skirt", "cape"};
const std::set<std::string> kHeadWords = {"head", "skull", "neck", "nose", "mouth", "jaw", "chin", "ear",
                                          "eye", "teeth", "tooth", "beak", "tongue", "lip", "brow", "horn",
                                          "antenna", "snout", "muzzle"};
const std::set<std::string> kHandWords = {"hand", "finger", "fingers", "thumb", "index", "middle", "ring",
                                          "pinky", "palm", "wrist", "arm", "forearm", "elbow", "wing", "carpal"};
const std::set<std::string> kLegWords = {"leg", "legs", "foot", "feet", "toe", "toes", "ankle", "paw", "hoof",
                                         "heel", "shin", "thigh", "knee", "upleg", "calf", "tarsus",
                                         "coxa", "femur", "tibia", "metatarsus"};
const std::set<std::string> kFrontWords = {"front", "fore", "foreleg", "forelimb", "anterior"};
const std::set<std::string> kHindWords = {"back", "hind", "rear", "hindleg", "hindlimb", "posterior"};

int side_rank(Side s) { return s == Side::Left ? 0 : s == Side::Right ? 1 : 2; }

int lowest_common_ancestor(const Skeleton& skel, int a, int b) {
  std::set<int> up;
  for (int j = a; j >= 0; j = skel.joints[j].parent) up.insert(j);
  for (int j = b; j >= 0; j = skel.joints[j].parent)
    if (up.count(j)) return j;
  return 0;
}

}  // namespace

const char* role_name(Role role) {
  static const char* names[] = {"head", "forelimb", "hindlimb", "tail", "other"};
  return names[static_cast<int>(role)];
}

const char* side_name(Side side) {
  static const char* names[] = {"center", "left", "right"};
  return names[static_cast<int>(side)];
}

Role parse_role(const std::string& text) {
  for (Role r : {Role::Head, Role::Forelimb, Role::Hindlimb, Role::Tail, Role::Other})
    if (text == role_name(r)) return r;
  if (text == "hand") return Role::Forelimb;
  if (text == "foot") return Role::Hindlimb;
  throw Error("unknown role '" + text + "' (expected head, forelimb, hindlimb, tail or other)");
}

Side parse_side(const std::string& text) {
  for (Side s : {Side::Center, Side::Left, Side::Right})
    if (text == side_name(s)) return s;
  throw Error("unknown side '" + text + "' (expected left, right or center)");
}

std::vector<int> Roles::feet() const {
  std::vector<int> out;
  for (const Effector& e : effectors)
    if (e.foot) out.push_back(e.joint);
  return out;
}

const Effector* Roles::find(Role role, Side side) const {
  for (const Effector& e : effectors)
    if (e.role == role && e.side == side) return &e;
  return nullptr;
}

std::vector<std::string> name_words(const std::string& name) {
  std::vector<std::string> words;
  std::string cur;
  auto flush = [&] {
    if (!cur.empty()) words.push_back(cur);
    cur.clear();
  };
  for (size_t i = 0; i < name.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(name[i]);
    if (!std::isalnum(c)) {
      flush();
      continue;
    }
    if (!cur.empty()) {
      const unsigned char prev = static_cast<unsigned char>(name[i - 1]);
      const bool next_lower = i + 1 < name.size() && std::islower(static_cast<unsigned char>(name[i + 1]));
      if ((std::isupper(c) && (std::islower(prev) || (std::isupper(prev) && next_lower))) ||
          (std::isdigit(c) != 0) != (std::isdigit(prev) != 0))
        flush();
    }
    cur += static_cast<char>(std::tolower(c));
  }
  flush();
  return words;
}

NameGuess guess_from_names(const std::vector<std::string>& names) {
  std::set<std::string> words;
  NameGuess g;
  for (const std::string& n : names)
    for (const std::string& w : name_words(n)) {
      words.insert(w);
      if (g.side == Side::Center && (w == "left" || w == "l")) g.side = Side::Left;
      if (g.side == Side::Center && (w == "right" || w == "r")) g.side = Side::Right;
    }
  auto any = [&](const std::set<std::string>& set) {
    return std::any_of(words.begin(), words.end(), [&](const std::string& w) { return set.count(w) > 0; });
  };
  if (any(kDecorationWords)) g.role = Role::Other;
  else if (words.count("tail")) g.role = Role::Tail;
  else if (any(kLegWords) && any(kFrontWords)) g.role = Role::Forelimb, g.leg = true;
  else if (any(kLegWords) && any(kHindWords)) g.role = Role::Hindlimb, g.leg = true;
  else if (any(kLegWords) && words.count("middle")) g.leg = true;  // an insect's middle leg, not a finger
  else if (any(kHeadWords)) g.role = Role::Head;
  else if (any(kHandWords)) g.role = Role::Forelimb, g.wing = words.count("wing") > 0;
  else if (any(kLegWords)) g.leg = true;  // fore or hind is for geometry to say
  if (g.role == Role::Head || g.role == Role::Tail) g.side = Side::Center;
  return g;
}

std::vector<std::string> limb_names(const Skeleton& skel, int tip) {
  std::vector<std::string> names;
  for (int j : skel.limb_chain(tip)) names.push_back(skel.joints[j].name);
  return names;
}

double limb_length(const Skeleton& skel, int joint) {
  const std::vector<int> chain = skel.limb_chain(joint);
  double length = 0;
  for (size_t i = 0; i + 1 < chain.size(); ++i) length += skel.bone_length(chain[i]);  // not the bone leaving the body
  return length;
}

double leg_length(const Skeleton& skel, const Roles& roles) {
  const std::vector<int> feet = roles.feet();
  double sum = 0;
  for (int f : feet) sum += limb_length(skel, f);
  return feet.empty() ? 0 : sum / feet.size();
}

namespace {

struct Candidate {
  std::vector<int> leaves;
  NameGuess guess;
  std::string reason = "name";
};

}  // namespace

Roles detect_roles(const Motion& m, const RoleOverrides* overrides) {
  const Skeleton& skel = m.skeleton;
  const int J = skel.joint_count();
  const std::vector<Vec3> rest = skel.rest_positions();
  Vec3 lo = rest[0], hi = rest[0];
  for (const Vec3& p : rest) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double size = std::max((hi - lo).maxCoeff(), 1e-9);

  // Per-effector heights over the clip decide what reaches the ground.
  const Poses poses = forward_kinematics(m);
  const double floor_y = floor_height(poses);
  std::vector<double> root_h(poses.frames);
  for (int f = 0; f < poses.frames; ++f) root_h[f] = poses.position(f, 0).y() - floor_y;
  const double body_h = std::max(percentile(root_h, 0.5), 0.3 * size);
  // Height of a joint's sole: the lower of the joint and its end sites (a paw below a wrist).
  auto low_height = [&](int joint) {
    std::vector<int> points = {joint};
    for (int e : skel.end_sites_of(joint)) points.push_back(J + e);
    std::vector<double> h(poses.frames);
    for (int f = 0; f < poses.frames; ++f) {
      h[f] = 1e300;
      for (int p : points) h[f] = std::min(h[f], poses.position(f, p).y() - floor_y);
    }
    return poses.frames ? percentile(h, 0.1) : rest[joint].y() - lo.y();
  };
  auto reaches_ground = [&](int joint) { return low_height(joint) < 0.25 * body_h; };

  // 1. Every leaf with the evidence of its limb's names.
  std::vector<Candidate> cands;
  for (int leaf : skel.leaves()) {
    if (leaf == 0) continue;
    Candidate c;
    c.leaves = {leaf};
    c.guess = guess_from_names(limb_names(skel, leaf));
    if (!c.guess.role && !c.guess.leg) {  // the names say nothing: low leaves are legs
      c.reason = "geometry";
      if (reaches_ground(leaf)) c.guess.leg = true;
      else c.guess.role = Role::Other;
    }
    cands.push_back(c);
  }
  // 2. Merge what belongs to one effector: one head, one tail, and hands/feet with their digits.
  auto tip_extent = [&](int anc, const std::vector<int>& leaves) {
    double e = 0;
    for (int l : leaves) {
      e = std::max(e, (rest[l] - rest[anc]).norm());
      for (int site : skel.end_sites_of(l)) e = std::max(e, (rest[J + site] - rest[anc]).norm());
    }
    return e;
  };
  auto same_kind = [](const Candidate& a, const Candidate& b) {
    if (a.guess.role != b.guess.role || a.guess.leg != b.guess.leg || a.guess.role == Role::Other) return false;
    if (a.guess.role == Role::Head || a.guess.role == Role::Tail) return true;
    return a.guess.side == b.guess.side;
  };
  for (bool merged = true; merged;) {
    merged = false;
    for (size_t a = 0; a < cands.size() && !merged; ++a)
      for (size_t b = a + 1; b < cands.size() && !merged; ++b) {
        if (!same_kind(cands[a], cands[b])) continue;
        int anc = lowest_common_ancestor(skel, cands[a].leaves[0], cands[b].leaves[0]);
        std::vector<int> all = cands[a].leaves;
        all.insert(all.end(), cands[b].leaves.begin(), cands[b].leaves.end());
        const bool whole_part = cands[a].guess.role == Role::Head || cands[a].guess.role == Role::Tail;
        if (anc == 0 || (!whole_part && tip_extent(anc, all) > 0.2 * size)) continue;
        cands[a].leaves = all;
        cands.erase(cands.begin() + static_cast<long>(b));
        merged = true;
      }
  }
  // 3. Effector joints: the common ancestor of a merged group, the leaf itself otherwise.
  Roles roles;
  auto effector_joint = [&](const Candidate& c) {
    int j = c.leaves[0];
    for (int l : c.leaves) j = lowest_common_ancestor(skel, j, l);
    if (c.guess.role == Role::Head)  // a beak or jaw joint hangs off the joint named "head"
      for (int a = j; a > 0; a = skel.joints[a].parent) {
        const std::vector<std::string> w = name_words(skel.joints[a].name);
        if (std::find(w.begin(), w.end(), "head") != w.end()) return a;
      }
    return j;
  };
  const bool has_hands = std::any_of(cands.begin(), cands.end(), [](const Candidate& c) {
    return c.guess.role == Role::Forelimb && !c.guess.leg;
  });
  // Placement uses the first frame when there is one: a bind pose may fold the limbs together.
  std::vector<Vec3> pose = rest;
  if (poses.frames > 0)
    for (int i = 0; i < poses.points(); ++i) pose[i] = poses.position(0, i);
  // Forward: from the tail (or the root) towards the head.
  Vec3 forward = Vec3::UnitZ(), back = pose[0];
  for (const Candidate& c : cands)
    if (c.guess.role == Role::Tail) back = pose[effector_joint(c)];
  for (const Candidate& c : cands)
    if (c.guess.role == Role::Head) {
      Vec3 d = pose[effector_joint(c)] - back;
      d.y() = 0;
      if (d.norm() > 1e-6 * size) forward = d.normalized();
    }
  // Legs the names leave unplaced split about their own centre: front half fore, back half hind.
  Vec3 legs_centre = Vec3::Zero();
  int unplaced = 0;
  for (const Candidate& c : cands)
    if (!c.guess.role) legs_centre += pose[effector_joint(c)], ++unplaced;
  if (unplaced) legs_centre /= unplaced;
  for (const Candidate& c : cands) {
    Effector e;
    e.joint = effector_joint(c);
    e.side = c.guess.side;
    e.reason = c.reason;
    if (c.guess.role) {
      e.role = *c.guess.role;
    } else {  // a leg the names leave unplaced: hind when the creature has hands, else by position
      const double ahead = (pose[e.joint] - legs_centre).dot(forward);
      e.role = (!has_hands && ahead > 0.05 * size) ? Role::Forelimb : Role::Hindlimb;
      if (!has_hands) e.reason += "+geometry";
    }
    if (e.side == Side::Center && e.role != Role::Head && e.role != Role::Tail) {
      const Vec3 lateral = Vec3::UnitY().cross(forward);  // points to the creature's left
      const double x = (pose[e.joint] - pose[0]).dot(lateral);
      if (std::abs(x) > 0.02 * size) e.side = x > 0 ? Side::Left : Side::Right;
    }
    const bool limb = e.role == Role::Forelimb || e.role == Role::Hindlimb;
    e.foot = limb && !c.guess.wing && (c.guess.leg || e.role == Role::Hindlimb || reaches_ground(e.joint));
    roles.effectors.push_back(e);
  }
  // 4. A user's file has the last word.
  if (overrides) {
    if (!overrides->effectors.empty()) {
      roles.effectors.clear();
      for (const RoleOverrides::Entry& entry : overrides->effectors) {
        Effector e;
        e.role = entry.role;
        e.side = entry.side;
        e.joint = skel.find(entry.joint);
        if (e.joint < 0) throw Error("roles override: no joint named '" + entry.joint + "'");
        e.foot = e.role == Role::Hindlimb || (e.role == Role::Forelimb && reaches_ground(e.joint));
        e.reason = "override";
        roles.effectors.push_back(e);
      }
    }
    if (overrides->feet) {
      for (Effector& e : roles.effectors) e.foot = false;
      for (const std::string& name : *overrides->feet) {
        const int j = skel.find(name);
        if (j < 0) throw Error("roles override: feet: no joint named '" + name + "'");
        auto it = std::find_if(roles.effectors.begin(), roles.effectors.end(), [&](const Effector& e) { return e.joint == j; });
        if (it == roles.effectors.end()) {
          Effector e;
          e.joint = j;
          e.role = Role::Hindlimb;
          e.reason = "override";
          roles.effectors.push_back(e);
          it = roles.effectors.end() - 1;
        }
        it->foot = true;
      }
    }
  }
  std::stable_sort(roles.effectors.begin(), roles.effectors.end(), [&](const Effector& a, const Effector& b) {
    static const int rank[] = {0, 2, 3, 1, 4};  // head, tail, forelimb, hindlimb, other
    if (rank[static_cast<int>(a.role)] != rank[static_cast<int>(b.role)])
      return rank[static_cast<int>(a.role)] < rank[static_cast<int>(b.role)];
    if (side_rank(a.side) != side_rank(b.side)) return side_rank(a.side) < side_rank(b.side);
    return (pose[a.joint] - pose[0]).dot(forward) > (pose[b.joint] - pose[0]).dot(forward);
  });
  return roles;
}

RoleOverrides RoleOverrides::read(const std::string& path) {
  toml::table table;
  try {
    table = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw Error(path + ":" + std::to_string(e.source().begin.line) + ": " + std::string(e.description()));
  }
  RoleOverrides out;
  if (const toml::node* feet = table.get("feet")) {
    const toml::array* list = feet->as_array();
    if (!list) throw Error(path + ": 'feet' must be an array of joint names");
    out.feet.emplace();
    for (const toml::node& n : *list) {
      if (!n.is_string()) throw Error(path + ": 'feet' must hold joint names (strings)");
      out.feet->push_back(n.as_string()->get());
    }
  }
  if (const toml::table* effectors = table["effectors"].as_table()) {
    for (const auto& [key, node] : *effectors) {
      RoleOverrides::Entry e;
      e.joint = std::string(key.str());
      const std::string& name = e.joint;
      try {
        if (node.is_string()) {
          e.role = parse_role(node.as_string()->get());
        } else if (const toml::table* t = node.as_table()) {
          e.role = parse_role(t->get("role") && t->get("role")->is_string() ? t->get("role")->as_string()->get() : "");
          if (const toml::node* s = t->get("side")) e.side = parse_side(s->is_string() ? s->as_string()->get() : "");
        } else {
          throw Error("expected a role name or { role = …, side = … }");
        }
      } catch (const Error& err) {
        throw Error(path + ":" + std::to_string(node.source().begin.line) + ": effectors." + name + ": " + err.what());
      }
      if (e.side == Side::Center) e.side = guess_from_names({name}).side;
      out.effectors.push_back(e);
    }
  } else if (table.get("effectors")) {
    throw Error(path + ": 'effectors' must be a table");
  }
  return out;
}

}  // namespace puppetry::motion
