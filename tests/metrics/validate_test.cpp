// Plausibility metrics: clean motions pass, each deliberate corruption is caught by the metric
// one would expect, and real mocap passes or warns.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <random>

#include "../test_data.h"
#include "metrics/plausibility.h"
#include "metrics/report.h"
#include "models/creature.h"
#include "models/gait.h"
#include "motion/bvh.h"
#include "motion/edit.h"
#include "motion/normalise.h"

namespace puppetry {
namespace {

struct Subject {
  models::Creature creature;
  motion::Motion motion;
};

Subject dog_walk() {
  Subject s{models::load_creature("dog"), {}};
  models::GaitOptions o;
  o.seconds = 6;
  s.motion = models::generate_gait(s.creature, o).motion;
  return s;
}

metrics::ClipAnalysis analyse(const Subject& s, const motion::Motion& m, bool simulate = false) {
  metrics::AnalysisOptions o;
  o.simulate = simulate;
  return metrics::analyse_clip(m, models::body_spec(s.creature), s.creature.roles(), o);
}

metrics::Verdict verdict_of(const metrics::ClipAnalysis& a, const std::string& id) {
  const metrics::Metric* m = a.find(id);
  EXPECT_NE(m, nullptr) << id;
  return m ? m->verdict : metrics::Verdict::Pass;
}

TEST(Plausibility, ACleanGaitPassesTheKinematicAndDynamicChecks) {
  const Subject s = dog_walk();
  const metrics::ClipAnalysis a = analyse(s, s.motion, true);
  for (const char* id : {"penetration", "float", "foot_slip", "skate_ratio", "jitter", "residual_force", "residual_moment",
                         "torque_demand"}) {
    EXPECT_EQ(verdict_of(a, id), metrics::Verdict::Pass) << id << " = " << a.find(id)->value;
  }
  EXPECT_NE(a.verdict, metrics::Verdict::Fail);
  EXPECT_NEAR(a.find("froude")->value, 0.15, 0.03);  // the walk's default Froude number
}

TEST(Plausibility, SlidingFeetAreFootSlip) {
  const Subject s = dog_walk();
  motion::Motion m = s.motion;
  for (int f = 0; f < m.frame_count(); ++f) m.translation(f, 0).x() += 0.15 * std::sin(2 * motion::kPi * 2 * f * m.frame_time_s);
  EXPECT_EQ(verdict_of(analyse(s, m), "foot_slip"), metrics::Verdict::Fail);
}

TEST(Plausibility, SinkingIsPenetration) {
  const Subject s = dog_walk();
  const metrics::ClipAnalysis a = analyse(s, motion::translate(s.motion, motion::Vec3(0, -0.05, 0)));
  EXPECT_NE(verdict_of(a, "penetration"), metrics::Verdict::Pass);
  EXPECT_GT(a.find("penetration")->value, 0.045);
}

TEST(Plausibility, FloatingIsFloat) {
  const Subject s = dog_walk();
  EXPECT_EQ(verdict_of(analyse(s, motion::translate(s.motion, motion::Vec3(0, 0.10, 0))), "float"), metrics::Verdict::Fail);
}

TEST(Plausibility, ThreeTimesTooFastNeedsAHandOfGod) {
  const Subject s = dog_walk();
  motion::Motion m = s.motion;
  m.frame_time_s /= 3;
  EXPECT_EQ(verdict_of(analyse(s, m), "residual_force"), metrics::Verdict::Fail);
}

TEST(Plausibility, JitterIsJitter) {
  const Subject s = dog_walk();
  motion::Motion m = s.motion;
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0, 0.01);
  for (int f = 0; f < m.frame_count(); ++f) m.translation(f, 0) += motion::Vec3(noise(rng), noise(rng), noise(rng));
  EXPECT_EQ(verdict_of(analyse(s, m), "jitter"), metrics::Verdict::Fail);
}

TEST(Plausibility, ReportsCarryEveryMetricAndTheSourceValues) {
  const Subject s = dog_walk();
  metrics::ClipAnalysis a = analyse(s, s.motion);
  const models::Creature human = models::load_creature("human");
  models::GaitOptions o;
  o.seconds = 6;
  o.froude = 0.15;
  const motion::Motion walk = models::generate_gait(human, o).motion;
  const metrics::ClipAnalysis source = metrics::analyse_clip(walk, models::body_spec(human), human.roles(), {false});
  metrics::compare_with_source(a, source, s.creature.leg_length_m, human.leg_length_m);
  // Same Froude number, stride frequencies in the Froude ratio: both comparisons pass.
  EXPECT_EQ(verdict_of(a, "stride_frequency_ratio"), metrics::Verdict::Pass) << a.find("stride_frequency_ratio")->value;
  EXPECT_EQ(verdict_of(a, "speed_ratio"), metrics::Verdict::Pass) << a.find("speed_ratio")->value;
  const nlohmann::json j = nlohmann::json::parse(metrics::report_json(a, {"dog walk", "dog", "human walk"}));
  EXPECT_TRUE(j["metrics"].contains("residual_force"));
  EXPECT_TRUE(j["metrics"]["penetration"]["source_value"].is_number());
  EXPECT_EQ(j["source"], "human walk");
  const std::string html = metrics::report_html(a, {"dog walk", "dog", "human walk"}, s.motion, s.creature.roles());
  EXPECT_NE(html.find("<svg"), std::string::npos);
  EXPECT_NE(html.find("residual_force"), std::string::npos);
}

TEST(PlausibilityShared, RealDogAndHumanMocapPassOrWarn) {
  REQUIRE_SHARED_DATA();
  std::vector<std::string> files = test::shared_bvh_files("mann-dog");
  for (const std::string& f : test::shared_bvh_files("cmu-cgspeed-mb")) files.push_back(f);
  ASSERT_GE(files.size(), 18u);
  for (const std::string& path : files) {
    SCOPED_TRACE(path);
    motion::Motion m = motion::normalise(motion::read_bvh(path));
    const motion::Roles roles = motion::detect_roles(m);
    // Rest the skeleton on its first frame so its body stands (MANN's zero pose lies flat).
    m = motion::rest_from_frame(m, 0);
    motion::stand_at_origin(m.skeleton);
    const metrics::ClipAnalysis a = metrics::analyse_clip(m, models::body_spec(m.skeleton, roles), roles);
    EXPECT_NE(a.verdict, metrics::Verdict::Fail) << metrics::report_json(a, {path, "", ""});
  }
}

}  // namespace
}  // namespace puppetry
