#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "../test_data.h"
#include "motion/bvh.h"
#include "motion/error.h"
#include "motion/normalise.h"
#include "motion/roles.h"
#include "../fixtures.h"

using namespace puppetry::motion;

namespace {

struct Expected {
  std::string prefix;  // files whose name starts with this (below the shared folder)
  std::set<std::string> feet;
  std::string head, tail;
  std::set<std::string> hands;  // forelimbs that are not feet
};

const std::vector<Expected> kCreatures = {
    {"cmu-cgspeed-mb/", {"LeftToeBase", "RightToeBase"}, "Head", "", {"LeftHand", "RightHand"}},
    {"mann-dog/bvh/D1_", {"LeftHand", "RightHand", "LeftFoot", "RightFoot"}, "Head", "Tail1", {}},
    {"mesh2motion-cc0/bvh/human_", {"DEF-toe.L", "DEF-toe.R"}, "DEF-head", "", {"DEF-hand.L", "DEF-hand.R"}},
    {"mesh2motion-cc0/bvh/fox_", {"Front_Leg_Tip_L", "Front_Leg_Tip_R", "Back_Leg_Tip_L", "Back_Leg_Tip_R"}, "Head", "Tail_Tip", {}},
    {"mesh2motion-cc0/bvh/horse_", {"front_leg_leaf_l", "front_leg_leaf_r", "back_leg_leaf_l", "back_leg_leaf_r"}, "head", "tail_leaf", {}},
    {"mesh2motion-cc0/bvh/bird_", {"Toes_tip_L", "Toes_tip_R"}, "head", "tail_tip", {"wing_tip_L", "wing_tip_R"}},
    {"mesh2motion-cc0/bvh/spider_",
     {"leg_a_tip_l", "leg_b_tip_l", "leg_c_tip_l", "leg_d_tip_l", "leg_a_tip_r", "leg_b_tip_r", "leg_c_tip_r", "leg_d_tip_r"},
     "head", "tail_tip", {}},
    {"mesh2motion-cc0/bvh/snake_", {}, "", "tail_tip", {}},
};

}  // namespace

TEST(RolesShared, FeetHeadTailAndHandsOfEveryCreature) {
  REQUIRE_SHARED_DATA();
  const std::string root = puppetry::test::shared_data_dir() + "/";
  int checked = 0;
  for (const std::string& path : puppetry::test::shared_bvh_files()) {
    const std::string rel = path.substr(root.size());
    const Expected* ex = nullptr;
    for (const Expected& e : kCreatures)
      if (rel.rfind(e.prefix, 0) == 0) ex = &e;
    ASSERT_NE(ex, nullptr) << "no expectation for " << rel;
    SCOPED_TRACE(rel);
    const Motion m = normalise(read_bvh(path));
    const Roles roles = detect_roles(m);
    std::set<std::string> feet, hands;
    std::string head, tail;
    for (const Effector& e : roles.effectors) {
      const std::string& name = m.skeleton.joints[e.joint].name;
      if (e.foot) feet.insert(name);
      if (e.role == Role::Forelimb && !e.foot) hands.insert(name);
      if (e.role == Role::Head && head.empty()) head = name;
      if (e.role == Role::Tail) tail = name;
    }
    EXPECT_EQ(feet, ex->feet);
    EXPECT_EQ(hands, ex->hands);
    if (!ex->head.empty()) {
      EXPECT_EQ(head, ex->head);
    }
    EXPECT_EQ(tail, ex->tail);
    ++checked;
  }
  EXPECT_GE(checked, 50);
}

TEST(RolesShared, SidesAndForeHindOfTheDog) {
  REQUIRE_SHARED_DATA();
  const Motion m = normalise(read_bvh(puppetry::test::shared_file("mann-dog/bvh/D1_009_KAN01_001.bvh")));
  const Roles r = detect_roles(m);
  ASSERT_NE(r.find(Role::Forelimb, Side::Left), nullptr);
  EXPECT_EQ(m.skeleton.joints[r.find(Role::Forelimb, Side::Left)->joint].name, "LeftHand");
  EXPECT_EQ(m.skeleton.joints[r.find(Role::Hindlimb, Side::Right)->joint].name, "RightFoot");
  EXPECT_GT(leg_length(m.skeleton, r), 0.2);
  EXPECT_LT(leg_length(m.skeleton, r), 0.6);
}

TEST(RolesShared, SpiderLegsSplitFrontAndBack) {
  REQUIRE_SHARED_DATA();
  const Motion m = normalise(read_bvh(puppetry::test::shared_file("mesh2motion-cc0/bvh/spider_Walk.bvh")));
  const Roles r = detect_roles(m);
  int fore = 0, hind = 0;
  for (const Effector& e : r.effectors) {
    fore += e.role == Role::Forelimb;
    hind += e.role == Role::Hindlimb;
    if (e.foot) {
      EXPECT_NE(e.side, Side::Center);
    }
  }
  EXPECT_EQ(fore, 4);
  EXPECT_EQ(hind, 4);
}

TEST(Roles, NameWordsSplitEveryConvention) {
  EXPECT_EQ(name_words("LHipJoint"), (std::vector<std::string>{"l", "hip", "joint"}));
  EXPECT_EQ(name_words("DEF-f_index.03.L"), (std::vector<std::string>{"def", "f", "index", "03", "l"}));
  EXPECT_EQ(name_words("LeftHandIndex1"), (std::vector<std::string>{"left", "hand", "index", "1"}));
  EXPECT_EQ(name_words("Head.tip"), (std::vector<std::string>{"head", "tip"}));
}

TEST(Roles, OverrideFileReplacesTheGuess) {
  const Motion m = puppetry::test::human_walk();
  const std::string path = (std::filesystem::temp_directory_path() / "puppetry_roles_test.toml").string();
  {
    std::ofstream f(path);
    f << "feet = [\"LeftHand\", \"RightHand\", \"LeftToeBase\", \"RightToeBase\"]\n";
  }
  const RoleOverrides o = RoleOverrides::read(path);
  const Roles r = detect_roles(m, &o);
  EXPECT_EQ(r.feet().size(), 4u);
  {
    std::ofstream f(path);
    f << "[effectors]\nHead = \"head\"\nLeftToeBase = { role = \"hindlimb\", side = \"left\" }\n";
  }
  const RoleOverrides o2 = RoleOverrides::read(path);
  const Roles r2 = detect_roles(m, &o2);
  ASSERT_EQ(r2.effectors.size(), 2u);
  EXPECT_EQ(r2.feet(), std::vector<int>{m.skeleton.find("LeftToeBase")});
  {
    std::ofstream f(path);
    f << "[effectors]\nHead = \"nose\"\n";
  }
  try {
    RoleOverrides::read(path);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":2: effectors.Head: unknown role 'nose'"), std::string::npos) << e.what();
  }
  {
    std::ofstream f(path);
    f << "feet = [\"Nope\"]\n";
  }
  const RoleOverrides o3 = RoleOverrides::read(path);
  EXPECT_THROW(detect_roles(m, &o3), Error);
  {
    std::ofstream f(path);
    f << "feet = [\n";
  }
  EXPECT_THROW(RoleOverrides::read(path), Error);
  std::filesystem::remove(path);
}
