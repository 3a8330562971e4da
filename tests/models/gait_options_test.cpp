// Turning, start and stop, phase, seeds and the Froude relation; options that cannot work.
#include <gtest/gtest.h>

#include <cmath>

#include "gait_checks.h"
#include "models/creature.h"
#include "models/gait.h"
#include "motion/bvh.h"
#include "motion/error.h"
#include "motion/fk.h"

namespace puppetry {
namespace {

using motion::Vec3;

models::GaitResult run(const std::string& creature, models::GaitOptions o) {
  return models::generate_gait(models::load_creature(creature), o);
}

// Largest movement of a leg's tip within the commanded stances.
double commanded_stance_slip(const models::Creature& c, const models::GaitResult& r) {
  const motion::Poses poses = motion::forward_kinematics(r.motion);
  const double fps = r.summary.fps;
  double worst = 0;
  for (size_t i = 0; i < c.legs.size(); ++i) {
    const int p = test::standing_point(c, static_cast<int>(i));
    for (const auto& [on, off] : r.summary.stances_s[i]) {
      const int first = static_cast<int>(std::ceil(on * fps - 1e-9)), last = static_cast<int>(std::floor(off * fps + 1e-9));
      for (int f = first; f <= last && f < r.motion.frame_count(); ++f) {
        worst = std::max(worst, (poses.position(f, p) - poses.position(first, p)).norm());
      }
    }
  }
  return worst;
}

double heading_of(const motion::Motion& m, int frame) {
  const Vec3 fwd = motion::rotate(m.rotation(frame, 0), Vec3::UnitZ());
  return std::atan2(fwd.x(), fwd.z());
}

TEST(GaitOptions, TurningFollowsACircleOfRadiusSpeedOverYawRate) {
  const models::Creature dog = models::load_creature("dog");
  models::GaitOptions o;
  o.gait = "trot";
  o.seconds = 6;
  o.yaw_rate_rad_s = 30 * motion::kDegToRad;
  const models::GaitResult r = models::generate_gait(dog, o);
  EXPECT_EQ(r.summary.unreachable_frames, 0);
  EXPECT_LE(commanded_stance_slip(dog, r), 0.001);
  // Heading after 6 s: 180° (allowing for the trot's small yaw sway of the body).
  const int last = r.motion.frame_count() - 1;
  EXPECT_NEAR(std::abs(heading_of(r.motion, last)), motion::kPi, 0.08);
  // The path's centre is one radius to the left of the start; every frame stays near that circle.
  const double radius = r.summary.speed_m_s / o.yaw_rate_rad_s;
  const Vec3 centre(radius, 0, 0);
  for (int f = 0; f <= last; f += 10) {
    Vec3 p = r.motion.root_position(f) - centre;
    p.y() = 0;
    EXPECT_NEAR(p.norm(), radius, 0.05 * radius) << "frame " << f;
  }
}

TEST(GaitOptions, StartsFromStandingAndComesToRest) {
  const models::Creature human = models::load_creature("human");
  models::GaitOptions o;
  o.seconds = 8;
  o.start = true;
  o.stop = true;
  const models::GaitResult r = models::generate_gait(human, o);
  EXPECT_EQ(r.summary.unreachable_frames, 0);
  EXPECT_LE(commanded_stance_slip(human, r), 0.001);
  const motion::Motion& m = r.motion;
  const int last = m.frame_count() - 1;
  // Standing still at both ends: the root barely moves over the first and last few frames...
  EXPECT_LT((m.root_position(3) - m.root_position(0)).norm(), 0.002);
  EXPECT_LT((m.root_position(last) - m.root_position(last - 3)).norm(), 0.002);
  // ... both feet are down then ...
  for (const auto& stances : r.summary.stances_s) {
    ASSERT_FALSE(stances.empty());
    EXPECT_DOUBLE_EQ(stances.front().first, 0.0);
    EXPECT_NEAR(stances.back().second, r.summary.seconds, 1e-9);
  }
  // ... and in between it walked at speed.
  EXPECT_GT(m.root_position(last).z() - m.root_position(0).z(), 0.6 * r.summary.speed_m_s * 8 * 0.5);
}

TEST(GaitOptions, SameSeedSameClipOtherSeedOtherDetail) {
  models::GaitOptions o;
  o.gait = "trot";
  o.seconds = 3;
  const std::string a = motion::format_bvh(run("dog", o).motion), b = motion::format_bvh(run("dog", o).motion);
  EXPECT_EQ(a, b);
  o.seed = 2;
  const models::GaitResult other = run("dog", o);
  EXPECT_NE(motion::format_bvh(other.motion), a);
  o.seed = 1;
  EXPECT_DOUBLE_EQ(other.summary.stride_hz, run("dog", o).summary.stride_hz);  // variation is in detail, not timing
}

TEST(GaitOptions, PhaseShiftsTheTouchdowns) {
  models::GaitOptions o;
  o.seconds = 4;
  const models::GaitResult r0 = run("human", o);
  o.phase = 0.25;
  const models::GaitResult r1 = run("human", o);
  // The left foot touches down when the gait phase is a whole number: t = (n - phase) / f.
  const double f = r0.summary.stride_hz;
  auto first_touchdown_after_start = [](const models::GaitSummary& s) {
    for (const auto& [on, off] : s.stances_s[0]) {
      if (on > 0) return on;
    }
    return -1.0;
  };
  EXPECT_NEAR(first_touchdown_after_start(r0.summary), 1 / f, 1e-9);
  EXPECT_NEAR(first_touchdown_after_start(r1.summary), 0.75 / f, 1e-9);
}

TEST(GaitOptions, FroudeSimilarityAcrossSpecies) {
  models::GaitOptions o;
  o.gait = "walk";
  o.froude = 0.3;
  o.seconds = 2;
  const models::GaitResult human = run("human", o), dog = run("dog", o);
  for (const models::GaitResult* r : {&human, &dog}) {
    EXPECT_NEAR(r->summary.froude, 0.3, 1e-12);
    EXPECT_NEAR(r->summary.speed_m_s, std::sqrt(0.3 * 9.81 * r->summary.leg_length_m), 1e-12);
  }
  // Dynamically similar: the same dimensionless stride frequency f·sqrt(L/g).
  EXPECT_NEAR(human.summary.stride_hz * std::sqrt(human.summary.leg_length_m),
              dog.summary.stride_hz * std::sqrt(dog.summary.leg_length_m), 1e-9);
}

TEST(GaitOptions, GivenSpeedStrideAndDutyAreUsed) {
  models::GaitOptions o;
  o.speed_m_s = 1.2;
  o.stride_hz = 1.0;
  o.duty_factor = 0.7;
  o.step_height_m = 0.05;
  const models::GaitResult r = run("human", o);
  EXPECT_DOUBLE_EQ(r.summary.speed_m_s, 1.2);
  EXPECT_DOUBLE_EQ(r.summary.stride_hz, 1.0);
  EXPECT_DOUBLE_EQ(r.summary.duty_factor, 0.7);
  EXPECT_DOUBLE_EQ(r.summary.step_height_m, 0.05);
  EXPECT_NEAR(r.motion.root_position(r.motion.frame_count() - 1).z() - r.motion.root_position(0).z(),
              1.2 * (r.motion.frame_count() - 1) / 60.0, 0.05);
}

TEST(GaitOptions, ImpossibleOptionsNameTheField) {
  auto message = [](models::GaitOptions o, const std::string& creature = "dog") {
    try {
      run(creature, o);
    } catch (const motion::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  models::GaitOptions o;
  o.froude = 0.3;
  o.speed_m_s = 1;
  EXPECT_NE(message(o).find("froude"), std::string::npos);
  o = {};
  o.seconds = -1;
  EXPECT_NE(message(o).find("seconds"), std::string::npos);
  o = {};
  o.duty_factor = 1.5;
  EXPECT_NE(message(o).find("duty"), std::string::npos);
  o = {};
  o.froude = std::nan("");
  o.speed_m_s = std::numeric_limits<double>::infinity();
  EXPECT_NE(message(o).find("speed"), std::string::npos);
  o = {};
  o.gait = "gallop";
  const std::string human = message(o, "human");
  EXPECT_NE(human.find("walk, jog, run, idle, sit"), std::string::npos) << human;
  o.gait = "sit";
  EXPECT_NE(message(o, "hexapod").find("not known"), std::string::npos);
}

TEST(GaitOptions, GaitClassNamesResolvePerBodyKind) {
  EXPECT_EQ(models::find_gait(models::BodyKind::Biped, "trot").name, "jog");
  EXPECT_EQ(models::find_gait(models::BodyKind::Hexapod, "walk").name, "wave");
  EXPECT_EQ(models::find_gait(models::BodyKind::Hexapod, "trot").name, "tripod");
  EXPECT_EQ(models::find_gait(models::BodyKind::Quadruped, "run").name, "canter");
}

}  // namespace
}  // namespace puppetry
