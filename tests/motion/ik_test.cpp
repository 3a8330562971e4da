#include "motion/ik.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "../fixtures.h"
#include "motion/bvh.h"
#include "motion/error.h"
#include "motion/fk.h"
#include "motion/normalise.h"
#include "../test_data.h"

namespace {

using namespace puppetry;
using motion::Vec3;

bool same(const motion::Quat& a, const motion::Quat& b) { return a.w == b.w && a.x == b.x && a.y == b.y && a.z == b.z; }

// Every joint but the root turned by its own fixed random rotation of about `degrees`.
motion::Motion bent(const motion::Motion& m, double degrees, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0, 1);
  motion::Motion out = m;
  for (int j = 1; j < m.joint_count(); ++j) {
    const Vec3 axis = Vec3(n(rng), n(rng), n(rng)).normalized();
    const motion::Quat turn = motion::from_angle_axis(degrees * M_PI / 180, axis);
    for (int f = 0; f < m.frame_count(); ++f) out.rotation(f, j) = motion::normalize(motion::mul(m.rotation(f, j), turn));
  }
  return out;
}

motion::IkTargets targets_of(const motion::Motion& m, const std::vector<int>& joints) {
  const motion::Poses p = motion::forward_kinematics(m);
  motion::IkTargets t;
  t.joints = joints;
  for (int f = 0; f < m.frame_count(); ++f)
    for (int j : joints) t.positions_m.push_back(p.position(f, j));
  return t;
}

// Mean distance of every joint from its place in `truth`, in metres.
double pose_error_m(const motion::Motion& a, const motion::Motion& truth) {
  const motion::Poses pa = motion::forward_kinematics(a), pt = motion::forward_kinematics(truth);
  double sum = 0;
  for (int f = 0; f < a.frame_count(); ++f)
    for (int j = 0; j < a.joint_count(); ++j) sum += (pa.position(f, j) - pt.position(f, j)).norm();
  return sum / (a.frame_count() * a.joint_count());
}

TEST(Ik, ABentCmuClipReachesItsOwnEndEffectorsAndComesBackTowardItsPose) {
  REQUIRE_SHARED_DATA();
  const motion::Motion truth = motion::normalise(motion::read_bvh(test::shared_file("cmu-cgspeed-mb/07_04.bvh")));
  std::vector<int> effectors;
  for (const char* name : {"Head", "LeftHand", "RightHand", "LeftToeBase", "RightToeBase"}) {
    effectors.push_back(truth.skeleton.find(name));
    ASSERT_GE(effectors.back(), 0) << name;
  }
  motion::Motion m = bent(truth, 12, 1);
  const double before_m = pose_error_m(m, truth);
  motion::IkOptions one_thread, three_threads;
  one_thread.threads = 1;
  three_threads.threads = 3;
  motion::Motion alone = m;
  const motion::IkSummary s = motion::solve_ik(m, targets_of(truth, effectors), three_threads);
  const motion::IkSummary s1 = motion::solve_ik(alone, targets_of(truth, effectors), one_thread);
  for (size_t i = 0; i < m.rotations.size(); ++i) ASSERT_TRUE(same(m.rotations[i], alone.rotations[i])) << "the thread count changes nothing";
  EXPECT_EQ(s.iterations, s1.iterations);
  EXPECT_EQ(s.mean_miss_m, s1.mean_miss_m);
  const double after_m = pose_error_m(m, truth);
  std::printf("CMU 07_04, joints bent 12°: pose error %.2f → %.2f cm; effectors missed by %.3f mm on average, %.3f mm at most; "
              "%.1f iterations a frame\n",
              before_m * 100, after_m * 100, s.mean_miss_m * 1e3, s.max_miss_m * 1e3, double(s.iterations) / s.frames);
  EXPECT_EQ(s.frames, truth.frame_count());
  EXPECT_LT(s.max_miss_m, 1e-3);
  EXPECT_LT(after_m, 0.6 * before_m);  // the joints between root and effectors share the way back
  // The root is not movable by default: its rotation and place are the caller's.
  for (int f = 0; f < m.frame_count(); ++f) {
    EXPECT_TRUE(same(m.rotation(f, 0), truth.rotation(f, 0)));
    EXPECT_EQ(m.translation(f, 0), truth.translation(f, 0));
  }
  m.validate();
}

TEST(Ik, OnlyMovableJointsTurnAndAnOutOfReachTargetIsMetAsNearAsTheChainGoes) {
  const motion::Motion walk = test::human_walk(1);
  const int hand = walk.skeleton.find("LeftHand");
  ASSERT_GE(hand, 0);
  motion::IkOptions options;
  options.movable.assign(walk.joint_count(), false);
  for (int j : walk.skeleton.chain(hand, walk.skeleton.find("LeftShoulder"))) options.movable[j] = true;
  // Ten metres straight up from the shoulder: the arm can only point at it.
  const motion::Poses p = motion::forward_kinematics(walk);
  motion::IkTargets far;
  far.joints = {hand};
  const int shoulder = walk.skeleton.find("LeftShoulder");
  for (int f = 0; f < walk.frame_count(); ++f) far.positions_m.push_back(p.position(f, shoulder) + Vec3(0, 10, 0));
  motion::Motion m = walk;
  options.max_iterations = 50;  // a far target is the slow case: no joint turns more than 0.3 rad a step
  const motion::IkSummary s = motion::solve_ik(m, far, options);
  double reach_m = 0;
  for (int j = hand; j != shoulder; j = walk.skeleton.joints[j].parent) reach_m += walk.skeleton.bone_length(j);
  EXPECT_GT(s.mean_miss_m, 10 - reach_m);
  EXPECT_LT(s.mean_miss_m, 10 - reach_m + 0.05) << "the arm all but straight";
  const motion::Poses solved = motion::forward_kinematics(m);
  for (int f = 0; f < m.frame_count(); ++f) {
    const Vec3 arm = solved.position(f, hand) - solved.position(f, shoulder);
    ASSERT_GT(arm.y(), 0.85 * reach_m) << "frame " << f << ": the arm is raised toward the target";
  }
  for (int f = 0; f < m.frame_count(); ++f)
    for (int j = 0; j < m.joint_count(); ++j)
      if (!options.movable[j]) {
        ASSERT_TRUE(same(m.rotation(f, j), walk.rotation(f, j))) << j;
      }
  m.validate();
}

TEST(Ik, RefusesImpossibleOptionsAndTargetsNamingTheField) {
  const motion::Motion walk = test::human_walk(0.5);
  const int hand = walk.skeleton.find("LeftHand");
  motion::IkTargets t = targets_of(walk, {hand});
  auto refused = [&](const motion::IkTargets& targets, const motion::IkOptions& o, const std::string& says) {
    motion::Motion m = walk;
    try {
      motion::solve_ik(m, targets, o);
      ADD_FAILURE() << "accepted; expected: " << says;
    } catch (const motion::Error& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  motion::IkOptions o;
  o.rotation_weight_per_rad = 0;
  refused(t, o, "rotation_weight_per_rad");
  o = {};
  o.position_weight_per_m = std::numeric_limits<double>::quiet_NaN();
  refused(t, o, "position_weight_per_m");
  o = {};
  o.max_iterations = 0;
  refused(t, o, "max_iterations");
  o = {};
  o.movable = {true, false};
  refused(t, o, "movable has 2 entries");
  motion::IkTargets bad = t;
  bad.positions_m[3].y() = std::numeric_limits<double>::infinity();
  refused(bad, {}, "the target of LeftHand at frame 3 is not finite");
  bad = t;
  bad.positions_m.pop_back();
  refused(bad, {}, "target positions for");
  bad = targets_of(walk, {hand, hand});
  refused(bad, {}, "has two targets");
  bad.joints = {walk.joint_count() + static_cast<int>(walk.skeleton.end_sites.size())};  // past the last end site
  bad.positions_m.resize(walk.frame_count());
  refused(bad, {}, "is not in the");
  o = {};
  o.ranges.resize(3);
  refused(t, o, "ranges has 3 entries");
  o.ranges.assign(walk.joint_count(), {});
  o.ranges[hand].lo_rad[1] = 1, o.ranges[hand].hi_rad[1] = -1;
  refused(t, o, "the range of LeftHand about its y axis");
}

// A sole that is an end site (a hexapod's tibia tip) is a target like a joint: the joint it hangs
// from turns too.
TEST(Ik, PlacesAnEndSiteTurningTheJointItHangsFrom) {
  const motion::Motion walk = test::human_walk(0.5);
  const int J = walk.joint_count();
  int site = -1;
  for (size_t e = 0; e < walk.skeleton.end_sites.size(); ++e)
    if (walk.skeleton.joints[walk.skeleton.end_sites[e].parent].name == "LeftToeBase") site = J + static_cast<int>(e);
  ASSERT_GE(site, J);
  const motion::Poses p = motion::forward_kinematics(walk);
  motion::IkTargets t;
  t.joints = {site};
  for (int f = 0; f < walk.frame_count(); ++f) t.positions_m.push_back(p.position(f, site) + Vec3(0.03, -0.02, 0.02));
  motion::Motion m = walk;
  const motion::IkSummary s = motion::solve_ik(m, t, {});
  EXPECT_LT(s.max_miss_m, 1e-3);
  const int toe = walk.skeleton.end_sites[site - J].parent;
  double turned = 0;
  for (int f = 0; f < m.frame_count(); ++f) turned = std::max(turned, motion::angle_between(m.rotation(f, toe), walk.rotation(f, toe)));
  EXPECT_GT(turned, 1e-3) << "the toe's own joint takes part";
}

// Joint ranges: every step is projected into them, so the solution keeps them even where the
// target asks for more, and misses instead.
TEST(Ik, KeepsJointRangesAndMissesWhatTheyForbid) {
  const motion::Motion walk = test::human_walk(0.5);
  const int hand = walk.skeleton.find("LeftHand"), elbow = walk.skeleton.find("LeftForeArm");
  const motion::Poses p = motion::forward_kinematics(walk);
  motion::IkTargets t;
  t.joints = {hand};
  const int shoulder = walk.skeleton.find("LeftArm");
  for (int f = 0; f < walk.frame_count(); ++f)  // the hand brought to the shoulder: the elbow must fold
    t.positions_m.push_back(p.position(f, shoulder) + 0.3 * (p.position(f, hand) - p.position(f, shoulder)));
  motion::IkOptions o;
  o.ranges.assign(walk.joint_count(), {});
  for (int a = 0; a < 3; ++a) o.ranges[elbow].lo_rad[a] = -0.2, o.ranges[elbow].hi_rad[a] = 0.2;
  motion::Motion free_arm = walk, held = walk;
  const motion::IkSummary free_summary = motion::solve_ik(free_arm, t, {});
  const motion::IkSummary held_summary = motion::solve_ik(held, t, o);
  EXPECT_LT(free_summary.mean_miss_m, 0.01);
  EXPECT_GT(held_summary.mean_miss_m, 3 * free_summary.mean_miss_m + 0.01);
  const motion::EulerOrder order = walk.skeleton.joints[elbow].rotation_order();
  for (int f = 0; f < held.frame_count(); ++f) {
    const Vec3 angles = motion::to_euler(held.rotation(f, elbow), order);
    for (int i = 0; i < 3; ++i) ASSERT_LE(std::abs(angles[i]), 0.2 + 1e-6) << "frame " << f << " angle " << i;
  }
}

}  // namespace
