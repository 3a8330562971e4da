// Joint pooling plans from the parents array: SparsePoser's golden 22 → 14 → 9 → 6, the CMU human
// with its fingers folded away, the MANN dog with its tail, the CC0 creatures and the built-in
// ones; pooling and unpooling maps that cover every joint; neighbourhoods; bad input refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "models/creature.h"
#include "motion/bvh.h"
#include "motion/error.h"
#include "motion/normalise.h"
#include "motion/roles.h"
#include "retarget/topology.h"
#include "../test_data.h"

namespace puppetry {
namespace {

// SparsePoser's 22-joint Xsens skeleton: legs to the toes, a five-joint spine to the head, arms
// from the upper spine.
const std::vector<int> kXsensParents = {-1, 0, 1, 2, 3, 0, 5, 6, 7, 0, 9, 10, 11, 12, 11, 14, 15, 16, 11, 18, 19, 20};

// Every finer joint pools into the next level somewhere and unpools from it; a surviving joint is
// its own only source.
void expect_consistent(const retarget::PoolingPlan& plan) {
  for (size_t l = 1; l < plan.levels.size(); ++l) {
    const retarget::PoolLevel& fine = plan.levels[l - 1];
    const retarget::PoolLevel& coarse = plan.levels[l];
    ASSERT_EQ(coarse.unpooled_from.size(), fine.joint.size());
    std::vector<int> seen(fine.joint_count(), 0);
    for (const std::vector<int>& from : coarse.pooled_from) {
      for (int j : from) ++seen[j];
    }
    for (int j = 0; j < fine.joint_count(); ++j) {
      EXPECT_GE(seen[j], 1) << "level " << l << " joint " << j;
      ASSERT_FALSE(coarse.unpooled_from[j].empty());
      const auto kept = std::find(coarse.joint.begin(), coarse.joint.end(), fine.joint[j]);
      if (kept != coarse.joint.end()) {
        EXPECT_EQ(coarse.unpooled_from[j], std::vector<int>{static_cast<int>(kept - coarse.joint.begin())});
      }
    }
  }
}

std::vector<std::string> names_of(const motion::Skeleton& s, const retarget::PoolLevel& level) {
  std::vector<std::string> out;
  for (int j : level.joint) out.push_back(s.joints[j].name);
  return out;
}

struct Clip {
  motion::Motion motion;
  motion::Roles roles;
};
Clip read(const std::string& relative) {
  Clip c{motion::normalise(motion::read_bvh(test::shared_file(relative))), {}};
  c.roles = motion::detect_roles(c.motion);
  return c;
}
retarget::PoolingPlan plan_of(const motion::Skeleton& s, const motion::Roles& roles) {
  return retarget::pooling_plan(retarget::parents_of(s), retarget::primal_effectors(roles));
}

TEST(Pooling, SparsePosersXsensSkeletonPools22To14To9To6) {
  const retarget::PoolingPlan plan = retarget::pooling_plan(kXsensParents, {4, 8, 13, 17, 21});
  EXPECT_EQ(plan.joint_counts(), (std::vector<int>{22, 14, 9, 6}));
  // The primal skeleton is SparsePoser's tracker set.
  EXPECT_EQ(plan.levels.back().joint, (std::vector<int>{0, 4, 8, 13, 17, 21}));
  EXPECT_EQ(plan.levels[1].joint, (std::vector<int>{0, 2, 4, 6, 8, 10, 12, 13, 14, 16, 17, 18, 20, 21}));
  // A collapsed joint is averaged into its parent and its children: the upper leg (1) into the
  // hips and the knee, the upper spine (11) into the lower spine, the neck and both shoulders.
  const retarget::PoolLevel& l1 = plan.levels[1];
  EXPECT_EQ(l1.pooled_from[0], (std::vector<int>{0, 1, 5, 9}));
  EXPECT_EQ(l1.pooled_from[1], (std::vector<int>{1, 2, 3}));  // joint 2: itself, its parent 1, its child 3
  EXPECT_EQ(l1.unpooled_from[11], (std::vector<int>{5, 6, 8, 11}));  // into 10, 12, 14, 18
  expect_consistent(plan);
  // Distance 2 on the primal skeleton (a star around the root) reaches everything.
  for (const std::vector<int>& n : plan.levels.back().neighbours) EXPECT_EQ(n.size(), 6u);
  // On the full skeleton, the knee of the left leg (2) sees the hips to its toe.
  EXPECT_EQ(plan.levels[0].neighbours[2], (std::vector<int>{0, 1, 2, 3, 4}));
}

TEST(Pooling, JointsBeyondThePrimalEffectorsAreFoldedAwayOrDroppedOnRequest) {
  // Fingers under each hand: three more joints per side, which every-leaf pooling would keep.
  std::vector<int> parents = kXsensParents;
  for (int hand : {17, 21}) {
    parents.push_back(hand);
    parents.push_back(static_cast<int>(parents.size()) - 1);
    parents.push_back(hand);
  }
  const retarget::PoolingPlan folded = retarget::pooling_plan(parents, {4, 8, 13, 17, 21});
  EXPECT_EQ(folded.joint_counts(), (std::vector<int>{22, 14, 9, 6}));
  // Dropping the toes makes the feet the ends of the legs.
  retarget::PoolingOptions o;
  o.dropped = {4, 8};
  const retarget::PoolingPlan no_toes = retarget::pooling_plan(kXsensParents, {3, 7, 13, 17, 21}, o);
  EXPECT_EQ(no_toes.levels.front().joint_count(), 20);
  EXPECT_EQ(no_toes.levels.back().joint, (std::vector<int>{0, 3, 7, 13, 17, 21}));
  expect_consistent(no_toes);
}

TEST(Pooling, BadInputIsRefused) {
  EXPECT_THROW(retarget::pooling_plan({}, {}), motion::Error);
  EXPECT_THROW(retarget::pooling_plan({-1, 0, 5}, {2}), motion::Error);   // parent after child
  EXPECT_THROW(retarget::pooling_plan({-1, -1}, {1}), motion::Error);     // two roots
  EXPECT_THROW(retarget::pooling_plan(kXsensParents, {22}), motion::Error);
  retarget::PoolingOptions o;
  o.dropped = {0};
  EXPECT_THROW(retarget::pooling_plan(kXsensParents, {4}, o), motion::Error);
  o = {};
  o.neighbour_distance = -1;
  EXPECT_THROW(retarget::pooling_plan(kXsensParents, {4}, o), motion::Error);
}

TEST(PoolingShared, CmuHumanPools25To16To11To6WithoutItsFingers) {
  REQUIRE_SHARED_DATA();
  const Clip c = read("cmu-cgspeed-mb/02_01.bvh");
  ASSERT_EQ(c.motion.skeleton.joint_count(), 31);
  const retarget::PoolingPlan plan = plan_of(c.motion.skeleton, c.roles);
  EXPECT_EQ(plan.joint_counts(), (std::vector<int>{25, 16, 11, 6}));
  EXPECT_EQ(names_of(c.motion.skeleton, plan.levels.back()),
            (std::vector<std::string>{"Hips", "LeftToeBase", "RightToeBase", "Head", "LeftHand", "RightHand"}));
  expect_consistent(plan);
}

TEST(PoolingShared, MannDogPoolsWithItsTail) {
  REQUIRE_SHARED_DATA();
  const Clip c = read("mann-dog/bvh/D1_047z_KAN01_004.bvh");
  const retarget::PoolingPlan plan = plan_of(c.motion.skeleton, c.roles);
  EXPECT_EQ(plan.joint_counts(), (std::vector<int>{21, 12, 9, 7}));
  EXPECT_EQ(names_of(c.motion.skeleton, plan.levels.back()),
            (std::vector<std::string>{"Hips", "Head", "LeftHand", "RightHand", "LeftFoot", "RightFoot", "Tail1"}));
  expect_consistent(plan);
}

TEST(Pooling, BuiltInCreaturesPoolToTheirRootAndEndEffectors) {
  struct Expected {
    const char* creature;
    std::vector<int> counts;
    std::vector<std::string> primal;
  };
  const std::vector<Expected> cases = {
      {"human", {22, 14, 9, 6}, {"Hips", "Head", "LeftHand", "RightHand", "LeftToeBase", "RightToeBase"}},
      {"dog", {21, 12, 9, 7}, {"Hips", "Head", "LeftHand", "RightHand", "LeftFoot", "RightFoot", "Tail1"}},
      {"hexapod", {20, 14, 8}, {"Thorax", "Head", "LeftFrontTibia", "RightFrontTibia", "LeftMiddleTibia", "RightMiddleTibia",
                                "LeftHindTibia", "RightHindTibia"}},
  };
  for (const Expected& e : cases) {
    const models::Creature c = models::load_creature(e.creature);
    const retarget::PoolingPlan plan = plan_of(c.skeleton, c.roles());
    EXPECT_EQ(plan.joint_counts(), e.counts) << e.creature;
    EXPECT_EQ(names_of(c.skeleton, plan.levels.back()), e.primal) << e.creature;
    expect_consistent(plan);
  }
}

TEST(PoolingShared, Cc0CreaturesPoolToTheirRootAndEndEffectors) {
  REQUIRE_SHARED_DATA();
  struct Expected {
    const char* file;
    std::vector<int> counts;  // the file's joints less those beyond the primal effectors, then each level
    size_t primal;
  };
  const std::vector<Expected> cases = {
      {"mesh2motion-cc0/bvh/bird_Flap.bvh", {34, 18, 12, 7}, 7},
      {"mesh2motion-cc0/bvh/fox_Idle.bvh", {38, 23, 15, 9, 7}, 7},
      {"mesh2motion-cc0/bvh/horse_Idle.bvh", {41, 24, 13, 9, 7}, 7},
      {"mesh2motion-cc0/bvh/snake_Idle.bvh", {27, 15, 9, 6, 5, 4}, 4},
      {"mesh2motion-cc0/bvh/spider_Attack.bvh", {50, 31, 19, 11}, 11},
      {"mesh2motion-cc0/bvh/human_Idle_Loop.bvh", {22, 14, 9, 6}, 6},
  };
  for (const Expected& e : cases) {
    const Clip c = read(e.file);
    const retarget::PoolingPlan plan = plan_of(c.motion.skeleton, c.roles);
    EXPECT_EQ(plan.joint_counts(), e.counts) << e.file;
    EXPECT_EQ(plan.levels.back().joint_count(), static_cast<int>(e.primal)) << e.file;
    // The last level is the root and the primal effectors, nothing else.
    std::vector<int> expected = retarget::primal_effectors(c.roles);
    expected.push_back(c.roles.root);
    std::vector<int> got = plan.levels.back().joint;
    std::sort(expected.begin(), expected.end());
    std::sort(got.begin(), got.end());
    EXPECT_EQ(got, expected) << e.file;
    expect_consistent(plan);
  }
}

}  // namespace
}  // namespace puppetry
