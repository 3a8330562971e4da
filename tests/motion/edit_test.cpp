#include <gtest/gtest.h>

#include "../test_data.h"
#include "motion/bvh.h"
#include "motion/edit.h"
#include "motion/error.h"
#include "motion/fk.h"
#include "../fixtures.h"

using namespace puppetry::motion;

namespace {

double worst_point_error(const Poses& a, const Poses& b) {
  double worst = 0;
  for (size_t i = 0; i < a.positions.size(); ++i) worst = std::max(worst, (a.positions[i] - b.positions[i]).norm());
  return worst;
}

}  // namespace

TEST(Edit, MirrorMapFindsEveryNamingConvention) {
  Skeleton s;
  const char* names[] = {"Hips", "LeftArm", "RightArm", "LHipJoint", "RHipJoint", "hand.L", "hand.R",
                         "leg_a_tip_l", "leg_a_tip_r", "Ear_L", "Ear_R", "leg_l_upper", "leg_r_upper", "Spine"};
  for (const char* n : names) s.joints.push_back({n, s.joints.empty() ? -1 : 0, Vec3::Zero(), {}});
  const std::vector<int> map = mirror_map_from_names(s);
  for (int j = 1; j + 1 < s.joint_count(); j += 2) {
    EXPECT_EQ(map[j], j + 1) << names[j];
    EXPECT_EQ(map[j + 1], j) << names[j + 1];
  }
  EXPECT_EQ(map[0], 0);
  EXPECT_EQ(map[13], 13);
}

TEST(Edit, MirrorReflectsWorldPositionsOntoPartners) {
  const Motion m = puppetry::test::human_walk();  // a symmetric skeleton: mirroring is exact
  const std::vector<int> map = mirror_map_from_names(m.skeleton);
  const int axis = lateral_axis(m.skeleton, map);
  ASSERT_EQ(axis, 0);
  const Motion r = mirror(m, map, axis);
  const Poses a = forward_kinematics(m), b = forward_kinematics(r);
  for (int f = 0; f < m.frame_count(); f += 7)
    for (int j = 0; j < m.joint_count(); ++j) {
      Vec3 expected = a.position(f, map[j]);
      expected.x() = -expected.x();
      EXPECT_LT((b.position(f, j) - expected).norm(), 1e-9);
    }
  EXPECT_LT(worst_point_error(a, forward_kinematics(mirror(r, map, axis))), 1e-9);  // twice is identity
}

TEST(Edit, RotateTranslateCropConcatenateReverse) {
  const Motion m = puppetry::test::human_walk();
  const Poses a = forward_kinematics(m);
  const Poses rot = forward_kinematics(rotate_about_up(m, kPi / 2));
  const Vec3 p = a.position(10, 3), q = rot.position(10, 3);
  EXPECT_LT((q - Vec3(p.z(), p.y(), -p.x())).norm(), 1e-9);  // +90° about Y: x→-z, z→x
  const Poses moved = forward_kinematics(translate(m, Vec3(1, 2, 3)));
  EXPECT_LT((moved.position(5, 7) - a.position(5, 7) - Vec3(1, 2, 3)).norm(), 1e-12);
  const Motion c = crop(m, 10, 30);
  EXPECT_EQ(c.frame_count(), 20);
  EXPECT_LT((forward_kinematics(c).position(0, 4) - a.position(10, 4)).norm(), 1e-12);
  EXPECT_THROW(crop(m, 30, 10), Error);
  EXPECT_THROW(crop(m, 0, m.frame_count() + 1), Error);
  const Motion cc = concatenate(c, crop(m, 30, 40));
  EXPECT_EQ(cc.frame_count(), 30);
  EXPECT_LT((forward_kinematics(cc).position(25, 4) - a.position(35, 4)).norm(), 1e-12);
  const Motion rev = reverse(m);
  EXPECT_LT((forward_kinematics(rev).position(0, 8) - a.position(m.frame_count() - 1, 8)).norm(), 1e-12);
  EXPECT_LT(worst_point_error(a, forward_kinematics(reverse(rev))), 1e-12);
}

TEST(Edit, ResampleKeepsDurationAndHitsOriginalSamples) {
  const Motion m = puppetry::test::human_walk();  // 60 fps, 240 frames
  const Motion half = resample(m, 30);
  EXPECT_EQ(half.frame_count(), 120);
  EXPECT_DOUBLE_EQ(half.fps(), 30);
  const Poses a = forward_kinematics(m), b = forward_kinematics(half);
  for (int k = 0; k < half.frame_count(); ++k) EXPECT_LT((b.position(k, 12) - a.position(2 * k, 12)).norm(), 1e-9);
  const Motion up = resample(m, 120);
  EXPECT_EQ(up.frame_count(), 479);
  const Poses c = forward_kinematics(up);
  EXPECT_LT((c.position(101, 4) - (a.position(50, 4) + a.position(51, 4)) / 2).norm(), 2e-3);  // between samples
  EXPECT_THROW(resample(m, 0), Error);
  EXPECT_THROW(resample(m, -5), Error);
}

TEST(Edit, RemoveJointsKeepsKeptJointsWorldPoses) {
  REQUIRE_SHARED_DATA();
  const Motion m = read_bvh(puppetry::test::shared_file("cmu-cgspeed-mb/02_01.bvh"));
  // Fingers (a leaf subtree) and LHipJoint / Neck1 (inner joints whose transforms fold down).
  const std::vector<std::string> removed = {"LeftFingerBase", "LeftHandIndex1", "LThumb", "RightFingerBase",
                                            "RightHandIndex1", "RThumb", "LHipJoint", "Neck1"};
  const Motion r = remove_joints(m, removed);
  EXPECT_EQ(r.joint_count(), m.joint_count() - 8);
  EXPECT_GE(r.skeleton.end_site_of(r.skeleton.find("LeftHand")), 0);  // the hand keeps a tip
  const Poses a = forward_kinematics(m), b = forward_kinematics(r);
  double worst = 0;
  for (int f = 0; f < m.frame_count(); ++f)
    for (int j = 0; j < r.joint_count(); ++j) {
      const int k = m.skeleton.find(r.skeleton.joints[j].name);
      worst = std::max(worst, (a.position(f, k) - b.position(f, j)).norm());
    }
  EXPECT_LT(worst, 1e-9);
  // It still writes and reads back as BVH.
  const Motion back = parse_bvh(format_bvh(r));
  EXPECT_LT(worst_point_error(b, forward_kinematics(back)), 1e-5);
  EXPECT_THROW(remove_joints(m, {"Hips"}), Error);
  EXPECT_THROW(remove_joints(m, {"NoSuchJoint"}), Error);
}

TEST(Edit, AddLeafJointHangsAnUnturnedBoneAndRemovesAgain) {
  const Motion m = puppetry::test::human_walk(1);
  const Vec3 offset(0, 0, -0.1);
  const Motion t = add_leaf_joint(m, "Tail", 0, offset);
  ASSERT_EQ(t.joint_count(), m.joint_count() + 1);
  EXPECT_EQ(t.skeleton.joints.back().name, "Tail");
  EXPECT_GE(t.skeleton.end_site_of(t.joint_count() - 1), 0);  // a leaf, so BVH can write it
  const Poses a = forward_kinematics(m), b = forward_kinematics(t);
  double worst = 0, tail = 0;
  for (int f = 0; f < m.frame_count(); ++f) {
    for (int j = 0; j < m.joint_count(); ++j) worst = std::max(worst, (a.position(f, j) - b.position(f, j)).norm());
    const Vec3 want = a.position(f, 0) + rotate(m.rotation(f, 0), offset);  // it turns with the root, as a tail would
    tail = std::max(tail, (b.position(f, t.joint_count() - 1) - want).norm());
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_LT(tail, 1e-12);
  const Motion back = parse_bvh(format_bvh(t));
  EXPECT_EQ(back.skeleton.joints.back().name, "Tail");
  EXPECT_LT(worst_point_error(forward_kinematics(remove_joints(t, {"Tail"})), a), 1e-9);
  EXPECT_THROW(add_leaf_joint(m, "Hips", 0, offset), Error);
  EXPECT_THROW(add_leaf_joint(m, "Tail", m.joint_count(), offset), Error);
}

TEST(Edit, RescaleAndChangeBasisTransformEveryPoint) {
  const Motion m = puppetry::test::human_walk();
  const Poses a = forward_kinematics(m);
  const Poses s = forward_kinematics(rescale(m, 100));
  EXPECT_LT((s.position(33, 9) - 100 * a.position(33, 9)).norm(), 1e-9);
  const Mat3 r = to_matrix(from_angle_axis(0.7, Vec3(1, 2, -1)));
  const Poses b = forward_kinematics(change_basis(m, r));
  for (int i = 0; i < b.points(); ++i) EXPECT_LT((b.position(40, i) - r * a.position(40, i)).norm(), 1e-9);
  EXPECT_THROW(rescale(m, 0), Error);
}

TEST(Edit, RestFromFrameKeepsEveryPoseAndRestsInThatFrame) {
  const Motion m = puppetry::test::human_walk();
  const Motion r = rest_from_frame(m, 37);
  EXPECT_LT(worst_point_error(forward_kinematics(m), forward_kinematics(r)), 1e-9);
  for (int j = 0; j < r.joint_count(); ++j) EXPECT_LT(angle_between(r.rotation(37, j), Quat{}), 1e-9);
  // The new rest pose is frame 37 with the root at the rest offset.
  Motion still = rest_motion(r.skeleton, 1, r.frame_time_s);
  still.translation(0, 0) = m.root_position(37);
  EXPECT_LT(worst_point_error(forward_kinematics(still), forward_kinematics(crop(m, 37, 38))), 1e-9);
  EXPECT_THROW(rest_from_frame(m, m.frame_count()), Error);
}

TEST(Edit, PoseOntoARigOfTheSameTopologyKeepsEveryBonesDirection) {
  const Motion m = puppetry::test::human_walk();
  // Another rig of the same joints: it rests in frame 37's pose, turned a quarter about the up axis
  // and 1.3 times as large, so every joint's rest frame differs from the clip's.
  Skeleton rig = rest_from_frame(m, 37).skeleton;
  const Quat quarter = from_angle_axis(kPi / 2, Vec3::UnitY());
  for (Joint& j : rig.joints) j.offset = 1.3 * rotate(quarter, j.offset);
  const Motion r = pose_onto(m, rig);
  ASSERT_EQ(r.frame_count(), m.frame_count());
  const Poses a = forward_kinematics(m), b = forward_kinematics(r);
  double worst_rad = 0;
  for (int f = 0; f < m.frame_count(); f += 7) {
    for (int j = 1; j < m.joint_count(); ++j) {
      const int p = m.skeleton.joints[j].parent;
      const Vec3 da = a.position(f, j) - a.position(f, p), db = b.position(f, j) - b.position(f, p);
      if (da.norm() < 1e-6) continue;
      worst_rad = std::max(worst_rad, std::acos(std::clamp(da.normalized().dot(db.normalized()), -1.0, 1.0)));
      EXPECT_NEAR(db.norm(), 1.3 * da.norm(), 1e-9);
    }
    EXPECT_LT((r.root_position(f) - 1.3 * m.root_position(f)).norm(), 1e-9);
  }
  EXPECT_LT(worst_rad, 1e-6);
  // Onto the clip's own rig resting turned a quarter, the clip's rest pose turns at the root alone
  // (a rig facing +X instead of +Z is turned whole, not twisted at every joint).
  Skeleton turned = m.skeleton;
  for (Joint& j : turned.joints) j.offset = rotate(quarter, j.offset);
  const Motion back = pose_onto(rest_motion(m.skeleton, 1, m.frame_time_s), turned);
  EXPECT_LT(angle_between(back.rotation(0, 0), conjugate(quarter)), 1e-9);
  for (int j = 1; j < turned.joint_count(); ++j) EXPECT_LT(angle_between(back.rotation(0, j), Quat{}), 1e-9) << turned.joints[j].name;
  Skeleton other = rig;
  std::swap(other.joints[3].name, other.joints[4].name);
  EXPECT_THROW(pose_onto(m, other), Error);
}

TEST(EditShared, MirrorOnRealDogIsAnInvolutionAndKeepsItsSize) {
  REQUIRE_SHARED_DATA();
  const Motion m = read_bvh(puppetry::test::shared_file("mann-dog/bvh/D1_047z_KAN01_004.bvh"));
  const std::vector<int> map = mirror_map_from_names(m.skeleton);
  int pairs = 0;
  for (int j = 0; j < m.joint_count(); ++j) pairs += map[j] != j;
  EXPECT_EQ(pairs, 14);  // shoulder, arm, forearm, hand, upleg, leg, foot on each side
  const int axis = lateral_axis(m.skeleton, map);
  const Motion r = mirror(m, map, axis);
  EXPECT_LT(worst_point_error(forward_kinematics(m), forward_kinematics(mirror(r, map, axis))), 1e-9);
}

TEST(Edit, LeadingJumpFramesFindsAPoseKeyedBeforeTheTake) {
  const Motion walk = puppetry::test::human_walk();
  EXPECT_EQ(leading_jump_frames(walk), 0);
  // Two frames of the rest pose at the origin, then the take two meters away (CMU's 07_12 starts so).
  const Motion take = translate(walk, Vec3(2, 0, 0));
  const Motion keyed = concatenate(rest_motion(walk.skeleton, 2, walk.frame_time_s), take);
  ASSERT_EQ(leading_jump_frames(keyed), 2);
  EXPECT_LT(worst_point_error(forward_kinematics(crop(keyed, 2, keyed.frame_count())), forward_kinematics(take)), 1e-12);
  // A jump later in the clip is the take's own business.
  const Motion late = concatenate(crop(take, 0, 20), translate(crop(take, 20, take.frame_count()), Vec3(1, 0, 0)));
  EXPECT_EQ(leading_jump_frames(late), 0);
}

TEST(EditShared, CmuClipsStartWithSyntheticTPoseFramesAndOthersDoNot) {
  REQUIRE_SHARED_DATA();
  for (const std::string& path : puppetry::test::shared_bvh_files("cmu-cgspeed-mb")) {
    const Motion m = read_bvh(path);
    const int cut = leading_jump_frames(m);
    // Every clip of this set has one (07_12 has two); the frames after them move smoothly.
    EXPECT_GE(cut, 1) << path;
    EXPECT_LE(cut, 2) << path;
    EXPECT_EQ(leading_jump_frames(crop(m, cut, m.frame_count())), 0) << path;
  }
  // Mocap that starts in the take, and keyframed clips, fast starts (human_Jump_Start) included.
  for (const char* set : {"mann-dog", "mesh2motion-cc0"}) {
    for (const std::string& path : puppetry::test::shared_bvh_files(set)) EXPECT_EQ(leading_jump_frames(read_bvh(path)), 0) << path;
  }
}
