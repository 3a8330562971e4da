// Plausibility metrics: clean motions pass, each deliberate corruption is caught by the metric
// one would expect, and real mocap passes or warns.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <stdexcept>

#include "../test_data.h"
#include "validate/plausibility.h"
#include "validate/corruption.h"
#include "validate/metric_table.h"
#include "validate/report.h"
#include "validate/subject.h"
#include "models/creature.h"
#include "models/gait.h"
#include "motion/bvh.h"
#include "motion/edit.h"
#include "motion/file_io.h"
#include "motion/fk.h"
#include "motion/normalise.h"
#include "motion/stats.h"
#include "sim/dynamics.h"
#include "sim/tracking.h"

namespace puppetry {
namespace {

struct Subject {
  models::Creature creature;
  motion::Motion motion;
};

Subject gait_subject(const std::string& creature, const std::string& gait) {
  Subject s{models::load_creature(creature), {}};
  models::GaitOptions o;
  o.gait = gait;
  o.seconds = 6;
  s.motion = models::generate_gait(s.creature, o).motion;
  return s;
}
Subject dog_gait(const std::string& gait) { return gait_subject("dog", gait); }
Subject dog_walk() { return dog_gait("walk"); }

validate::ClipAnalysis analyse(const Subject& s, const motion::Motion& m, bool simulate = false, bool corrected = true) {
  validate::AnalysisOptions o;
  o.simulate = simulate;
  o.predictive = corrected;
  return validate::analyse_clip(m, models::body_spec(s.creature), s.creature.roles(), o);
}

validate::Verdict verdict_of(const validate::ClipAnalysis& a, const std::string& id) {
  const validate::Metric* m = a.find(id);
  EXPECT_NE(m, nullptr) << id;
  return m ? m->verdict : validate::Verdict::Pass;
}

TEST(Plausibility, ACleanGaitPassesTheKinematicAndDynamicChecks) {
  const Subject s = dog_walk();
  const validate::ClipAnalysis a = analyse(s, s.motion, true);
  for (const char* id : {"penetration", "float", "foot_slip", "skate_ratio", "jitter", "joint_limits", "residual_force",
                         "residual_moment", "cop_support", "torque_demand", "relative_phase"}) {
    EXPECT_EQ(verdict_of(a, id), validate::Verdict::Pass) << id << " = " << a.find(id)->value;
  }
  EXPECT_NE(a.verdict, validate::Verdict::Fail);
  EXPECT_NEAR(a.find("froude")->value, 0.15, 0.03);  // the walk's default Froude number
  ASSERT_NE(a.find("contact_f1"), nullptr);
  EXPECT_GT(a.find("contact_f1")->value, 0.8);  // the assisted rollout steps where the labels do
  const std::string html = validate::report_html(a, {"dog walk", "dog", ""}, s.motion, s.creature.roles());
  EXPECT_NE(html.find("simulated"), std::string::npos);  // the rollout's contact bands
  // Swing legs stiff, stance legs compliant: the unassisted rollout keeps the walk up.
  EXPECT_EQ(verdict_of(a, "survival"), validate::Verdict::Pass) << a.failure;
  EXPECT_FALSE(a.fall.fell());
}

// The generator's own walks, trots and jogs pass every check short of the simulation: their feet
// leave and meet the floor without skating, the body moves without jerks, the flights of a trot
// or jog fall at g (each of these once warned: skate_ratio 0.21-0.30, jitter 54-72, residual force
// 0.55-0.69 m·g).
TEST(Plausibility, BuiltinWalksTrotsAndJogsPassWithoutTheSimulation) {
  for (const auto& [creature, gait] : std::vector<std::pair<std::string, std::string>>{
           {"human", "walk"}, {"human", "jog"}, {"dog", "walk"}, {"dog", "trot"}, {"hexapod", "tripod"}, {"hexapod", "wave"}}) {
    Subject s{models::load_creature(creature), {}};
    models::GaitOptions o;
    o.gait = gait;
    o.seconds = 6;
    s.motion = models::generate_gait(s.creature, o).motion;
    const validate::ClipAnalysis a = analyse(s, s.motion);
    std::string flagged;
    for (const validate::Metric& m : a.metrics) {
      if (m.applicable && m.verdict != validate::Verdict::Pass) flagged += " " + m.id + "=" + std::to_string(m.value);
    }
    EXPECT_EQ(a.verdict, validate::Verdict::Pass) << creature << " " << gait << ":" << flagged;
  }
}

TEST(Plausibility, SlidingFeetAreFootSlip) {
  const Subject s = dog_walk();
  motion::Motion m = s.motion;
  for (int f = 0; f < m.frame_count(); ++f) m.translation(f, 0).x() += 0.15 * std::sin(2 * motion::kPi * 2 * f * m.frame_time_s);
  EXPECT_EQ(verdict_of(analyse(s, m), "foot_slip"), validate::Verdict::Fail);
}

TEST(Plausibility, SinkingIsPenetration) {
  const Subject s = dog_walk();
  const validate::ClipAnalysis a = analyse(s, motion::translate(s.motion, motion::Vec3(0, -0.05, 0)));
  EXPECT_NE(verdict_of(a, "penetration"), validate::Verdict::Pass);
  EXPECT_GT(a.find("penetration")->value, 0.045);
}

TEST(Plausibility, FloatingIsFloat) {
  const Subject s = dog_walk();
  EXPECT_EQ(verdict_of(analyse(s, motion::translate(s.motion, motion::Vec3(0, 0.10, 0))), "float"), validate::Verdict::Fail);
}

// A trot's flights, three times as short for the same rise and fall, need several times the
// weight pulling the body down. A walk that fast has no flight: it only steps too often for its
// speed and needs more grip.
TEST(Plausibility, ThreeTimesTooFastNeedsAHandOfGod) {
  const Subject trot = dog_gait("trot");
  motion::Motion m = trot.motion;
  m.frame_time_s /= 3;
  EXPECT_EQ(verdict_of(analyse(trot, m), "residual_force"), validate::Verdict::Fail);
  const Subject walk = dog_walk();
  m = walk.motion;
  m.frame_time_s /= 3;
  const validate::ClipAnalysis fast = analyse(walk, m), clean = analyse(walk, walk.motion);
  EXPECT_EQ(verdict_of(fast, "cadence"), validate::Verdict::Warn) << fast.find("cadence")->value;
  EXPECT_EQ(verdict_of(clean, "cadence"), validate::Verdict::Pass) << clean.find("cadence")->value;
  // Three times the steps where the prediction grows 3^0.4 times.
  EXPECT_NEAR(fast.find("cadence")->value / clean.find("cadence")->value, std::pow(3, 0.6), 0.01);
}

// When the unassisted rollout falls, the report says when, and what the clip asked for in the
// half second before (recomputed here from the analysis's own traces).
TEST(Plausibility, AFallIsExplainedByWhatTheClipAskedForBeforeIt) {
  const Subject s = dog_gait("trot");
  motion::Motion fast = s.motion;
  fast.frame_time_s /= 3;  // three times too fast: plain tracking cannot keep it up
  const validate::ClipAnalysis a = analyse(s, fast, true, false);
  ASSERT_LT(a.survived_frames[1], a.frames - 1);
  EXPECT_EQ(a.fall.end, a.survived_frames[1]);
  EXPECT_EQ(a.fall.begin, std::max(0, a.fall.end - static_cast<int>(std::lround(0.5 / a.frame_time_s))));
  int fewest = a.feet;
  double most = 0;
  for (int f = a.fall.begin; f <= a.fall.end; ++f) {
    int down = 0;
    for (int k = 0; k < a.feet; ++k) down += a.contact[static_cast<size_t>(f) * a.feet + k];
    fewest = std::min(fewest, down);
    most = std::max(most, a.residual_force[f]);
  }
  EXPECT_EQ(a.fall.fewest_feet_down, fewest);
  EXPECT_DOUBLE_EQ(a.fall.most_residual_force, most);
  EXPECT_GT(most, 0.35);  // the fast trot needs a hand of God: the fall is the motion's
  const validate::Metric* survival = a.find("survival");
  ASSERT_NE(survival, nullptr);
  EXPECT_EQ(survival->verdict, validate::Verdict::Warn);
  EXPECT_EQ(survival->worst_end, a.fall.end);
  const nlohmann::json j = nlohmann::json::parse(validate::report_json(a, {"fast dog trot", "dog", ""}));
  const double fall_s = a.survived_frames[1] * a.frame_time_s;
  EXPECT_NEAR(j["simulation"]["unassisted_fall_s"].get<double>(), fall_s, 1e-9);
  EXPECT_DOUBLE_EQ(j["simulation"]["before_the_fall"]["most_zmp_outside_m"].get<double>(), a.fall.most_zmp_outside_m);
  EXPECT_EQ(j["simulation"]["before_the_fall"]["fewest_feet_down"], fewest);
  EXPECT_NEAR(j["metrics"]["survival"]["worst_window_s"][1].get<double>(), fall_s, 1e-9);
  const std::string html = validate::report_html(a, {"fast dog trot", "dog", ""}, fast, s.creature.roles());
  EXPECT_NE(html.find("in the half second before, the clip stands on as few as " + std::to_string(fewest) + " of 4 feet"),
            std::string::npos);
}

TEST(Plausibility, JitterIsJitter) {
  const Subject s = dog_walk();
  motion::Motion m = s.motion;
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0, 0.01);
  for (int f = 0; f < m.frame_count(); ++f) m.translation(f, 0) += motion::Vec3(noise(rng), noise(rng), noise(rng));
  EXPECT_EQ(verdict_of(analyse(s, m), "jitter"), validate::Verdict::Fail);
}

// A run's feet strike the floor hard (its 95th-percentile jerk once warned): jerk at a few frames
// is an impact, jerk at most frames is noise. 2 mm of noise on the same run is caught.
TEST(Plausibility, AFootStrikeIsNotJitterButNoiseIs) {
  const Subject s = gait_subject("human", "run");
  EXPECT_EQ(verdict_of(analyse(s, s.motion), "jitter"), validate::Verdict::Pass);
  motion::Motion m = s.motion;
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 0.002);
  for (int f = 0; f < m.frame_count(); ++f) m.translation(f, 0) += motion::Vec3(noise(rng), noise(rng), noise(rng));
  EXPECT_GE(verdict_of(analyse(s, m), "jitter"), validate::Verdict::Warn);
}

TEST(Plausibility, AKneeBentBackwardsBreaksTheJointLimits) {
  const Subject s = dog_walk();
  EXPECT_EQ(verdict_of(analyse(s, s.motion), "joint_limits"), validate::Verdict::Pass);
  motion::Motion m = s.motion;
  const int knee = m.skeleton.find("LeftLeg");  // flexes −45°…150° about x in the dog's plan
  ASSERT_GE(knee, 0);
  for (int f = 0; f < m.frame_count(); ++f) {
    m.rotation(f, knee) = motion::mul(m.rotation(f, knee), motion::from_angle_axis(-100 * motion::kDegToRad, motion::Vec3::UnitX()));
  }
  const validate::ClipAnalysis a = analyse(s, m);
  EXPECT_EQ(verdict_of(a, "joint_limits"), validate::Verdict::Fail) << a.find("joint_limits")->value;
  EXPECT_NE(a.find("joint_limits")->description.find("LeftLeg"), std::string::npos) << a.find("joint_limits")->description;
}

TEST(Plausibility, AStandingDogTippedOverItsLeftPawsIsOffBalance) {
  Subject s = dog_walk();
  models::GaitOptions o;
  o.gait = "idle";
  o.seconds = 3;
  s.motion = models::generate_gait(s.creature, o).motion;
  EXPECT_EQ(verdict_of(analyse(s, s.motion), "cop_support"), validate::Verdict::Pass);
  // A rigid roll of 30° about the line under the left paws: a statue that must fall.
  const motion::Poses poses = motion::forward_kinematics(s.motion);
  const std::vector<int> feet = s.creature.roles().feet();
  const motion::Vec3 pivot = 0.5 * (poses.position(0, feet[0]) + poses.position(0, feet[2]));  // left fore and hind
  const motion::Quat roll = motion::from_angle_axis(-30 * motion::kDegToRad, motion::Vec3::UnitZ());  // up tips towards +x, the left
  motion::Motion m = s.motion;
  for (int f = 0; f < m.frame_count(); ++f) {
    m.translation(f, 0) = pivot + motion::rotate(roll, m.translation(f, 0) - pivot);
    m.rotation(f, 0) = motion::mul(roll, m.rotation(f, 0));
  }
  const validate::ClipAnalysis a = analyse(s, m);
  EXPECT_EQ(verdict_of(a, "cop_support"), validate::Verdict::Fail) << a.find("cop_support")->value;
}

TEST(Plausibility, ARunsFlightsAreBallisticAndInSlowMotionTheyAreNot) {
  const Subject s = gait_subject("human", "run");
  const validate::ClipAnalysis run = analyse(s, s.motion);
  ASSERT_TRUE(run.find("flight_consistency")->applicable);
  EXPECT_LT(run.find("flight_consistency")->value, 2.0);
  // Half speed: each flight lasts twice as long for the same rise and fall, so it falls at g/4.
  motion::Motion slow = s.motion;
  slow.frame_time_s *= 2;
  const validate::ClipAnalysis a = analyse(s, slow);
  ASSERT_TRUE(a.find("flight_consistency")->applicable);
  EXPECT_GT(a.find("flight_consistency")->value, 0.5 * 9.81);
  EXPECT_EQ(verdict_of(a, "flight_consistency"), validate::Verdict::Fail) << a.find("flight_consistency")->value;
}

TEST(Plausibility, ReportsCarryEveryMetricAndTheSourceValues) {
  const Subject s = dog_walk();
  validate::ClipAnalysis a = analyse(s, s.motion);
  const models::Creature human = models::load_creature("human");
  models::GaitOptions o;
  o.seconds = 6;
  o.froude = 0.15;
  const motion::Motion walk = models::generate_gait(human, o).motion;
  validate::AnalysisOptions no_sim;
  no_sim.simulate = false;
  const validate::ClipAnalysis source = validate::analyse_clip(walk, models::body_spec(human), human.roles(), no_sim);
  validate::compare_with_source(a, source, s.creature.leg_length_m, human.leg_length_m);
  // Same Froude number, stride frequencies in the Froude ratio: both comparisons pass.
  EXPECT_EQ(verdict_of(a, "stride_frequency_ratio"), validate::Verdict::Pass) << a.find("stride_frequency_ratio")->value;
  EXPECT_EQ(verdict_of(a, "speed_ratio"), validate::Verdict::Pass) << a.find("speed_ratio")->value;
  EXPECT_EQ(verdict_of(a, "contact_correlation"), validate::Verdict::Pass) << a.find("contact_correlation")->value;
  EXPECT_EQ(a.phase.nearest_gait, "lateral-sequence walk");
  ASSERT_TRUE(a.source_phase);
  EXPECT_EQ(a.source_phase->nearest_gait, "walk or run");
  const nlohmann::json j = nlohmann::json::parse(validate::report_json(a, {"dog walk", "dog", "human walk"}));
  // Every stable id but the simulation's (this analysis skips the rollouts).
  for (const char* id : {"penetration", "float", "foot_slip", "skate_ratio", "jitter", "joint_limits", "residual_force",
                         "residual_moment", "friction_demand", "cop_support", "torque_demand", "flight_consistency",
                         "stride_frequency", "duty_factor", "relative_phase", "froude", "contact_correlation",
                         "stride_frequency_ratio", "speed_ratio"}) {
    EXPECT_TRUE(j["metrics"].contains(id)) << id;
  }
  EXPECT_TRUE(j["metrics"]["flight_consistency"]["value"].is_null());  // a walk has no flight
  EXPECT_EQ(j["metrics"]["flight_consistency"]["verdict"], "n/a");
  EXPECT_EQ(j["metrics"]["contact_correlation"]["warn_below"], 0.6);
  EXPECT_TRUE(j["metrics"]["penetration"]["source_value"].is_number());
  EXPECT_EQ(j["source"], "human walk");
  const std::string html = validate::report_html(a, {"dog walk", "dog", "human walk"}, s.motion, s.creature.roles());
  EXPECT_NE(html.find("<svg"), std::string::npos);
  EXPECT_NE(html.find("residual_force"), std::string::npos);
  // The phase clocks of clip and source, each naming its nearest gait.
  EXPECT_NE(html.find("nearest: lateral-sequence walk"), std::string::npos);
  EXPECT_NE(html.find("nearest: walk or run"), std::string::npos);
  EXPECT_EQ(html.find("simulated"), std::string::npos);  // no rollouts were run, so no simulated contact bands
}

// Speed along the path, not the net displacement: a walk around a full circle keeps its Froude number.
TEST(Plausibility, ATurningWalkKeepsItsSpeed) {
  const models::Creature human = models::load_creature("human");
  models::GaitOptions o;
  o.seconds = 12;
  o.yaw_rate_rad_s = 30 * motion::kPi / 180;  // a full circle in 12 s
  const models::GaitResult g = models::generate_gait(human, o);
  validate::AnalysisOptions no_sim;
  no_sim.simulate = false;
  no_sim.froude_leg_m = human.leg_length_m;  // as validate does with --creature
  const validate::ClipAnalysis a = validate::analyse_clip(g.motion, models::body_spec(human), human.roles(), no_sim);
  EXPECT_NEAR(a.find("froude")->value, g.summary.froude, 0.05 * g.summary.froude);
}

// A game rig's toe tip, 10 cm ahead of the toe joint, dips below the floor as the heel rises:
// the foot turns about its toe then, it does not slide.
TEST(Plausibility, AToeTipAheadOfTheToeIsNotASlidingSole) {
  const models::Creature human = models::load_creature("human");
  models::GaitOptions o;
  o.seconds = 6;
  motion::Motion m = models::generate_gait(human, o).motion;
  int tips = 0;
  for (int foot : human.roles().feet()) {
    for (int e : m.skeleton.end_sites_of(foot)) m.skeleton.end_sites[e].offset = motion::Vec3(0, 0, 0.10), ++tips;
    if (m.skeleton.end_sites_of(foot).empty()) m.skeleton.end_sites.push_back({foot, motion::Vec3(0, 0, 0.10)}), ++tips;
  }
  ASSERT_EQ(tips, 2);
  validate::AnalysisOptions no_sim;
  no_sim.simulate = false;
  const validate::ClipAnalysis a = validate::analyse_clip(m, models::body_spec(human), human.roles(), no_sim);
  EXPECT_EQ(verdict_of(a, "foot_slip"), validate::Verdict::Pass) << a.find("foot_slip")->value;
  // … while the same walk sliding its feet still slips.
  for (int f = 0; f < m.frame_count(); ++f) m.translation(f, 0).z() += 0.15 * std::sin(2 * motion::kPi * 2 * f * m.frame_time_s);
  EXPECT_NE(verdict_of(validate::analyse_clip(m, models::body_spec(human), human.roles(), no_sim), "foot_slip"), validate::Verdict::Pass);
}

// The MANN walk with its floor wrong over its middle fifth (ramped in and out over 0.25 s), read
// as a file would be (the floor detected again): sunk, it floats elsewhere or penetrates; raised,
// it floats.
TEST(PlausibilityShared, AFloorWrongOverPartOfTheClipIsCaught) {
  REQUIRE_SHARED_DATA();
  const validate::Subject s =
      validate::subject_of(motion::normalise(motion::read_bvh(test::shared_file("mann-dog/bvh/D1_047z_KAN01_004.bvh"))), "", "walk");
  const motion::Motion& walk = s.motion;
  const motion::Roles& roles = s.roles;
  const models::BodySpec& spec = s.spec;
  validate::AnalysisOptions no_sim;
  no_sim.simulate = false;
  const validate::ClipAnalysis clean = validate::analyse_clip(walk, spec, roles, no_sim);
  EXPECT_EQ(verdict_of(clean, "penetration"), validate::Verdict::Pass);
  EXPECT_EQ(verdict_of(clean, "float"), validate::Verdict::Pass) << clean.find("float")->value;
  const int frames = walk.frame_count();
  for (double shift_m : {-0.08, 0.10}) {
    SCOPED_TRACE(shift_m);
    motion::Motion m = validate::raise_span(walk, 2 * frames / 5, 3 * frames / 5, shift_m, 0.25);
    motion::NormaliseOptions as_file;
    as_file.unit = motion::LengthUnit::Meter;
    as_file.up = motion::UpAxis{};
    m = motion::normalise(m, as_file);
    const validate::ClipAnalysis a = validate::analyse_clip(m, spec, roles, no_sim);
    const bool caught = verdict_of(a, "float") != validate::Verdict::Pass || verdict_of(a, "penetration") != validate::Verdict::Pass;
    EXPECT_TRUE(caught) << "float " << a.find("float")->value << ", penetration " << a.find("penetration")->value;
    if (shift_m > 0) {
      EXPECT_GT(a.find("float")->value, 0.08);
    }
  }
}

// The corruption set (validate/corruption.h) on a walking dog and human, without the rollouts:
// every kind is caught by a metric that names it.
TEST(Corruptions, EachIsCaughtByTheMetricThatNamesIt) {
  for (const char* creature : {"dog", "human"}) {
    const models::Creature c = models::load_creature(creature);
    models::GaitOptions o;
    o.seconds = 6;
    const motion::Motion walk = models::generate_gait(c, o).motion;
    for (const validate::CorruptionKind& k : validate::corruption_kinds()) {
      SCOPED_TRACE(std::string(creature) + ": " + k.name);
      validate::AnalysisOptions no_sim;
      no_sim.simulate = false;
      no_sim.froude_leg_m = c.leg_length_m;
      const validate::ClipAnalysis clean = validate::analyse_clip(walk, models::body_spec(c), c.roles(), no_sim);
      const validate::ClipAnalysis broken =
          validate::analyse_clip(validate::corrupt(walk, c.roles(), c.leg_length_m, k.kind), models::body_spec(c), c.roles(), no_sim);
      // Graded worse than the clean walk by one of its metrics (the human's clean walk already
      // warns on jitter: its broken twin fails).
      bool caught = false;
      for (const std::string& id : k.caught_by) caught = caught || verdict_of(broken, id) > verdict_of(clean, id);
      EXPECT_TRUE(caught);
      EXPECT_GT(broken.verdict, validate::Verdict::Pass);
    }
  }
}

// One table makes the README's metric table, `validate --list-metrics` and the reports' units,
// thresholds and descriptions.
TEST(MetricTable, TheReadmeAndTheReportsComeFromIt) {
  const std::string readme = motion::read_file(std::string(PUPPETRY_SOURCE_DIR) + "/README.md");
  const std::string begin = "<!-- metric-table: begin -->\n", end = "<!-- metric-table: end -->";
  const size_t b = readme.find(begin), e = readme.find(end);
  ASSERT_NE(b, std::string::npos);
  ASSERT_NE(e, std::string::npos);
  EXPECT_EQ(readme.substr(b + begin.size(), e - b - begin.size()), validate::metric_table_markdown())
      << "regenerate the README's table with `puppetry validate --list-metrics`";
  const Subject s = dog_walk();
  const validate::ClipAnalysis a = analyse(s, s.motion, true);
  std::set<std::string> ids;
  for (const validate::MetricSpec& spec : validate::metric_table()) ids.insert(spec.id);
  for (const validate::Metric& m : a.metrics) {
    SCOPED_TRACE(m.id);
    ASSERT_TRUE(ids.count(m.id));
    const validate::MetricSpec& spec = validate::metric_spec(m.id);
    EXPECT_EQ(m.unit, spec.unit);
    EXPECT_EQ(m.description.rfind(spec.description, 0), 0u) << m.description;
    if (m.applicable && spec.grading == validate::Grading::Above && spec.scale == validate::Scale::None) {
      EXPECT_DOUBLE_EQ(m.warn, spec.warn);
      EXPECT_DOUBLE_EQ(m.fail, spec.fail);
    }
  }
  EXPECT_THROW(validate::metric_spec("no_such_metric"), std::out_of_range);
}

// The p95 over frames with three or more feet down of how far the zero-moment point lies off them.
double p95_zmp_outside_on_three_feet(const sim::InverseDynamicsTrace& id, const motion::ContactLabels& labels) {
  std::vector<double> outside;
  for (int f = 0; f < id.frames; ++f) {
    if (labels.feet_down(f) >= 3 && std::isfinite(id.zmp_outside_m[f])) outside.push_back(id.zmp_outside_m[f]);
  }
  return outside.empty() ? -1 : motion::percentile(outside, 0.95);
}

TEST(PlausibilityShared, ADerivedDogStandingStillIsTrackedOverItsOwnPaws) {
  REQUIRE_SHARED_DATA();
  // MANN's dog stands still for 1.5 s, then steps; the body derived for it has its guessed centre of
  // mass just outside the thin polygon of its paws.
  const std::string path = test::shared_file("mann-dog/bvh/D1_001_KAN01_001.bvh");
  const validate::Subject s = validate::subject_of(motion::normalise(motion::read_bvh(path)), "", path);
  const motion::Motion m = motion::crop(s.motion, 0, 180);
  models::MjcfOptions mo;
  mo.self_collision = false;
  const sim::Creature model = sim::Creature::build(s.spec, mo);
  const motion::ContactLabels labels = motion::label_contacts(m, s.roles);
  const sim::InverseDynamicsTrace id = sim::inverse_dynamics(model, m, labels);
  const validate::RolloutReference ref = validate::rollout_reference(model, m, labels, id);
  const double before = p95_zmp_outside_on_three_feet(id, labels), after = p95_zmp_outside_on_three_feet(ref.id, labels);
  EXPECT_GT(before, 0.008);
  EXPECT_LT(after, 0.25 * before) << before;
  EXPECT_GT(ref.shift.largest_shift_m, 0.01);
  EXPECT_LE(ref.shift.largest_shift_m, 0.15 * id.leg_length_m + 1e-9);
  // The feet stay where the clip has them; the trunk moved.
  const motion::Poses p0 = motion::forward_kinematics(m), p1 = motion::forward_kinematics(ref.shift.motion);
  double feet_moved = 0;
  for (int f = 0; f < m.frame_count(); ++f)
    for (int foot : labels.feet) feet_moved = std::max(feet_moved, (p1.position(f, foot) - p0.position(f, foot)).norm());
  EXPECT_LT(feet_moved, 0.002);
  // Plain tracking of it holds the stand and the first steps (of the clip as captured it tipped over in 0.8 s).
  const sim::TrackingTrace plain = sim::track(model, ref.shift.motion, {}, &ref.id.hinge_torque_nm, &labels);
  EXPECT_EQ(plain.survived_frames, plain.frames) << plain.failure;
}

// Per foot, the `share` quantile over its labelled stance frames of its sole's tilt off the floor
// (radians), the model posed frame by frame as the clip.
std::vector<double> stance_sole_tilt_rad(const sim::Creature& model, const motion::Motion& m, const motion::ContactLabels& labels,
                                         double share) {
  const sim::StateTrajectory s = sim::state_trajectory(model, m, 0);
  sim::DataPtr d(mj_makeData(model.model.get()));
  std::vector<std::vector<double>> tilt(model.sole_geom.size());
  for (int f = 0; f < s.frames; ++f) {
    std::copy_n(&s.qpos[static_cast<size_t>(f) * s.nq], s.nq, d->qpos);
    mj_kinematics(model.model.get(), d.get());
    for (size_t k = 0; k < model.sole_geom.size(); ++k) {
      if (labels.in_contact(static_cast<int>(k), f)) tilt[k].push_back(std::acos(std::min(1.0, d->geom_xmat[9 * model.sole_geom[k] + 8])));
    }
  }
  std::vector<double> out;
  for (const std::vector<double>& t : tilt) out.push_back(t.empty() ? -1 : motion::percentile(t, share));
  return out;
}

TEST(PlausibilityShared, ACapturedHumanStandsOnSolesFlatInMidStance) {
  REQUIRE_SHARED_DATA();
  // The derived body rests in the clip's frame with most feet down: a double support, one heel
  // striking and the other foot pushing off. Soles built flat there stood on an edge mid-stance.
  const std::string path = test::shared_file("cmu-cgspeed-mb/02_01.bvh");
  const validate::Subject s = validate::subject_of(motion::normalise(motion::read_bvh(path)), "", path);
  const motion::ContactLabels labels = motion::label_contacts(s.motion, s.roles);
  models::MjcfOptions mo;
  mo.self_collision = false;
  models::BodySpec at_rest = s.spec;
  at_rest.sole_up.clear();
  const std::vector<double> before = stance_sole_tilt_rad(sim::Creature::build(at_rest, mo), s.motion, labels, 0.1);
  const std::vector<double> after = stance_sole_tilt_rad(sim::Creature::build(s.spec, mo), s.motion, labels, 0.1);
  ASSERT_EQ(after.size(), 2u);
  for (size_t k = 0; k < after.size(); ++k) {
    SCOPED_TRACE(k);
    // The flattest tenth of its stance: a heel strike and a push-off lie either side.
    EXPECT_LT(after[k], 0.04) << "before " << before[k];
  }
  EXPECT_GT(std::max(before[0], before[1]), 0.2);
}

TEST(Plausibility, ABipedIsNotShiftedOverItsFeet) {
  const models::Creature human = models::load_creature("human");
  models::GaitOptions o;
  o.gait = "walk";
  o.seconds = 3;
  const motion::Motion m = models::generate_gait(human, o).motion;
  models::MjcfOptions mo;
  mo.self_collision = false;
  const sim::Creature model = sim::Creature::build(models::body_spec(human), mo);
  const motion::ContactLabels labels = motion::label_contacts(m, human.roles());
  const validate::RolloutReference ref = validate::rollout_reference(model, m, labels, sim::inverse_dynamics(model, m, labels));
  EXPECT_EQ(ref.shift.shifted_frames, 0);
  EXPECT_EQ(ref.shift.motion.translations, m.translations);
  for (size_t i = 0; i < m.rotations.size(); ++i) {
    const motion::Quat &a = ref.shift.motion.rotations[i], &b = m.rotations[i];
    ASSERT_TRUE(a.w == b.w && a.x == b.x && a.y == b.y && a.z == b.z) << i;
  }
}

TEST(PlausibilityShared, RealDogAndHumanMocapPassOrWarn) {
  REQUIRE_SHARED_DATA();
  std::vector<std::string> files = test::shared_bvh_files("mann-dog");
  for (const std::string& f : test::shared_bvh_files("cmu-cgspeed-mb")) files.push_back(f);
  ASSERT_GE(files.size(), 18u);
  for (const std::string& path : files) {
    SCOPED_TRACE(path);
    // As validate reads it: normalised, its jump frames cut, its body derived standing.
    const validate::Subject s = validate::subject_of(motion::normalise(motion::read_bvh(path)), "", path);
    const motion::Motion& m = s.motion;
    // Plain tracking only: survival warns but never fails, and corrections would take minutes here.
    validate::AnalysisOptions o;
    o.predictive = false;
    const validate::ClipAnalysis a = validate::analyse_clip(m, s.spec, s.roles, o);
    if (path.find("D1_ex04") != std::string::npos) {
      // Not possible as captured: the dog rears up and stays 13 cm or more clear of the floor for
      // over a second (2.0–3.5 s), held up by something the capture does not show.
      EXPECT_EQ(verdict_of(a, "float"), validate::Verdict::Fail) << a.find("float")->value;
      EXPECT_GE(a.find("float")->worst_begin * m.frame_time_s, 1.8);
      EXPECT_LE(a.find("float")->worst_end * m.frame_time_s, 3.8);
      continue;
    }
    EXPECT_NE(a.verdict, validate::Verdict::Fail) << validate::report_json(a, {path, "", ""});
  }
}

}  // namespace
}  // namespace puppetry
