#include <gtest/gtest.h>

#include <algorithm>

#include "../reference_fk.h"
#include "../test_data.h"
#include "motion/bvh.h"
#include "motion/fk.h"
#include "../fixtures.h"

using namespace puppetry::motion;

TEST(Fk, AgreesWithIndependentMatrixFkOnEverySharedFile) {
  REQUIRE_SHARED_DATA();
  for (const std::string& path : puppetry::test::shared_bvh_files()) {
    const Motion m = read_bvh(path);
    const Poses poses = forward_kinematics(m);
    const puppetry::test::ReferencePoses ref = puppetry::test::reference_fk(path);
    ASSERT_EQ(static_cast<int>(ref.frames.size()), poses.frames) << path;
    ASSERT_EQ(ref.points, poses.points()) << path;
    double worst = 0;
    for (int f = 0; f < poses.frames; ++f)
      for (int i = 0; i < poses.points(); ++i) worst = std::max(worst, (poses.position(f, i) - ref.frames[f][i]).norm());
    EXPECT_LT(worst, 1e-6) << path;  // file units: 1e-8 m for cm, 5.6e-8 m for CMU units
  }
}

TEST(Skeleton, SubtreePointsAreAJointWithEverythingBelowIt) {
  const Motion walk = puppetry::test::human_walk(1);
  const Skeleton& s = walk.skeleton;
  const int leg = s.find("LeftUpLeg");
  ASSERT_GE(leg, 0);
  const std::vector<int> p = s.subtree_points(leg);
  EXPECT_EQ(p.front(), leg);
  auto has = [&](int point) { return std::find(p.begin(), p.end(), point) != p.end(); };
  EXPECT_TRUE(has(s.find("LeftFoot")));
  EXPECT_FALSE(has(s.find("RightFoot")));
  EXPECT_FALSE(has(0));
  int end_sites = 0;
  for (int q : p) {
    if (q >= s.joint_count()) {
      ++end_sites;
      EXPECT_TRUE(has(s.end_sites[q - s.joint_count()].parent));
    } else if (q != leg) {
      EXPECT_TRUE(has(s.joints[q].parent));  // everything hangs from something in the set
    }
  }
  EXPECT_GE(end_sites, 1);  // the toe's end site
}

TEST(Fk, RootRelativeRemovesOnlyTheRootTranslation) {
  const Motion m = puppetry::test::human_walk();
  const Poses world = forward_kinematics(m), rel = forward_kinematics(m, Space::RootRelative);
  for (int f = 0; f < m.frame_count(); f += 17)
    for (int i = 0; i < world.points(); ++i)
      EXPECT_LT((world.position(f, i) - m.root_position(f) - rel.position(f, i)).norm(), 1e-12);
}

TEST(Fk, RootDualQuaternionsRoundTripToTheSameMotion) {
  const Motion m = puppetry::test::human_walk();
  const std::vector<DualQuat> dq = to_root_dual_quats(m);
  ASSERT_EQ(dq.size(), m.rotations.size());
  std::vector<Vec3> root(m.frame_count());
  for (int f = 0; f < m.frame_count(); ++f) root[f] = m.root_position(f);
  const Motion back = from_root_dual_quats(m.skeleton, dq, root, m.frame_time_s);
  const Poses a = forward_kinematics(m), b = forward_kinematics(back);
  for (size_t i = 0; i < a.positions.size(); ++i) EXPECT_LT((a.positions[i] - b.positions[i]).norm(), 1e-9);
  // The dual quaternion's translation is the joint's root-relative position.
  const Poses rel = forward_kinematics(m, Space::RootRelative);
  EXPECT_LT((dq_translation(dq[5]) - rel.position(0, 5)).norm(), 1e-12);
  // Signs are continuous over time.
  const int J = m.joint_count();
  for (int f = 1; f < m.frame_count(); ++f)
    for (int j = 0; j < J; ++j) EXPECT_GE(dot(dq[f * J + j].real, dq[(f - 1) * J + j].real), 0);
}
