#include <gtest/gtest.h>

#include "../test_data.h"
#include "motion/bvh.h"
#include "motion/error.h"

using namespace puppetry::motion;

namespace {

// Rotations equal to 1e-6 degrees; translations and offsets to 1e-6 file units.
void expect_same_motion(const Motion& a, const Motion& b, const std::string& what) {
  ASSERT_EQ(a.joint_count(), b.joint_count()) << what;
  ASSERT_EQ(a.frame_count(), b.frame_count()) << what;
  EXPECT_DOUBLE_EQ(a.frame_time_s, b.frame_time_s) << what;
  for (int j = 0; j < a.joint_count(); ++j) {
    EXPECT_EQ(a.skeleton.joints[j].name, b.skeleton.joints[j].name) << what;
    EXPECT_EQ(a.skeleton.joints[j].parent, b.skeleton.joints[j].parent) << what;
    EXPECT_EQ(a.skeleton.joints[j].channels, b.skeleton.joints[j].channels) << what;
    EXPECT_LT((a.skeleton.joints[j].offset - b.skeleton.joints[j].offset).norm(), 1e-6) << what;
  }
  ASSERT_EQ(a.skeleton.end_sites.size(), b.skeleton.end_sites.size()) << what;
  for (size_t e = 0; e < a.skeleton.end_sites.size(); ++e) {
    EXPECT_EQ(a.skeleton.end_sites[e].parent, b.skeleton.end_sites[e].parent) << what;
    EXPECT_LT((a.skeleton.end_sites[e].offset - b.skeleton.end_sites[e].offset).norm(), 1e-6) << what;
  }
  double worst_deg = 0, worst_t = 0;
  for (size_t i = 0; i < a.rotations.size(); ++i) {
    worst_deg = std::max(worst_deg, angle_between(a.rotations[i], b.rotations[i]) * kRadToDeg);
    worst_t = std::max(worst_t, (a.translations[i] - b.translations[i]).norm());
  }
  EXPECT_LT(worst_deg, 1e-6) << what;
  EXPECT_LT(worst_t, 1e-6) << what;
}

const char* kSmall = R"(HIERARCHY
ROOT Hips
{
	OFFSET 1 2 3
	CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
	JOINT Spine
	{
		OFFSET 0 10 0
		CHANNELS 3 Xrotation Yrotation Zrotation
		End Site
		{
			OFFSET 0 5 0
		}
	}
}
MOTION
Frames: 2
Frame Time: 0.0333333
0 90 0 10 20 30 5 6 7
1 91 0 -10 -20 -30 -5 -6 -7
)";

}  // namespace

TEST(Bvh, ParsesStructureAndValues) {
  const Motion m = parse_bvh(kSmall, "small");
  ASSERT_EQ(m.joint_count(), 2);
  EXPECT_EQ(m.skeleton.joints[1].name, "Spine");
  EXPECT_EQ(m.skeleton.joints[1].rotation_order().name(), "XYZ");
  EXPECT_EQ(m.skeleton.joints[0].rotation_order().name(), "ZXY");
  ASSERT_EQ(m.skeleton.end_sites.size(), 1u);
  EXPECT_EQ(m.frame_count(), 2);
  EXPECT_DOUBLE_EQ(m.frame_time_s, 0.0333333);
  EXPECT_EQ(m.root_position(1), Vec3(1, 91, 0));  // position channels replace the offset
  const Vec3 e(10 * kDegToRad, 20 * kDegToRad, 30 * kDegToRad);
  EXPECT_LT(angle_between(m.rotation(0, 0), from_euler(e, EulerOrder::parse("ZXY"))), 1e-12);
  EXPECT_EQ(m.translation(0, 1), Vec3(0, 10, 0));
}

TEST(Bvh, ToleratesCrlfTabsOddWhitespaceAndNamesWithSpaces) {
  std::string text = kSmall;
  std::string crlf;
  for (char c : text) crlf += c == '\n' ? std::string("  \r\n") : std::string(1, c);
  const Motion a = parse_bvh(crlf, "crlf");
  expect_same_motion(parse_bvh(kSmall), a, "crlf");
  std::string spaced = kSmall;
  const std::string joint_line = "JOINT Spine\n\t{";
  spaced.replace(spaced.find(joint_line), joint_line.size(), "JOINT  Upper Spine {");
  const Motion b = parse_bvh(spaced, "spaced");
  EXPECT_EQ(b.skeleton.joints[1].name, "Upper Spine");
  const Motion c = parse_bvh(format_bvh(b), "again");
  EXPECT_EQ(c.skeleton.joints[1].name, "Upper Spine");
}

TEST(Bvh, ZeroOneAndThreeChannelJointsAndMixedChannelOrders) {
  const char* text = R"(HIERARCHY
ROOT Root
{
	OFFSET 0 0 0
	CHANNELS 3 Yrotation Xrotation Zrotation
	JOINT Fixed
	{
		OFFSET 0 1 0
		CHANNELS 0
		JOINT Slider
		{
			OFFSET 0 1 0
			CHANNELS 6 Zrotation Yposition Xrotation Xposition Yrotation Zposition
			End Site
			{
				OFFSET 0 1 0
			}
		}
	}
}
MOTION
Frames: 1
Frame Time: 0.01
10 20 30 40 1.5 50 2.5 60 3.5
)";
  const Motion m = parse_bvh(text, "mixed");
  EXPECT_EQ(m.skeleton.total_channels(), 9);
  EXPECT_EQ(m.translation(0, 2), Vec3(2.5, 1.5, 3.5));
  EXPECT_EQ(m.skeleton.joints[2].rotation_order().name(), "ZXY");
  EXPECT_LT(angle_between(m.rotation(0, 2), from_euler(Vec3(40, 50, 60) * kDegToRad, EulerOrder::parse("ZXY"))), 1e-12);
  EXPECT_LT(angle_between(m.rotation(0, 1), quat_identity()), 1e-12);
  expect_same_motion(m, parse_bvh(format_bvh(m), "again"), "mixed");
}

TEST(Bvh, ZeroAndOneFrame) {
  std::string zero = kSmall;
  zero = zero.substr(0, zero.find("Frames: 2")) + "Frames: 0\nFrame Time: 0.01\n";
  const Motion m0 = parse_bvh(zero, "zero");
  EXPECT_EQ(m0.frame_count(), 0);
  expect_same_motion(m0, parse_bvh(format_bvh(m0), "zero again"), "zero");
  std::string one = kSmall;
  one = one.substr(0, one.find("Frames: 2")) + "Frames: 1\nFrame Time: 0.01\n0 90 0 10 20 30 5 6 7";  // no final newline
  EXPECT_EQ(parse_bvh(one, "one").frame_count(), 1);
}

TEST(Bvh, VeryLongLines) {
  // A 3000-joint chain: each frame line holds 9000+ numbers.
  std::string text = "HIERARCHY\nROOT j0\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n";
  const int n = 3000;
  for (int j = 1; j < n; ++j) text += "JOINT j" + std::to_string(j) + "\n{\nOFFSET 0 1 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n";
  text += "End Site\n{\nOFFSET 0 1 0\n}\n";
  for (int j = 0; j < n; ++j) text += "}\n";
  text += "MOTION\nFrames: 2\nFrame Time: 0.01\n";
  for (int f = 0; f < 2; ++f) {
    text += "0 0 0";
    for (int j = 0; j < n; ++j) text += " 0.5 -0.25 " + std::to_string(f);
    text += "\n";
  }
  const Motion m = parse_bvh(text, "long");
  EXPECT_EQ(m.joint_count(), n);
  EXPECT_EQ(m.frame_count(), 2);
  expect_same_motion(m, parse_bvh(format_bvh(m), "long again"), "long");
}

TEST(Bvh, WriterRefusesWhatTheLayoutCannotHold) {
  Motion m = parse_bvh(kSmall);
  m.skeleton.joints[1].channels.clear();
  EXPECT_THROW(format_bvh(m), Error);
}

TEST(Bvh, ReadMissingFileNamesIt) {
  try {
    read_bvh("/nonexistent/x.bvh");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/x.bvh"), std::string::npos);
  }
}

TEST(BvhShared, EveryFileParsesAndRoundTripsExactly) {
  REQUIRE_SHARED_DATA();
  const auto files = puppetry::test::shared_bvh_files();
  ASSERT_GE(files.size(), 50u);
  for (const std::string& path : files) {
    const Motion m = read_bvh(path);
    EXPECT_GT(m.frame_count(), 0) << path;
    EXPECT_NO_THROW(m.validate()) << path;
    const std::string once = format_bvh(m);
    const Motion again = parse_bvh(once, path + " (rewritten)");
    expect_same_motion(m, again, path);
    expect_same_motion(again, parse_bvh(format_bvh(again), path + " (twice)"), path + " twice");
  }
}
