#include <gtest/gtest.h>

#include <cmath>

#include "../fixtures.h"
#include "../test_data.h"
#include "motion/bvh.h"
#include "motion/edit.h"
#include "motion/floor.h"
#include "motion/fk.h"
#include "motion/normalise.h"
#include "motion/roles.h"

using namespace puppetry::motion;

namespace {

// `m` turned by `angle_rad` about `axis` through the origin: a capture whose floor is off level.
Motion tilted(const Motion& m, double angle_rad, const Vec3& axis) {
  Motion out = m;
  const Quat q = from_angle_axis(angle_rad, axis.normalized());
  for (int f = 0; f < out.frame_count(); ++f) {
    out.translation(f, 0) = rotate(q, out.translation(f, 0));
    out.rotation(f, 0) = mul(q, out.rotation(f, 0));
  }
  return out;
}

// The spread of the feet's heights where they stand still: the floor under them, first to last step.
double stance_height_spread_m(const Motion& m) {
  const Roles roles = detect_roles(m);
  const Poses p = forward_kinematics(m);
  double spread = 0;
  for (int foot : roles.feet()) {
    double lo = 1e300, hi = -1e300;
    for (int f = leading_jump_frames(m) + 1; f + 1 < m.frame_count(); ++f) {
      if ((p.position(f + 1, foot) - p.position(f - 1, foot)).norm() / (2 * m.frame_time_s) > 0.1) continue;
      lo = std::min(lo, p.position(f, foot).y()), hi = std::max(hi, p.position(f, foot).y());
    }
    spread = std::max(spread, hi - lo);
  }
  return spread;
}

constexpr double kDeg = kPi / 180;

}  // namespace

// A level walk: fitted level, and left exactly as it is (a micro-radian turn changes a rollout).
TEST(FloorTilt, ALevelWalkHasNone) {
  const Motion walk = puppetry::test::human_walk(8);
  const FloorTilt t = fit_floor_tilt(walk);
  ASSERT_TRUE(t.fitted);
  EXPECT_LT(t.angle_rad, 0.02 * kDeg);
  EXPECT_GT(t.footholds, 100);
  EXPECT_GE(t.stances, 8);  // 8 s of walking: a stance a step, each foot about once a second
  NormaliseOptions o;
  o.unit = LengthUnit::Meter;
  NormaliseReport r;
  const Motion out = normalise(walk, o, &r);
  EXPECT_FALSE(r.floor_levelled) << floor_tilt_text(r);
  for (int f = 0; f < walk.frame_count(); f += 50) {
    EXPECT_EQ(out.rotation(f, 0).w, walk.rotation(f, 0).w);
    EXPECT_EQ(out.rotation(f, 0).x, walk.rotation(f, 0).x);
    EXPECT_DOUBLE_EQ(out.translation(f, 0).z(), walk.translation(f, 0).z());
  }
}

// A walkway 1.2° off level, rising along the walk and sideways along a diagonal: found within a
// tenth of a degree and levelled by normalise, the last steps as high as the first (to 5 mm).
TEST(FloorTilt, AWalkwayOffLevelIsFoundAndLevelled) {
  const Motion level = puppetry::test::human_walk(8);
  const double level_spread_m = stance_height_spread_m(level);  // a heel rises as the foot slows
  for (const Vec3& axis : {Vec3(1, 0, 0), Vec3(1, 0, 0.4)}) {
    SCOPED_TRACE(axis.transpose());
    const Motion file = tilted(level, 1.2 * kDeg, axis);
    ASSERT_GT(stance_height_spread_m(file), level_spread_m + 0.1);
    const FloorTilt t = fit_floor_tilt(file);
    ASSERT_TRUE(t.fitted);
    // The walk goes along +Z: a diagonal axis tilts it sideways too, which two feet cannot tell.
    const double along_rad = std::atan(std::tan(1.2 * kDeg) * axis.normalized().x());
    EXPECT_NEAR(t.angle_rad, along_rad, 0.1 * kDeg);
    EXPECT_LT(t.uncertainty_rad, 0.05 * kDeg);
    NormaliseOptions o;
    o.unit = LengthUnit::Meter;
    NormaliseReport r;
    const Motion out = normalise(file, o, &r);
    EXPECT_TRUE(r.floor_levelled) << floor_tilt_text(r);
    EXPECT_LT(stance_height_spread_m(out), level_spread_m + 0.005);
    EXPECT_NE(floor_tilt_text(r).find("levelled"), std::string::npos);
    // `--floor file` trusts the file: the tilt is reported, the motion kept as it is.
    o.floor = Floor::parse("file");
    NormaliseReport kept;
    const Motion as_is = normalise(file, o, &kept);
    EXPECT_FALSE(kept.floor_levelled);
    EXPECT_NEAR(kept.floor_tilt.angle_rad, t.angle_rad, 1e-12);
    EXPECT_NEAR(forward_kinematics(as_is).position(100, 0).y(), forward_kinematics(file).position(100, 0).y(), 1e-12);
  }
}

// A slope steeper than a calibration error is reported and left; a clip in place cannot be fitted.
TEST(FloorTilt, ASlopeIsLeftAndAClipInPlaceNotFitted) {
  NormaliseOptions o;
  o.unit = LengthUnit::Meter;
  NormaliseReport steep;
  normalise(tilted(puppetry::test::human_walk(8), 5 * kDeg, Vec3::UnitX()), o, &steep);
  EXPECT_TRUE(steep.floor_tilt.fitted);
  EXPECT_NEAR(steep.floor_tilt.angle_rad, 5 * kDeg, 0.2 * kDeg);
  EXPECT_FALSE(steep.floor_levelled);
  EXPECT_NE(floor_tilt_text(steep).find("over 3°"), std::string::npos) << floor_tilt_text(steep);

  puppetry::models::GaitOptions g;
  g.gait = "idle";
  g.seconds = 4;
  const Motion idle = puppetry::models::generate_gait(puppetry::models::load_creature("human"), g).motion;
  NormaliseReport still;
  const Motion out = normalise(tilted(idle, 1 * kDeg, Vec3::UnitX()), o, &still);
  EXPECT_FALSE(still.floor_tilt.fitted);
  EXPECT_FALSE(still.floor_levelled);
  EXPECT_EQ(out.frame_count(), idle.frame_count());
}

// Real capture: CMU's walkway in session 07 stands about a degree off level; levelled, 07_04's
// footholds keep one height to within 3 cm from the first step to the last (6 cm or more as captured).
TEST(FloorTiltShared, ACapturedWalkwayOffLevelIsLevelled) {
  REQUIRE_SHARED_DATA();
  const Motion raw = read_bvh(puppetry::test::shared_file("cmu-cgspeed-mb/07_04.bvh"));
  NormaliseOptions file;
  file.floor = Floor::parse("file");
  NormaliseReport as_captured, levelled;
  const Motion kept = normalise(raw, file, &as_captured);
  const Motion out = normalise(raw, {}, &levelled);
  ASSERT_TRUE(levelled.floor_levelled) << floor_tilt_text(levelled);
  EXPECT_GT(levelled.floor_tilt.angle_rad, 0.5 * kDeg);
  EXPECT_LT(levelled.floor_tilt.angle_rad, 2 * kDeg);
  EXPECT_GT(stance_height_spread_m(kept), 0.06);
  EXPECT_LT(stance_height_spread_m(out), 0.03);
}

// MANN's D1_047z: a dog walking about a 1.4 m patch of floor, paws standing 4-10 cm up as its posture
// changes. A tilt fits that scatter (about 2°, "significant" stance by stance), but it is posture, not
// floor: left, and the report says why.
TEST(FloorTiltShared, ADogWanderingASmallRoomIsNotLevelled) {
  REQUIRE_SHARED_DATA();
  NormaliseReport r;
  normalise(read_bvh(puppetry::test::shared_file("mann-dog/bvh/D1_047z_KAN01_004.bvh")), {}, &r);
  ASSERT_TRUE(r.floor_tilt.fitted);
  EXPECT_FALSE(r.floor_levelled);
  EXPECT_LT(r.floor_tilt.rise_m, kMinLevelledRiseOverScatter * r.floor_tilt.scatter_m);
  EXPECT_NE(floor_tilt_text(r).find("scatter"), std::string::npos) << floor_tilt_text(r);
}
