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

TEST(Features, KeepEveryJointsSignAcrossTheMannClipsAndTheirMirrors) {
  // MANN's rig has local rotations far from the identity (the spine, the forelegs): signs taken
  // around the identity flipped there, up to 45 times a clip. Around the species' references none
  // do. The tail is left out: in D1_047z (frames 634–637) it spins 180° away from its mean within
  // two frames, a capture glitch that takes any hemisphere's boundary with it.
  REQUIRE_SHARED_DATA();
  const motion::Motion reference = motion::normalise(motion::read_bvh(test::shared_file("mann-dog/bvh/D1_001_KAN01_001.bvh")));
  const retarget::HeadingFrame frame = retarget::heading_frame_of(reference);
  // Mirrored clips take their signs from the mirrored frame: with the original references MANN's
  // mirrored head and shoulders flipped.
  const std::vector<int> map = motion::mirror_map_from_names(reference.skeleton);
  const int axis = motion::lateral_axis(reference.skeleton, map);
  const retarget::HeadingFrame mirrored = retarget::mirror_heading_frame(frame, map, axis);
  for (const char* clip : {"D1_047z_KAN01_004.bvh", "D1_ex04_KAN02_003.bvh", "D1_010_KAN01_004.bvh", "mirrored D1_001_KAN01_001.bvh"}) {
    const bool mirror = std::string(clip).rfind("mirrored ", 0) == 0;
    motion::Motion dog = motion::normalise(motion::read_bvh(test::shared_file(std::string("mann-dog/bvh/") + (clip + (mirror ? 9 : 0)))));
    if (mirror) dog = motion::mirror(dog, map, axis);
    const retarget::ClipFeatures f = retarget::clip_features(dog, all_joints(dog), mirror ? mirrored : frame);
    for (int j = 0; j < dog.joint_count(); ++j) {
      if (dog.skeleton.joints[j].name.rfind("Tail", 0) == 0) continue;
      const torch::Tensor q = f.features.narrow(0, j * 8, 4);
      const torch::Tensor step = (q.narrow(1, 1, q.size(1) - 1) - q.narrow(1, 0, q.size(1) - 1)).norm(2, 0);
      // A flip moves the quaternion by nearly 2; 1 would be a 60° turn in 1/60 s.
      EXPECT_LT(step.max().item<double>(), 1.0) << clip << ", joint " << dog.skeleton.joints[j].name;
    }
  }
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
