// Which source joint drives which target joint. From roles: feet by side and rank from the back
// (a human's feet meet a dog's hind paws), head to head, tail to tail, other limbs by role and
// side; a map file overrides any pairing. Target feet left without a source foot are stepped by
// the method from a matched foot, delayed in the target's gait pattern.
#pragma once
#include <string>
#include <vector>

#include "transfer/body.h"

namespace puppetry::transfer {

struct EffectorPair {
  int target = -1;       // target joint (an end effector)
  int source = -1;       // source joint; -1: none (a stepped foot, or a limb held at rest)
  bool foot = false;     // the target effector is a foot
  std::string reason;    // "side and rank from the back", "role and side", "map", "stepped", "none"
};

struct Correspondence {
  std::vector<EffectorPair> pairs;  // one per target effector, in the target's effector order
  const EffectorPair* find_target(int target_joint) const;
};

// A user's pairing, read from TOML:
//   [pairs]
//   LeftFoot = "LeftHindPaw"       # SOURCE_JOINT = "TARGET_JOINT"
struct PairMap {
  std::vector<std::pair<std::string, std::string>> pairs;  // (source joint, target joint)
  std::string origin;                                      // the file, for errors
  static PairMap read(const std::string& path);            // throws motion::Error naming file and key
};

// Throws motion::Error naming a map entry whose joint is missing on its side, a target joint that
// is not an end effector, or a target paired twice.
Correspondence correspond(const Body& source, const Body& target, const PairMap* map = nullptr);

// A line per pair, "target ← source (reason)", for logs and summaries.
std::string describe(const Correspondence& c, const Body& source, const Body& target);

}  // namespace puppetry::transfer
