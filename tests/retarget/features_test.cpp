// The autoencoder's features: motion → tensors → motion is exact, and turning the tensors is
// turning the motion.
#include <gtest/gtest.h>

#include "../fixtures.h"
#include "../test_data.h"
#include "motion/bvh.h"
#include "motion/edit.h"
#include "motion/fk.h"
#include "motion/normalise.h"
#include "retarget/evaluate.h"
#include "retarget/features.h"
#include "retarget/training.h"

namespace puppetry {
namespace {

double max_position_error(const motion::Motion& a, const motion::Motion& b, motion::Space space) {
  const motion::Poses pa = motion::forward_kinematics(a, space), pb = motion::forward_kinematics(b, space);
  double worst = 0;
  for (int f = 0; f < pa.frames; ++f)
    for (int j = 0; j < pa.joints; ++j) worst = std::max(worst, (pa.position(f, j) - pb.position(f, j)).norm());
  return worst;
}

std::vector<int> all_joints(const motion::Motion& m) {
  std::vector<int> j(m.joint_count());
  for (int i = 0; i < m.joint_count(); ++i) j[i] = i;
  return j;
}

TEST(Features, RoundTripTheHumanWalkExactly) {
  const motion::Motion walk = test::human_walk(2);
  const retarget::ClipFeatures f = retarget::clip_features(walk, all_joints(walk), retarget::heading_frame_of(walk));
  EXPECT_EQ(f.features.size(0), (walk.joint_count() + 1) * 8);
  const motion::Motion back = retarget::motion_from_features(walk.skeleton, all_joints(walk), f.features, f.start, f.start_yaw_rad, walk.frame_time_s);
  EXPECT_LT(max_position_error(walk, back, motion::Space::World), 1e-4);
}

TEST(Features, RoundTripTheMannDogExactly) {
  REQUIRE_SHARED_DATA();
  motion::Motion dog = motion::normalise(motion::read_bvh(test::shared_file("mann-dog/bvh/D1_001_KAN01_001.bvh")));
  dog = motion::crop(dog, 0, 300);
  const retarget::ClipFeatures f = retarget::clip_features(dog, all_joints(dog), retarget::heading_frame_of(dog));
  const motion::Motion back = retarget::motion_from_features(dog.skeleton, all_joints(dog), f.features, f.start, f.start_yaw_rad, dog.frame_time_s);
  EXPECT_LT(max_position_error(dog, back, motion::Space::World), 1e-4);
}

TEST(Features, DoNotChangeWhenTheMotionTurns) {
  const motion::Motion walk = test::human_walk(1);
  const double angle = 0.7;
  const retarget::ClipFeatures a = retarget::clip_features(walk, all_joints(walk), retarget::heading_frame_of(walk));
  const retarget::ClipFeatures b = retarget::clip_features(motion::rotate_about_up(walk, angle), all_joints(walk), retarget::heading_frame_of(walk));
  EXPECT_LT((a.features - b.features).abs().max().item<double>(), 1e-5);
  EXPECT_NEAR(std::remainder(b.start_yaw_rad - a.start_yaw_rad - angle, 2 * M_PI), 0, 1e-9);
}

TEST(Features, RoundTripATurningWalk) {
  models::GaitOptions o;
  o.seconds = 4;
  o.yaw_rate_rad_s = 1.2;  // more than a full turn: the heading wraps
  const motion::Motion walk = models::generate_gait(models::load_creature("human"), o).motion;
  const retarget::ClipFeatures f = retarget::clip_features(walk, all_joints(walk), retarget::heading_frame_of(walk));
  const motion::Motion back = retarget::motion_from_features(walk.skeleton, all_joints(walk), f.features, f.start,
                                                             f.start_yaw_rad, walk.frame_time_s);
  EXPECT_LT(max_position_error(walk, back, motion::Space::World), 1e-3);
}

TEST(Features, UnmodelledJointsFollowTheirParentsAtRest) {
  const motion::Motion walk = test::human_walk(1);
  std::vector<int> modelled = all_joints(walk);
  const int hand = walk.skeleton.find("LeftHand");
  ASSERT_GE(hand, 0);
  modelled.erase(std::find(modelled.begin(), modelled.end(), hand));
  const retarget::ClipFeatures f = retarget::clip_features(walk, modelled, retarget::heading_frame_of(walk));
  const motion::Motion back = retarget::motion_from_features(walk.skeleton, modelled, f.features, f.start, f.start_yaw_rad, walk.frame_time_s);
  for (int t = 0; t < back.frame_count(); t += 10) {
    const motion::Quat& q = back.rotation(t, hand);
    EXPECT_NEAR(std::abs(q.w), 1.0, 1e-6);
  }
}

}  // namespace
}  // namespace puppetry
