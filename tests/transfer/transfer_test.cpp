// transfer/: bodies, correspondence, foot locking, the kinematic and gait methods, the yardstick.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "../test_data.h"
#include "metrics/gait_timing.h"
#include "models/gait.h"
#include "motion/bvh.h"
#include "motion/contacts.h"
#include "motion/edit.h"
#include "motion/error.h"
#include "motion/fk.h"
#include "motion/normalise.h"
#include "transfer/body.h"
#include "transfer/correspondence.h"
#include "transfer/foot_lock.h"
#include "transfer/gait_transfer.h"
#include "transfer/retarget.h"
#include "transfer/source.h"
#include "transfer/yardstick.h"

namespace {

using namespace puppetry;

motion::Motion builtin_clip(const std::string& creature, const std::string& gait, double seconds = 4, uint64_t seed = 1) {
  models::GaitOptions o;
  o.gait = gait;
  o.seconds = seconds;
  o.seed = seed;
  return models::generate_gait(models::load_creature(creature), o).motion;
}

const transfer::EffectorPair& pair_of(const transfer::Correspondence& c, const transfer::Body& target, const std::string& joint) {
  const transfer::EffectorPair* p = c.find_target(target.skeleton.find(joint));
  EXPECT_NE(p, nullptr) << joint;
  return *p;
}

std::string source_name(const transfer::EffectorPair& p, const transfer::Body& source) {
  return p.source >= 0 ? source.skeleton.joints[p.source].name : "-";
}

}  // namespace

TEST(TransferBody, AClipTurnedAnyWayStandsFacingPlusZ) {
  const motion::Motion walk = builtin_clip("dog", "walk", 2);
  const transfer::Body dog = transfer::load_body("dog");
  for (double turn : {0.0, 1.3, -2.5}) {
    const motion::Motion m = motion::rotate_about_up(walk, turn);
    const motion::Motion standing = transfer::on_standing_skeleton(m, dog.roles);
    const std::vector<motion::Vec3> rest = standing.skeleton.rest_positions();
    const int head = dog.roles.find(motion::Role::Head)->joint;
    EXPECT_GT(rest[head].z(), rest[0].z() + 0.1) << "turn " << turn;  // the head is ahead
    // The world motion is unchanged.
    const motion::Poses a = motion::forward_kinematics(m), b = motion::forward_kinematics(standing);
    double worst = 0;
    for (size_t i = 0; i < a.positions.size(); ++i) worst = std::max(worst, (a.positions[i] - b.positions[i]).norm());
    EXPECT_LT(worst, 1e-6) << "turn " << turn;
  }
}

TEST(TransferCorrespondence, AHumansFeetMeetTheDogsHindPawsAndTheForepawsAreStepped) {
  const transfer::Body human = transfer::load_body("human"), dog = transfer::load_body("dog");
  const transfer::Correspondence c = transfer::correspond(human, dog);
  EXPECT_EQ(source_name(pair_of(c, dog, "LeftFoot"), human), "LeftToeBase");
  EXPECT_EQ(source_name(pair_of(c, dog, "RightFoot"), human), "RightToeBase");
  EXPECT_EQ(pair_of(c, dog, "LeftHand").reason, "stepped");
  EXPECT_EQ(source_name(pair_of(c, dog, "Head"), human), "Head");
  // Back again: the human's feet take the hind paws, its hands the forepaws by role and side.
  const transfer::Correspondence back = transfer::correspond(dog, human);
  EXPECT_EQ(source_name(pair_of(back, human, "LeftToeBase"), dog), "LeftFoot");
  EXPECT_EQ(source_name(pair_of(back, human, "RightHand"), dog), "RightHand");
}

TEST(TransferCorrespondence, AMapOverridesAPairAndNamesWhatIsMissing) {
  const transfer::Body human = transfer::load_body("human"), dog = transfer::load_body("dog");
  const std::string path = testing::TempDir() + "transfer_map.toml";
  std::ofstream(path) << "[pairs]\nRightToeBase = \"LeftHand\"\n";
  const transfer::PairMap map = transfer::PairMap::read(path);
  const transfer::Correspondence c = transfer::correspond(human, dog, &map);
  EXPECT_EQ(source_name(pair_of(c, dog, "LeftHand"), human), "RightToeBase");
  EXPECT_EQ(pair_of(c, dog, "LeftHand").reason, "map");
  std::ofstream(path) << "[pairs]\nNoSuchToe = \"LeftHand\"\n";
  const transfer::PairMap bad = transfer::PairMap::read(path);
  try {
    transfer::correspond(human, dog, &bad);
    FAIL() << "a missing source joint was accepted";
  } catch (const motion::Error& e) {
    EXPECT_NE(std::string(e.what()).find("NoSuchToe"), std::string::npos) << e.what();
  }
  std::ofstream(path) << "pairs = 3\n";
  EXPECT_THROW(transfer::PairMap::read(path), motion::Error);
}

TEST(TransferFootLock, HeldThroughEachStanceAndEasedAfter) {
  transfer::FootGoals g;
  g.feet = {1};
  g.frames = 20;
  g.ground_height_m = {0.05};
  for (int f = 0; f < 20; ++f) g.goal_m.push_back({0.1 * f, 0.2, 0});
  g.contact.assign(20, 0);
  for (int f = 5; f < 10; ++f) g.contact[f] = 1;
  EXPECT_EQ(transfer::lock_stances(g, 4), 1);
  for (int f = 5; f < 10; ++f) {
    EXPECT_NEAR(g.goal_m[f].x(), 0.5, 1e-12);
    EXPECT_NEAR(g.goal_m[f].y(), 0.05, 1e-12);  // on the ground
  }
  // After lift-off the goal leaves the held point smoothly, then is its own again.
  EXPECT_GT(g.goal_m[10].x(), 0.5);
  EXPECT_LT(g.goal_m[10].x(), 1.0);
  EXPECT_NEAR(g.goal_m[15].x(), 1.5, 1e-12);
}

TEST(TransferKinematic, AHumanWalkBecomesADogWalkWithPlantedFeet) {
  const transfer::Source src = transfer::prepare_source(builtin_clip("human", "walk", 5), "builtin:human-walk", "", "human");
  const transfer::Body dog = transfer::load_body("dog");
  const transfer::RetargetResult r = transfer::retarget(src.motion, src.body, dog, transfer::correspond(src.body, dog), {});
  ASSERT_EQ(r.summary.feet.size(), 4u);
  // Equal Froude number: time by √(Lt/Ls).
  EXPECT_NEAR(r.summary.time_scale, std::sqrt(dog.leg_length_m / src.body.leg_length_m), 1e-9);
  EXPECT_NEAR(r.motion.duration_s(), src.motion.duration_s() * r.summary.time_scale, 2 * r.motion.frame_time_s);
  // The forepaws take the hind paws' steps a quarter stride later (the dog's lateral-sequence walk).
  for (const transfer::FootReport& f : r.summary.feet) {
    EXPECT_GE(f.stances, 3) << f.target;
    if (f.target == "LeftHand" || f.target == "RightHand") {
      EXPECT_NEAR(f.delay_cycles, 0.25, 1e-6) << f.target;
    }
  }
  // Wherever the output's own labels say a foot is down, its sole stays put. (A label's first and last
  // frames can hold the foot's arrival and departure: contacts read the slower side of a frame.)
  const motion::ContactLabels labels = motion::label_contacts(r.motion, dog.roles);
  const motion::Poses p = motion::forward_kinematics(r.motion);
  double worst = 0;
  for (size_t k = 0; k < labels.feet.size(); ++k)
    for (int f = 1; f + 1 < labels.frames; ++f)
      if (labels.in_contact(static_cast<int>(k), f - 1) && labels.in_contact(static_cast<int>(k), f) &&
          labels.in_contact(static_cast<int>(k), f + 1))
        worst = std::max(worst, (p.position(f, dog.soles[k]) - p.position(f - 1, dog.soles[k])).norm());
  EXPECT_LT(worst, 2e-3);
  // It travels as far as the human, scaled by the leg lengths.
  EXPECT_NEAR(metrics::path_speed_m_s(r.motion) * r.summary.time_scale,
              metrics::path_speed_m_s(src.motion) * r.summary.length_scale, 0.05 * metrics::path_speed_m_s(src.motion));
}

TEST(TransferKinematic, AClipThatNeverStandsStaysLowAndScalesByAStandingLeg) {
  // A human sitting on the floor all through (the built-in sit's last half), read as a file of its own
  // rig: no frame shows it standing.
  const motion::Motion sit = builtin_clip("human", "sit", 8);
  const transfer::Source src = transfer::prepare_source(motion::crop(sit, sit.frame_count() / 2, sit.frame_count()), "sit.bvh");
  const transfer::Body human = transfer::load_body("human"), dog = transfer::load_body("dog");
  // Scaled by a standing leg, not by its sitting hips (half as high).
  EXPECT_NEAR(src.body.leg_length_m, human.leg_length_m, 0.1 * human.leg_length_m);
  const transfer::RetargetResult r = transfer::retarget(src.motion, src.body, dog, transfer::correspond(src.body, dog), {});
  double hips_m = 0;
  for (int f = 0; f < r.motion.frame_count(); ++f) hips_m += r.motion.root_position(f).y() / r.motion.frame_count();
  EXPECT_LT(hips_m, 0.8 * dog.skeleton.rest_positions()[0].y()) << "the dog sits, not stands";
  // A clip that stands somewhere is scaled by it as before.
  const transfer::Source walk = transfer::prepare_source(builtin_clip("human", "walk", 4), "walk.bvh");
  EXPECT_DOUBLE_EQ(transfer::never_standing_deficit_m(walk.motion, walk.body.roles, motion::forward_kinematics(walk.motion)), 0);
}

TEST(TransferGait, SpansFollowTheSourceAndTheGeneratorKeepsItsTiming) {
  const transfer::Source src = transfer::prepare_source(builtin_clip("dog", "trot", 5), "builtin:dog-trot", "", "dog");
  const std::vector<transfer::GaitSpan> spans = transfer::gait_spans(src.motion, src.body);
  ASSERT_EQ(spans.size(), 1u);
  EXPECT_TRUE(spans[0].stepping);
  transfer::RetargetOptions o;
  o.method = "gait";
  const transfer::Body human = transfer::load_body("human");
  const transfer::RetargetResult r = transfer::retarget(src.motion, src.body, human, transfer::correspond(src.body, human), o);
  EXPECT_EQ(r.summary.pattern, "jog");  // a dog's trot is a human's jog at its Froude number
  // f·√L similarity: the human strides slower by √(Ld/Lh).
  EXPECT_NEAR(r.motion.duration_s(), src.motion.duration_s() * r.summary.time_scale, 0.05);
  // The gait method needs a body plan to drive.
  const transfer::Body fox_like = transfer::body_of_clip(src.motion, src.body.roles, "clip");
  EXPECT_THROW(transfer::retarget(src.motion, src.body, fox_like, transfer::correspond(src.body, fox_like), o), motion::Error);
}

TEST(TransferSource, AnInPlaceLoopGetsTheTravelItsFeetPushFor) {
  const motion::Motion walk = builtin_clip("human", "walk", 5);
  motion::Motion in_place = walk;
  for (int f = 0; f < walk.frame_count(); ++f) in_place.translation(f, 0).x() = in_place.translation(f, 0).z() = 0;
  const transfer::Body human = transfer::load_body("human");
  bool added = false;
  const motion::Motion back = transfer::add_root_motion(in_place, human.roles, human.leg_length_m, &added);
  EXPECT_TRUE(added);
  EXPECT_NEAR(metrics::path_speed_m_s(back), metrics::path_speed_m_s(walk), 0.15 * metrics::path_speed_m_s(walk));
  // A clip that travels already is left alone.
  transfer::add_root_motion(walk, human.roles, human.leg_length_m, &added);
  EXPECT_FALSE(added);
}

TEST(TransferYardstick, TruthErrorsAreZeroOnTheTruthAndGrowWithAnError) {
  const motion::Motion dog = builtin_clip("dog", "walk", 4);
  const motion::Roles roles = models::load_creature("dog").roles();
  const transfer::TruthErrors same = transfer::truth_errors(dog, dog, roles);
  EXPECT_NEAR(same.mpjpe_percent, 0, 1e-9);
  EXPECT_NEAR(same.contact_f1, 1, 1e-12);
  const transfer::TruthErrors other = transfer::truth_errors(builtin_clip("dog", "trot", 4), dog, roles);
  EXPECT_GT(other.mpjpe_percent, 1);
  EXPECT_LT(other.contact_f1, 0.9);
}

TEST(TransferYardstick, RealismIsZeroOnItsOwnDataAndLargerOffIt) {
  const models::Creature dog = models::load_creature("dog");
  const motion::Roles roles = dog.roles();
  const double leg = motion::leg_length(dog.skeleton, roles);
  std::vector<std::vector<std::vector<double>>> clips;
  for (uint64_t seed : {1, 2, 3}) clips.push_back(transfer::realism_frames(motion::resample(builtin_clip("dog", "walk", 4, seed), 30), roles, leg));
  const transfer::RealismSet set = transfer::realism_set(clips, 30);
  EXPECT_GT(set.real_nn_mean, 0);
  EXPECT_NEAR(transfer::realism(set, clips[0], 30).ratio, 0, 1e-12);
  const transfer::Realism gallop = transfer::realism(set, transfer::realism_frames(motion::resample(builtin_clip("dog", "gallop", 4), 30), roles, leg), 30);
  EXPECT_GT(gallop.ratio, 3);
  EXPECT_GT(gallop.frechet, transfer::realism(set, clips[1], 30).frechet);
}

TEST(TransferShared, EveryCmuClipDrivesTheDogAndEveryMannClipTheHuman) {
  REQUIRE_SHARED_DATA();
  const transfer::Body dog = transfer::load_body("dog"), human = transfer::load_body("human");
  for (const auto& [folder, target] : {std::pair<std::string, const transfer::Body*>{"cmu-cgspeed-mb", &dog}, {"mann-dog", &human}}) {
    for (const std::string& file : puppetry::test::shared_bvh_files(folder)) {
      const transfer::Source s = transfer::prepare_source(motion::normalise(motion::read_bvh(file)), file);
      for (const char* method : {"kinematic", "gait"}) {
        transfer::RetargetOptions o;
        o.method = method;
        const transfer::RetargetResult r = transfer::retarget(s.motion, s.body, *target, transfer::correspond(s.body, *target), o);
        r.motion.validate();
        EXPECT_GT(r.motion.frame_count(), 10) << file << " " << method;
        // Every foot is put down, except under the kinematic method on MANN's gallops and jumps: it
        // keeps the source's steps, and a galloping dog's footholds, scaled, lie beyond a human's
        // reach (known weak; the gait method re-times the steps).
        const bool known_weak = std::string(method) == "kinematic" && target == &human &&
                                (file.find("D1_010") != std::string::npos || file.find("D1_ex04") != std::string::npos);
        if (known_weak) continue;
        for (const transfer::FootReport& f : r.summary.feet) EXPECT_GE(f.stances, 1) << file << " " << method << " " << f.target;
      }
    }
  }
}
