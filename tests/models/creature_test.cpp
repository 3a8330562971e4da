// Creatures: the built-ins' shapes, body plans as data (and their errors), creatures from BVH files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "../test_data.h"
#include "gait_checks.h"
#include "models/creature.h"
#include "models/gait.h"
#include "models/mass.h"
#include "motion/bvh.h"
#include "motion/edit.h"
#include "motion/error.h"
#include "motion/file_io.h"
#include "motion/normalise.h"

namespace puppetry {
namespace {

namespace fs = std::filesystem;
using motion::Vec3;

// `text` with every `from` replaced by `to` (literal strings).
std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  for (size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) text.replace(at, from.size(), to);
  return text;
}

std::string temp_file(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("puppetry_creature_test_" + name);
  std::ofstream(p) << text;
  return p.string();
}

double rest_y(const models::Creature& c, const std::string& joint) {
  return c.skeleton.rest_positions()[c.skeleton.find(joint)].y();
}

TEST(Creature, BuiltinsHaveTheAdvertisedShapes) {
  const models::Creature human = models::load_creature("human");
  EXPECT_EQ(human.skeleton.joint_count(), 22);
  const std::vector<Vec3> rest = human.skeleton.rest_positions();
  double top = 0;
  for (const Vec3& p : rest) top = std::max(top, p.y());
  EXPECT_NEAR(top, 1.75, 1e-9);
  const models::Creature dog = models::load_creature("dog");
  EXPECT_EQ(dog.skeleton.joint_count(), 21);
  EXPECT_NEAR(rest_y(dog, "LeftShoulder"), 0.54, 0.02);  // withers
  EXPECT_EQ(dog.skeleton.limb_chain(dog.skeleton.find("Tail1")).size(), 2u);
  const models::Creature hex = models::load_creature("hexapod");
  EXPECT_EQ(hex.legs.size(), 6u);
  for (const models::LegPlan& leg : hex.plan.legs) EXPECT_EQ(leg.ik, models::LegIk::Coxa);
  for (const models::Creature* c : {&human, &dog, &hex}) {
    double low = 1e9;
    for (const Vec3& p : c->skeleton.rest_positions()) low = std::min(low, p.y());
    EXPECT_NEAR(low, 0, 1e-9) << c->plan.name << " stands on the floor";
    EXPECT_EQ(c->roles().feet().size(), c->legs.size());
  }
}

TEST(Creature, OutputBvhIsReadAsTheSameCreatureByTheMotionCore) {
  // A user's tool sees our dog as MANN's dog: same names, so the same head, tail and feet.
  models::GaitOptions o;
  o.gait = "trot";
  o.seconds = 2;
  const motion::Motion m = motion::parse_bvh(motion::format_bvh(models::generate_gait(models::load_creature("dog"), o).motion));
  const motion::Roles r = motion::detect_roles(motion::normalise(m));
  EXPECT_EQ(m.skeleton.joints[r.find(motion::Role::Head)->joint].name, "Head");
  EXPECT_EQ(m.skeleton.joints[r.find(motion::Role::Tail)->joint].name, "Tail1");
  std::vector<std::string> feet;
  for (int j : r.feet()) feet.push_back(m.skeleton.joints[j].name);
  EXPECT_EQ(feet, (std::vector<std::string>{"LeftHand", "RightHand", "LeftFoot", "RightFoot"}));
}

TEST(CreatureShared, DogSegmentsAreProportionedLikeTheMannDog) {
  REQUIRE_SHARED_DATA();
  const motion::Motion mann = motion::normalise(motion::read_bvh(test::shared_file("mann-dog/bvh/D1_001_KAN01_001.bvh")));
  const models::Creature dog = models::load_creature("dog");
  // Leg and neck segments relative to the hind leg's length, ours against MANN's: within 25 %.
  auto hind = [](const motion::Skeleton& s) { return s.bone_length(s.find("LeftLeg")) + s.bone_length(s.find("LeftFoot")); };
  for (const char* joint : {"LeftForeArm", "LeftHand", "LeftLeg", "LeftFoot", "Head", "Tail1"}) {
    const double ours = dog.skeleton.bone_length(dog.skeleton.find(joint)) / hind(dog.skeleton);
    const double theirs = mann.skeleton.bone_length(mann.skeleton.find(joint)) / hind(mann.skeleton);
    EXPECT_NEAR(ours / theirs, 1.0, 0.25) << joint;
  }
}

TEST(BodyPlan, ErrorsNameTheTextLineAndKey) {
  const std::string good = models::builtin_body_plan_text("dog");
  auto error_of = [](const std::string& text) {
    try {
      models::parse_body_plan(text, "my.toml");
    } catch (const motion::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error_of(good), "no error");
  EXPECT_NE(error_of(replace_all(good, "mass_kg = 25.0", "")).find("my.toml: missing key 'mass_kg'"),
            std::string::npos);
  const std::string kind = error_of(replace_all(good, "kind = \"quadruped\"", "kind = \"octopod\""));
  EXPECT_NE(kind.find("my.toml:4: kind: 'octopod' is not one of biped, quadruped, hexapod"), std::string::npos) << kind;
  EXPECT_NE(error_of(replace_all(good, "mass_kg = 25.0", "mass_kg = -3")).find("mass_kg: must be positive"),
            std::string::npos);
  EXPECT_NE(error_of(replace_all(good, "ik = \"pantograph\"", "ik = \"spring\"")).find("legs[2].ik"),
            std::string::npos);
  EXPECT_NE(error_of(good + "\n[[legs]]\nname = \"fifth\"\njoints = [\"Tail\", \"Tail1\", \"Head\"]\n").find("a quadruped has 4 legs"),
            std::string::npos);
  EXPECT_NE(error_of("name = \"x\"\nkind = [").find("my.toml:2:"), std::string::npos);  // TOML syntax
  EXPECT_NE(error_of(replace_all(good, "LeftArm = { x = [-80, 80]", "LeftArm = { x = [80, -80]")).find("min is above max"),
            std::string::npos);
}

TEST(BodyPlan, JointsMustExistAndChainFromTheHipDown) {
  auto load_error = [](const std::string& text) {
    try {
      models::load_creature(temp_file("plan.toml", text));
    } catch (const motion::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string dog = models::builtin_body_plan_text("dog");
  EXPECT_NE(load_error(replace_all(dog, "\"LeftUpLeg\", \"LeftLeg\"", "\"LeftUpLeg\", \"LeftKnee\"")).find("no joint named 'LeftKnee'"),
            std::string::npos);
  EXPECT_NE(load_error(replace_all(dog, "\"LeftUpLeg\", \"LeftLeg\", \"LeftFoot\"", "\"LeftUpLeg\", \"LeftFoot\", \"LeftLeg\"")).find("is not a child of"),
            std::string::npos);
  EXPECT_NE(load_error(replace_all(dog, "Tail1 = 0.015", "Tial1 = 0.015")).find("radius_m.Tial1: no such joint"),
            std::string::npos);
  EXPECT_NE(load_error(replace_all(dog, "builtin:dog", "builtin:cat")).find("unknown built-in skeleton"),
            std::string::npos);
  EXPECT_NE(load_error(replace_all(dog, "builtin:dog", "missing.bvh")).find("missing.bvh"), std::string::npos);
}

TEST(BodyPlan, AUserCreatureReusesASkeletonWithItsOwnMass) {
  std::string text = models::builtin_body_plan_text("dog");
  text = replace_all(text, "name = \"dog\"", "name = \"big_dog\"");
  text = replace_all(text, "mass_kg = 25.0", "mass_kg = 40.0");
  const models::Creature c = models::load_creature(temp_file("big_dog.toml", text));
  EXPECT_EQ(c.plan.name, "big_dog");
  const models::MassModel m = models::mass_model(c);
  double sum = 0;
  for (double kg : m.mass_kg) sum += kg;
  EXPECT_NEAR(sum, 40.0, 1e-9);
}

TEST(BodyPlan, ACreatureFromABvhFileWalks) {
  // Our dog written as a centimetre BVH: the plan points at it, and it must come back in meters.
  models::GaitOptions o;
  o.gait = "idle";
  o.seconds = 1;
  const motion::Motion dog_cm = motion::rescale(models::generate_gait(models::load_creature("dog"), o).motion, 100);
  const fs::path dir = fs::temp_directory_path() / "puppetry_bvh_creature";
  fs::create_directories(dir);
  motion::write_bvh(dog_cm, (dir / "dog_cm.bvh").string());
  std::string text = models::builtin_body_plan_text("dog");
  text = replace_all(text, "builtin:dog", "dog_cm.bvh");
  motion::write_file_atomic((dir / "dog_from_bvh.toml").string(), text);
  const models::Creature c = models::load_creature((dir / "dog_from_bvh.toml").string());
  const models::Creature builtin = models::load_creature("dog");
  EXPECT_NEAR(c.leg_length_m, builtin.leg_length_m, 1e-6);
  o.gait = "trot";
  o.seconds = 4;
  const models::GaitResult r = models::generate_gait(c, o);
  EXPECT_EQ(r.summary.unreachable_frames, 0);
  EXPECT_GE(test::lowest_point_m(r.motion), -0.001);
  EXPECT_LE(test::max_stance_slip_m(r.motion, motion::label_contacts(r.motion, c.roles())), 0.01);
}

TEST(BodyPlanShared, TheFoxExampleRestsInItsRestFrameAndTrots) {
  REQUIRE_SHARED_DATA();
  std::string text = motion::read_file(std::string(PUPPETRY_SOURCE_DIR) + "/models/creatures/examples/fox.toml");
  const size_t at = text.find("skeleton = \""), end = text.find('"', at + 12);
  text.replace(at, end + 1 - at, "skeleton = \"" + test::shared_file("mesh2motion-cc0/bvh/fox_Rest_Pose.bvh") + "\"");
  const models::Creature fox = models::load_creature(temp_file("fox.toml", text));
  EXPECT_EQ(fox.skeleton.joint_count(), 48);
  // Standing: feet on the floor below the hips, the head in front (+Z) and above the hips.
  const std::vector<Vec3> rest = fox.skeleton.rest_positions();
  const Vec3 head = rest[fox.skeleton.find("Head")], hips = rest[0];
  EXPECT_GT(head.z(), hips.z());
  EXPECT_GT(head.y(), hips.y());
  for (const models::Creature::Leg& leg : fox.legs) EXPECT_LT(rest[leg.tip].y(), 0.3 * hips.y());
  for (const char* gait : {"walk", "trot", "gallop"}) {
    models::GaitOptions o;
    o.gait = gait;
    o.seconds = 4;
    const models::GaitResult r = models::generate_gait(fox, o);
    EXPECT_EQ(r.summary.unreachable_frames, 0) << gait;
    EXPECT_GE(test::lowest_point_m(r.motion), -0.002) << gait;
  }
}

}  // namespace
}  // namespace puppetry
