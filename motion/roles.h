// Roles: which end effectors are the head, forelimbs, hindlimbs, tail; which of them are feet.
// Decided from names first (any common convention), then from geometry; overridable by a file.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "motion/motion.h"

namespace puppetry::motion {

enum class Role { Head, Forelimb, Hindlimb, Tail, Other };
enum class Side { Center, Left, Right };
const char* role_name(Role role);  // "head", "forelimb", "hindlimb", "tail", "other"
const char* side_name(Side side);  // "center", "left", "right"
Role parse_role(const std::string& text);  // throws Error
Side parse_side(const std::string& text);  // throws Error

struct Effector {
  int joint = -1;
  Role role = Role::Other;
  Side side = Side::Center;
  bool foot = false;  // carries weight in locomotion: contacts are labelled for it
  std::string reason;  // how it was decided ("name", "geometry", "override")
};

struct Roles {
  int root = 0;
  std::vector<Effector> effectors;  // head, tail, forelimbs, hindlimbs, other; left before right; front first
  std::vector<int> feet() const;    // joints of the foot effectors, in effector order
  const Effector* find(Role role, Side side = Side::Center) const;
};

// A user's correction, read from TOML:
//   feet = ["LeftHand", "RightHand"]            # replaces the detected feet
//   [effectors]                                  # replaces the detected effectors
//   Head = "head"
//   LeftHand = { role = "forelimb", side = "left" }
struct RoleOverrides {
  struct Entry {
    std::string joint;  // resolved against the skeleton when applied
    Role role = Role::Other;
    Side side = Side::Center;
  };
  std::vector<Entry> effectors;
  std::optional<std::vector<std::string>> feet;
  static RoleOverrides read(const std::string& path);  // throws Error naming the file and key
};

// Name-only evidence about one limb chain: what its words say.
struct NameGuess {
  std::optional<Role> role;  // unset when the names say nothing
  Side side = Side::Center;
  bool leg = false;          // leg words (leg, foot, toe, paw, hoof, …): a weight-bearing limb
  bool wing = false;         // a wing is a forelimb that never bears weight
};
NameGuess guess_from_names(const std::vector<std::string>& names);
// Names of the joints of the limb ending at `tip` (Skeleton::limb_chain), tip first.
std::vector<std::string> limb_names(const Skeleton& skeleton, int tip);
// Splits a joint name into lower-case words: "LHipJoint" → l, hip, joint; "DEF-f_index.03.L" → def, f, index, 03, l.
std::vector<std::string> name_words(const std::string& name);

// Detects roles on a motion in the canonical frame (Y-up; any length unit).
Roles detect_roles(const Motion& motion, const RoleOverrides* overrides = nullptr);

// Rest length of the limb ending at `joint`: bone lengths from it up to where the limb leaves the body.
double limb_length(const Skeleton& skeleton, int joint);
// Mean limb length over the feet (0 when there are none).
double leg_length(const Skeleton& skeleton, const Roles& roles);

}  // namespace puppetry::motion
