// Inverse dynamics and PD tracking on the built-in creatures: a standing creature needs no help,
// a motion played three times too fast needs a lot, and MuJoCo's errors become exceptions.
#include <gtest/gtest.h>

#include <algorithm>

#include "models/creature.h"
#include "models/gait.h"
#include "motion/contacts.h"
#include "motion/edit.h"
#include "motion/error.h"
#include "sim/dynamics.h"
#include "sim/tracking.h"

namespace puppetry {
namespace {

struct Case {
  models::Creature creature;
  sim::Creature model;
  motion::Motion motion;
};

Case make(const std::string& creature, const std::string& gait, double seconds) {
  Case c{models::load_creature(creature), {}, {}};
  models::MjcfOptions mo;
  mo.self_collision = false;
  c.model = sim::Creature::build(models::body_spec(c.creature), mo);
  models::GaitOptions o;
  o.gait = gait;
  o.seconds = seconds;
  c.motion = models::generate_gait(c.creature, o).motion;
  return c;
}

double percentile_of(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(q * (v.size() - 1))];
}

motion::ContactLabels labels_of(const Case& c, const motion::Motion& m) { return motion::label_contacts(m, c.creature.roles()); }

sim::InverseDynamicsTrace analyse(const Case& c, const motion::Motion& m) { return sim::inverse_dynamics(c.model, m, labels_of(c, m)); }

TEST(InverseDynamics, StandingNeedsNoHandOfGod) {
  for (const char* creature : {"human", "dog", "hexapod"}) {
    const Case c = make(creature, "idle", 3);
    const sim::InverseDynamicsTrace t = analyse(c, c.motion);
    EXPECT_LT(percentile_of(t.residual_force_n, 0.9) / t.weight_n, 0.01) << creature;
    EXPECT_LT(percentile_of(t.residual_moment_nm, 0.9) / (t.weight_n * t.leg_length_m), 0.01) << creature;
    // The feet carry the weight.
    double carried = 0;
    for (int k = 0; k < t.feet; ++k) carried += t.contact_force_n[60 * t.feet + k];
    EXPECT_NEAR(carried / t.weight_n, 1.0, 0.05) << creature;
  }
}

// A foot labelled down supports the clip though its sole stands over the 3 cm band: captured feet
// stand 2-5 cm over a floor read from toe tips that dip at push-off. A dog standing 5 cm up keeps its
// zero-moment point over its paws; the support polygon the rollouts shift over stays the soles near the floor.
TEST(InverseDynamics, ALabelledFootSupportsTheClipStandingAboveTheBand) {
  const Case c = make("dog", "idle", 3);
  const motion::Motion up = motion::translate(c.motion, motion::Vec3(0, 0.05, 0));
  const sim::InverseDynamicsTrace t = sim::inverse_dynamics(c.model, up, labels_of(c, c.motion));
  for (int f = 0; f < t.frames; f += 10) {
    SCOPED_TRACE(f);
    EXPECT_EQ(t.zmp_outside_m[f], 0);
    EXPECT_TRUE(t.support_polygon_m[f].empty());
  }
}

// Three times too fast, a trot's flights need the body pulled down (a walk that fast has none).
TEST(InverseDynamics, ThreeTimesTooFastNeedsFarMoreHelp) {
  const Case c = make("dog", "trot", 6);
  motion::Motion fast = c.motion;
  fast.frame_time_s /= 3;  // the same poses in a third of the time
  const double normal = percentile_of(analyse(c, c.motion).residual_force_n, 0.9);
  const sim::InverseDynamicsTrace quick = analyse(c, fast);
  EXPECT_GT(percentile_of(quick.residual_force_n, 0.9), 3 * normal + 0.2 * quick.weight_n);
}

TEST(Tracking, TheAssistCarriesAWalkCloselyAndStandingNeedsNone) {
  for (const char* creature : {"human", "dog"}) {
    const Case c = make(creature, "walk", 4);
    sim::TrackingOptions o;
    o.assist = true;
    const std::vector<double> torques = analyse(c, c.motion).hinge_torque_nm;
    const motion::ContactLabels labels = labels_of(c, c.motion);
    const sim::TrackingTrace t = sim::track(c.model, c.motion, o, &torques, &labels);
    EXPECT_EQ(t.survived_frames, t.frames) << creature;
    EXPECT_LT(percentile_of(t.tracking_error_m, 0.5), 0.04) << creature;
  }
  // Standing on two feet (ankle torques from the flat soles) and on four.
  for (const char* creature : {"human", "dog"}) {
    const Case idle = make(creature, "idle", 4);
    const std::vector<double> torques = analyse(idle, idle.motion).hinge_torque_nm;
    const motion::ContactLabels labels = labels_of(idle, idle.motion);
    const sim::TrackingTrace alone = sim::track(idle.model, idle.motion, {}, &torques, &labels);
    EXPECT_EQ(alone.survived_frames, alone.frames) << creature << ": " << alone.failure;
    EXPECT_LT(percentile_of(alone.tracking_error_m, 0.9), 0.03) << creature;
  }
}

TEST(Tracking, AHexapodWalksWithoutHelp) {
  for (const char* gait : {"tripod", "wave"}) {
    const Case c = make("hexapod", gait, 4);
    const std::vector<double> torques = analyse(c, c.motion).hinge_torque_nm;
    const motion::ContactLabels labels = labels_of(c, c.motion);
    const sim::TrackingTrace alone = sim::track(c.model, c.motion, {}, &torques, &labels);
    EXPECT_EQ(alone.survived_frames, alone.frames) << gait << ": " << alone.failure;
    EXPECT_LT(percentile_of(alone.tracking_error_m, 0.5), 0.035) << gait;  // measured 1.9 and 2.5 cm (a 10 cm leg)
  }
}

// Swing legs stiff, stance legs compliant: the dog's walk stays up on its own for its whole 6 s
// (with one stiffness for all legs it fell after 1.9 s).
TEST(Tracking, ADogWalksWithoutHelp) {
  const Case c = make("dog", "walk", 6);
  const std::vector<double> torques = analyse(c, c.motion).hinge_torque_nm;
  const motion::ContactLabels labels = labels_of(c, c.motion);
  const sim::TrackingTrace alone = sim::track(c.model, c.motion, {}, &torques, &labels);
  EXPECT_EQ(alone.survived_frames, alone.frames) << alone.failure;
  EXPECT_LT(percentile_of(alone.tracking_error_m, 0.5), 0.05);
}

TEST(Tracking, LabelsOfAnotherMotionAreRefused) {
  const Case c = make("dog", "walk", 2);
  const Case other = make("dog", "walk", 3);
  const motion::ContactLabels wrong = labels_of(other, other.motion);
  EXPECT_THROW(sim::track(c.model, c.motion, {}, nullptr, &wrong), motion::Error);
}

TEST(Tracking, AFastMotionNeedsMoreAssist) {
  const Case c = make("human", "walk", 4);
  motion::Motion fast = c.motion;
  fast.frame_time_s /= 3;
  sim::TrackingOptions o;
  o.assist = true;
  auto mean_assist = [&](const motion::Motion& m) {
    const std::vector<double> torques = analyse(c, m).hinge_torque_nm;
    const motion::ContactLabels labels = labels_of(c, m);
    const sim::TrackingTrace t = sim::track(c.model, m, o, &torques, &labels);
    double sum = 0;
    for (double f : t.assist_force_n) sum += f / t.frames;
    return sum / t.weight_n;
  };
  EXPECT_GT(mean_assist(fast), 1.5 * mean_assist(c.motion));
}

TEST(SimErrors, MujocoErrorsThrowInsteadOfExiting) {
  sim::install_mujoco_error_handler();
  EXPECT_THROW(mju_error("deliberate"), motion::Error);
}

}  // namespace
}  // namespace puppetry
