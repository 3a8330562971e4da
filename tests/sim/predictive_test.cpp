// Predictive sampling over the servo controller: it keeps up a quadruped's trot and a biped's walk
// that plain tracking drops, its result replays from its offsets and does not depend on the thread
// count, and it refuses what it cannot do.
#include <gtest/gtest.h>

#include "models/creature.h"
#include "models/gait.h"
#include "motion/contacts.h"
#include "motion/error.h"
#include "sim/dynamics.h"
#include "sim/predictive.h"

namespace puppetry {
namespace {

struct Clip {
  models::Creature creature;
  sim::Creature model;
  motion::Motion motion;
  motion::ContactLabels labels;
  std::vector<double> torques;
  Clip(const std::string& name, const std::string& gait, double seconds) : creature(models::load_creature(name)) {
    models::MjcfOptions mo;
    mo.self_collision = false;
    model = sim::Creature::build(models::body_spec(creature), mo);
    models::GaitOptions o;
    o.gait = gait;
    o.seconds = seconds;
    motion = models::generate_gait(creature, o).motion;
    labels = motion::label_contacts(motion, creature.roles());
    torques = sim::inverse_dynamics(model, motion, labels).hinge_torque_nm;
  }
};

TEST(Predictive, KeepsUpTheDogsTrotAndTheHumansWalkWherePlainTrackingFalls) {
  for (const auto& [creature, gait] : {std::pair<const char*, const char*>{"dog", "trot"}, {"human", "walk"}}) {
    SCOPED_TRACE(std::string(creature) + " " + gait);
    const Clip c(creature, gait, 3);
    const sim::TrackingTrace plain = sim::track(c.model, c.motion, {}, &c.torques, &c.labels);
    ASSERT_LT(plain.survived_frames, plain.frames) << "plain tracking no longer falls: this test needs a harder clip";
    const sim::PredictiveSummary p = sim::predictive_tracking(c.model, c.motion, {}, &c.torques, &c.labels);
    EXPECT_EQ(p.trace.survived_frames, p.trace.frames) << "plain " << plain.survived_frames << ", predictive " << p.trace.survived_frames
                                                       << " (" << p.trace.failure << ")";
    EXPECT_TRUE(p.trace.failure.empty()) << p.trace.failure;
  }
}

TEST(Predictive, ReplaysFromItsOffsetsAndDoesNotDependOnTheThreads) {
  const Clip c("dog", "trot", 1.5);
  sim::PredictiveOptions o;
  o.threads = 1;
  const sim::PredictiveSummary one = sim::predictive_tracking(c.model, c.motion, {}, &c.torques, &c.labels, o);
  o.threads = 2;
  const sim::PredictiveSummary two = sim::predictive_tracking(c.model, c.motion, {}, &c.torques, &c.labels, o);
  ASSERT_EQ(one.trace.survived_frames, two.trace.survived_frames);
  EXPECT_EQ(one.target_offset_rad, two.target_offset_rad);
  EXPECT_EQ(one.trace.tracking_error_m, two.trace.tracking_error_m);
  EXPECT_EQ(one.rollouts, two.rollouts);
  // The offsets are not all zero: it did correct something.
  EXPECT_TRUE(std::any_of(one.target_offset_rad.begin(), one.target_offset_rad.end(), [](double v) { return v != 0; }));
  // One continuous rollout with its offsets goes exactly where it went.
  sim::Tracker tracker(c.model, c.motion, {}, &c.torques, &c.labels);
  sim::DataPtr d = tracker.start();
  const int nu = tracker.model()->nu;
  for (int f = 0; f + 1 < one.trace.survived_frames; ++f) {
    tracker.advance(d.get(), f, &one.target_offset_rad[static_cast<size_t>(f + 1) * nu]);
    const sim::FrameCheck check = tracker.check(d.get(), f + 1);
    ASSERT_TRUE(check.failure.empty()) << "frame " << f + 1 << ": " << check.failure;
    ASSERT_EQ(check.tracking_error_m, one.trace.tracking_error_m[f + 1]) << "frame " << f + 1;
  }
}

TEST(Predictive, RefusesTheAssistAndImpossibleOptions) {
  const Clip c("dog", "trot", 0.5);
  sim::TrackingOptions assisted;
  assisted.assist = true;
  EXPECT_THROW(sim::predictive_tracking(c.model, c.motion, assisted, nullptr, &c.labels), motion::Error);
  auto refused = [&](void (*change)(sim::PredictiveOptions&)) {
    sim::PredictiveOptions o;
    change(o);
    EXPECT_THROW(sim::predictive_tracking(c.model, c.motion, {}, nullptr, &c.labels, o), motion::Error);
  };
  refused([](sim::PredictiveOptions& o) { o.samples = 1; });
  refused([](sim::PredictiveOptions& o) { o.replan_s = 1, o.horizon_s = 0.3; });
  refused([](sim::PredictiveOptions& o) { o.step_m = -1; });
  refused([](sim::PredictiveOptions& o) { o.budget = 0; });
  refused([](sim::PredictiveOptions& o) { o.escalation_spread = std::nan(""); });
}

}  // namespace
}  // namespace puppetry
