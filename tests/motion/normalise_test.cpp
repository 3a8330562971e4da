#include <gtest/gtest.h>

#include "../test_data.h"
#include "motion/bvh.h"
#include "motion/error.h"
#include "motion/edit.h"
#include "motion/fk.h"
#include "motion/normalise.h"
#include "../fixtures.h"
#include "models/creature.h"
#include "models/gait.h"

using namespace puppetry::motion;

TEST(NormaliseShared, DetectsUnitAndUpAxisOfEveryFile) {
  REQUIRE_SHARED_DATA();
  const std::string root = puppetry::test::shared_data_dir() + "/";
  for (const std::string& path : puppetry::test::shared_bvh_files()) {
    SCOPED_TRACE(path);
    const LengthUnit expected = path.find("cmu-cgspeed-mb") != std::string::npos ? LengthUnit::Cmu : LengthUnit::Centimeter;
    NormaliseReport r;
    const Motion m = normalise(read_bvh(path), {}, &r);
    EXPECT_EQ(r.unit, expected) << r.unit_reason;
    EXPECT_EQ(r.up.name(), "+Y") << r.up_reason;
    EXPECT_TRUE(r.unit_detected);
    // On the floor: the lowest point of a typical frame is within a few cm of y = 0, and hardly
    // any frame dips below it (CMU's first frame, a synthetic T-pose placed elsewhere, may).
    const Poses p = forward_kinematics(m);
    std::vector<double> lowest;
    for (int f = 0; f < p.frames; ++f) {
      double y = 1e9;
      for (int i = 0; i < p.points(); ++i) y = std::min(y, p.position(f, i).y());
      lowest.push_back(y);
    }
    std::sort(lowest.begin(), lowest.end());
    EXPECT_GT(lowest[lowest.size() / 50], -0.03);
    EXPECT_GT(lowest[lowest.size() / 2], -0.01);
    // Walking mocap keeps a foot down: its typical lowest point is the floor itself.
    if (path.find("cmu-cgspeed-mb/0") != std::string::npos || path.find("D1_047z") != std::string::npos) {
      EXPECT_LT(lowest[lowest.size() / 2], 0.06);
    }
  }
}

TEST(NormaliseShared, HumansComeOutHumanSized) {
  REQUIRE_SHARED_DATA();
  for (const char* f : {"cmu-cgspeed-mb/02_01.bvh", "mesh2motion-cc0/bvh/human_Walk_Loop.bvh"}) {
    NormaliseReport r;
    normalise(read_bvh(puppetry::test::shared_file(f)), {}, &r);
    EXPECT_GT(r.height_m, 1.3) << f;
    EXPECT_LT(r.height_m, 2.1) << f;
  }
}

TEST(Normalise, UndoesZUpMillimetres) {
  const Motion m = puppetry::test::human_walk();  // meters, Y-up
  // Make a Z-up file in millimetres: rotate +Y onto +Z, scale ×1000, lift 0.3 m.
  const Mat3 y_to_z = to_matrix(from_to(Vec3::UnitY(), Vec3::UnitZ()));
  const Motion file = translate(rescale(change_basis(m, y_to_z), 1000), Vec3(0, 0, 300));
  NormaliseReport r;
  const Motion back = normalise(file, {}, &r);
  EXPECT_EQ(r.up.name(), "+Z") << r.up_reason;
  EXPECT_EQ(r.unit, LengthUnit::Millimeter) << r.unit_reason;
  EXPECT_NEAR(r.ground_offset_m, -0.3, 0.05);  // the 300 mm lift, undone
  const Poses a = forward_kinematics(normalise(m)), b = forward_kinematics(back);
  for (size_t i = 0; i < a.positions.size(); ++i) EXPECT_LT((a.positions[i] - b.positions[i]).norm(), 1e-9);
}

TEST(Normalise, GivenOptionsWinAndAreReported) {
  NormaliseOptions o;
  o.unit = LengthUnit::Centimeter;
  o.up = UpAxis::parse("y");
  NormaliseReport r;
  normalise(puppetry::test::human_walk(), o, &r);
  EXPECT_FALSE(r.unit_detected);
  EXPECT_EQ(r.unit_reason, "given");
  EXPECT_DOUBLE_EQ(r.scale_factor, 0.01);
  EXPECT_THROW(parse_unit("furlong"), Error);
  EXPECT_THROW(UpAxis::parse("w"), Error);
  EXPECT_EQ(UpAxis::parse("-z").name(), "-Z");
}

// A file Puppetry wrote comes back the way it went out: the hexapod's knees stand above its body,
// its feet (the legs' end sites) below.
TEST(Normalise, AHexapodWrittenToBvhComesBackUpright) {
  puppetry::models::GaitOptions o;
  o.gait = "tripod";
  o.seconds = 2;
  const Motion m = puppetry::models::generate_gait(puppetry::models::load_creature("hexapod"), o).motion;
  NormaliseReport r;
  const Motion back = normalise(parse_bvh(format_bvh(m)), {}, &r);
  EXPECT_EQ(r.up.name(), "+Y") << r.up_reason;
  const Poses a = forward_kinematics(m), b = forward_kinematics(back);
  for (size_t i = 0; i < a.positions.size(); ++i) EXPECT_LT((a.positions[i] - b.positions[i]).norm(), 2e-3);
}

// A human rig at twice its size in centimetres is 3.6 m tall in every unit that fits: the nearest
// unit, flagged as a guess.
TEST(Normalise, AHumanAtTwiceItsScaleIsAGuessAndSaysSo) {
  NormaliseReport sure, doubtful;
  normalise(rescale(puppetry::test::human_walk(), 100), {}, &sure);
  EXPECT_EQ(sure.unit, LengthUnit::Centimeter);
  EXPECT_FALSE(sure.unit_unsure) << sure.unit_reason;
  normalise(rescale(puppetry::test::human_walk(), 200), {}, &doubtful);
  EXPECT_EQ(doubtful.unit, LengthUnit::Centimeter);
  EXPECT_TRUE(doubtful.unit_unsure);
  EXPECT_NE(doubtful.unit_reason.find("UNSURE"), std::string::npos) << doubtful.unit_reason;
}

// --floor: detected (the default), the file's own zero, or a height in the file's unit; the
// detected floor's distance from the file's zero is reported whichever is used.
TEST(Normalise, FloorModes) {
  const Motion lifted = translate(puppetry::test::human_walk(), Vec3(0, 0.3, 0));  // meters, floating 0.3 m
  NormaliseOptions o;
  o.unit = LengthUnit::Meter;
  NormaliseReport detect, file, given;
  normalise(lifted, o, &detect);
  EXPECT_NEAR(detect.ground_offset_m, -0.3, 0.02);
  EXPECT_NEAR(detect.detected_floor_m, 0.3, 0.02);
  o.floor = Floor::parse("file");
  const Motion kept = normalise(lifted, o, &file);
  EXPECT_EQ(file.ground_offset_m, 0);
  EXPECT_NEAR(file.detected_floor_m, 0.3, 0.02);
  EXPECT_NEAR(forward_kinematics(kept).position(0, 0).y(), forward_kinematics(lifted).position(0, 0).y(), 1e-12);
  o.floor = Floor::parse("0.1");
  normalise(lifted, o, &given);
  EXPECT_DOUBLE_EQ(given.ground_offset_m, -0.1);
  EXPECT_EQ(given.floor.name(), "0.1");
  EXPECT_THROW(Floor::parse("lowest"), Error);
  EXPECT_THROW(Floor::parse("nan"), Error);
}
