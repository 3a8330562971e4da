// Skeleton-aware topology for the autoencoder: which joints pool into which, level by level, from
// the parents array alone (SparsePoser's joint pooling), down to the primal skeleton of the root
// and the end effectors; the matching unpooling; and each level's neighbourhoods.
#pragma once
#include <vector>

#include "motion/roles.h"

namespace puppetry::retarget {

struct PoolingOptions {
  int neighbour_distance = 2;  // graph distance of the joints a skeletal convolution mixes
  std::vector<int> dropped;    // joints to drop (with all below them) before pooling: fingers, toe tips
};

// One level of the plan; joints are numbered within the level, parents before children.
struct PoolLevel {
  std::vector<int> parents;                     // -1 for the root
  std::vector<int> joint;                       // each joint as a joint of the input skeleton
  std::vector<std::vector<int>> neighbours;     // within the distance, itself included, ascending
  // From the level above (empty at level 0): the finer joints averaged into each joint of this
  // level (itself and its collapsed neighbours), and the joints of this level each finer joint is
  // rebuilt from on unpooling (the mean of those it was pooled into).
  std::vector<std::vector<int>> pooled_from;
  std::vector<std::vector<int>> unpooled_from;
  int joint_count() const { return static_cast<int>(parents.size()); }
};

struct PoolingPlan {
  std::vector<PoolLevel> levels;  // [0]: the input without its dropped joints; last: the primal skeleton
  std::vector<int> joint_counts() const;
  int pooling_levels() const { return static_cast<int>(levels.size()) - 1; }
};

// `parents` of the input skeleton (parents before children, one root), `primal` the joints that
// must survive to the last level besides the root (end effectors). Joints with no primal joint at
// or below them are dropped too: a finger beyond the hand would otherwise be an end effector.
// Each level collapses, in depth-first order, every joint that is neither the root, a leaf nor
// primal and whose parent was not collapsed; a collapsed joint is averaged into its parent and
// its children. Levels follow until only the root and the primal joints remain. Throws
// motion::Error on a malformed parents array or out-of-range joints.
PoolingPlan pooling_plan(const std::vector<int>& parents, const std::vector<int>& primal, const PoolingOptions& options = {});

// The primal end effectors of a creature: its head, limbs and tail (not "other" effectors).
std::vector<int> primal_effectors(const motion::Roles& roles);

// The parents array of a skeleton.
std::vector<int> parents_of(const motion::Skeleton& skeleton);

}  // namespace puppetry::retarget
