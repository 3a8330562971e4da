#include "retarget/topology.h"

#include <algorithm>
#include <functional>
#include <queue>
#include <string>

#include "motion/error.h"

namespace puppetry::retarget {

namespace {

void check_parents(const std::vector<int>& parents) {
  if (parents.empty()) throw motion::Error("pooling plan: the skeleton has no joints");
  if (parents[0] != -1) throw motion::Error("pooling plan: joint 0 must be the root (parent -1)");
  for (size_t j = 1; j < parents.size(); ++j) {
    if (parents[j] < 0 || parents[j] >= static_cast<int>(j)) {
      throw motion::Error("pooling plan: joint " + std::to_string(j) + " has parent " + std::to_string(parents[j]) +
                          "; parents must come before their children and only joint 0 is a root");
    }
  }
}

std::vector<std::vector<int>> children_of(const std::vector<int>& parents) {
  std::vector<std::vector<int>> children(parents.size());
  for (size_t j = 1; j < parents.size(); ++j) children[parents[j]].push_back(static_cast<int>(j));
  return children;
}

// Joints within `distance` edges of each joint (breadth first over the undirected tree).
std::vector<std::vector<int>> neighbourhoods(const std::vector<int>& parents, int distance) {
  const std::vector<std::vector<int>> children = children_of(parents);
  const int n = static_cast<int>(parents.size());
  std::vector<std::vector<int>> out(n);
  for (int j = 0; j < n; ++j) {
    std::vector<int> depth(n, -1);
    std::queue<int> todo;
    depth[j] = 0;
    todo.push(j);
    while (!todo.empty()) {
      const int k = todo.front();
      todo.pop();
      out[j].push_back(k);
      if (depth[k] == distance) continue;
      std::vector<int> next = children[k];
      if (parents[k] >= 0) next.push_back(parents[k]);
      for (int m : next) {
        if (depth[m] < 0) depth[m] = depth[k] + 1, todo.push(m);
      }
    }
    std::sort(out[j].begin(), out[j].end());
  }
  return out;
}

}  // namespace

std::vector<int> PoolingPlan::joint_counts() const {
  std::vector<int> counts;
  for (const PoolLevel& level : levels) counts.push_back(level.joint_count());
  return counts;
}

PoolingPlan pooling_plan(const std::vector<int>& parents, const std::vector<int>& primal, const PoolingOptions& o) {
  check_parents(parents);
  const int n = static_cast<int>(parents.size());
  if (o.neighbour_distance < 0) throw motion::Error("pooling plan: neighbour_distance must not be negative");
  std::vector<bool> is_primal(n, false), dropped(n, false), needed(n, false);
  for (int j : primal) {
    if (j < 0 || j >= n) throw motion::Error("pooling plan: primal joint " + std::to_string(j) + " is not in the skeleton");
    is_primal[j] = true;
  }
  for (int j : o.dropped) {
    if (j <= 0 || j >= n) throw motion::Error("pooling plan: cannot drop joint " + std::to_string(j) + " (not in the skeleton, or the root)");
    dropped[j] = true;
  }
  for (int j = 1; j < n; ++j) dropped[j] = dropped[j] || dropped[parents[j]];
  // Keep what leads to a primal joint.
  for (int j = n - 1; j >= 0; --j) {
    if (dropped[j]) continue;
    needed[j] = needed[j] || is_primal[j] || j == 0;
    if (needed[j] && j > 0) needed[parents[j]] = true;
  }
  PoolLevel level0;
  std::vector<int> index(n, -1);
  for (int j = 0; j < n; ++j) {
    if (!needed[j]) continue;
    index[j] = level0.joint_count();
    level0.joint.push_back(j);
    level0.parents.push_back(j == 0 ? -1 : index[parents[j]]);
  }
  PoolingPlan plan;
  plan.levels.push_back(std::move(level0));
  while (true) {
    const PoolLevel& fine = plan.levels.back();
    const int m = fine.joint_count();
    const std::vector<std::vector<int>> children = children_of(fine.parents);
    std::vector<bool> collapsed(m, false);
    // Depth first from the root: parents are decided before their children.
    std::function<void(int)> visit = [&](int j) {
      const bool leaf = children[j].empty();
      if (j != 0 && !leaf && !is_primal[fine.joint[j]] && !collapsed[fine.parents[j]]) collapsed[j] = true;
      for (int c : children[j]) visit(c);
    };
    visit(0);
    if (std::none_of(collapsed.begin(), collapsed.end(), [](bool c) { return c; })) break;
    PoolLevel coarse;
    std::vector<int> coarse_of(m, -1);
    for (int j = 0; j < m; ++j) {
      if (collapsed[j]) continue;
      coarse_of[j] = coarse.joint_count();
      coarse.joint.push_back(fine.joint[j]);
      int p = fine.parents[j];
      while (p >= 0 && collapsed[p]) p = fine.parents[p];
      coarse.parents.push_back(p < 0 ? -1 : coarse_of[p]);
    }
    coarse.pooled_from.resize(coarse.joint_count());
    coarse.unpooled_from.resize(m);
    for (int j = 0; j < m; ++j) {
      if (!collapsed[j]) {
        coarse.pooled_from[coarse_of[j]].push_back(j);
        coarse.unpooled_from[j].push_back(coarse_of[j]);
        continue;
      }
      // A collapsed joint's parent and children all survive (a child of a collapsed joint is not collapsed).
      std::vector<int> into = {coarse_of[fine.parents[j]]};
      for (int c : children[j]) into.push_back(coarse_of[c]);
      for (int k : into) coarse.pooled_from[k].push_back(j);
      std::sort(into.begin(), into.end());
      coarse.unpooled_from[j] = into;
    }
    for (std::vector<int>& from : coarse.pooled_from) std::sort(from.begin(), from.end());
    plan.levels.push_back(std::move(coarse));
  }
  for (PoolLevel& level : plan.levels) level.neighbours = neighbourhoods(level.parents, o.neighbour_distance);
  return plan;
}

std::vector<int> primal_effectors(const motion::Roles& roles) {
  std::vector<int> out;
  for (const motion::Effector& e : roles.effectors) {
    if (e.role != motion::Role::Other) out.push_back(e.joint);
  }
  return out;
}

std::vector<int> parents_of(const motion::Skeleton& skeleton) {
  std::vector<int> parents;
  for (const motion::Joint& j : skeleton.joints) parents.push_back(j.parent);
  return parents;
}

}  // namespace puppetry::retarget
