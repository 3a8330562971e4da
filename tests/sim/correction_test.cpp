// The corrections to plain tracking, the window search and predictive sampling: a rollout resumes
// exactly where it was saved, their results replay from their offsets and do not depend on the
// thread count, they keep a creature up where plain tracking falls (predictive sampling the dog's
// trot and the human's walk to the end), and they refuse what they cannot do.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "models/creature.h"
#include "models/gait.h"
#include "motion/contacts.h"
#include "motion/error.h"
#include "sim/dynamics.h"
#include "sim/replay.h"
#include "sim/predictive.h"
#include "sim/search.h"

namespace puppetry {
namespace {

struct Gait {
  models::Creature creature;
  sim::Creature model;
  motion::Motion motion;
  motion::ContactLabels labels;
  std::vector<double> torques;
  Gait(const std::string& name, const std::string& gait, double seconds) : creature(models::load_creature(name)) {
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

struct Trot : Gait {
  explicit Trot(double seconds) : Gait("dog", "trot", seconds) {}
};

// One continuous rollout with the offsets a correction ran with goes exactly where it went.
void expect_replays(const Gait& t, const std::vector<double>& offsets_rad, const sim::TrackingTrace& trace) {
  sim::Tracker tracker(t.model, t.motion, {}, &t.torques, &t.labels);
  sim::DataPtr d = tracker.start();
  const int nu = tracker.model()->nu;
  for (int f = 0; f + 1 < trace.survived_frames; ++f) {
    tracker.advance(d.get(), f, &offsets_rad[static_cast<size_t>(f + 1) * nu]);
    const sim::FrameCheck check = tracker.check(d.get(), f + 1);
    ASSERT_TRUE(check.failure.empty()) << "frame " << f + 1 << ": " << check.failure;
    ASSERT_EQ(check.tracking_error_m, trace.tracking_error_m[f + 1]) << "frame " << f + 1;
  }
}

TEST(Tracker, AResumedRolloutCarriesOnExactlyAsIfItHadNeverStopped) {
  const Trot t(1);
  sim::Tracker tracker(t.model, t.motion, {}, &t.torques, &t.labels);
  sim::DataPtr d = tracker.start();
  for (int f = 0; f < 20; ++f) tracker.advance(d.get(), f);
  const sim::RolloutPoint at20 = tracker.save(d.get());
  for (int f = 20; f < 40; ++f) tracker.advance(d.get(), f);
  const std::vector<double> straight(d->qpos, d->qpos + tracker.model()->nq);
  // Elsewhere in between, then back.
  const std::vector<double> push(tracker.model()->nu, 0.1);
  for (int f = 40; f < 45; ++f) tracker.advance(d.get(), f, push.data());
  tracker.resume(at20, d.get());
  for (int f = 20; f < 40; ++f) tracker.advance(d.get(), f);
  for (int i = 0; i < tracker.model()->nq; ++i) ASSERT_EQ(d->qpos[i], straight[i]) << "qpos " << i;
}

TEST(Search, ReplaysFromItsOffsetsAndDoesNotDependOnTheThreads) {
  const Trot t(1.5);
  sim::SearchOptions o;
  o.beam = 2, o.samples = 4, o.retries = 2, o.threads = 1;
  const sim::SearchSummary one = sim::search_tracking(t.model, t.motion, {}, &t.torques, &t.labels, o);
  o.threads = 2;
  const sim::SearchSummary two = sim::search_tracking(t.model, t.motion, {}, &t.torques, &t.labels, o);
  ASSERT_EQ(one.trace.survived_frames, two.trace.survived_frames);
  EXPECT_EQ(one.target_offset_rad, two.target_offset_rad);
  EXPECT_EQ(one.trace.tracking_error_m, two.trace.tracking_error_m);
  EXPECT_EQ(one.trials, two.trials);
  expect_replays(t, one.target_offset_rad, one.trace);
}

TEST(Search, KeepsTheCanterUpAtLeastTwiceAsLongAsPlainTracking) {
  const Gait t("dog", "canter", 2);
  const sim::TrackingTrace plain = sim::track(t.model, t.motion, {}, &t.torques, &t.labels);
  ASSERT_LT(plain.survived_frames, plain.frames) << "plain tracking no longer falls: this test needs a harder clip";
  sim::SearchOptions o;
  o.beam = 4, o.samples = 4, o.retries = 3;
  const sim::SearchSummary s = sim::search_tracking(t.model, t.motion, {}, &t.torques, &t.labels, o);
  EXPECT_GE(s.trace.survived_frames, 2 * plain.survived_frames) << "plain " << plain.survived_frames << ", searched "
                                                                 << s.trace.survived_frames << " (" << s.trace.failure << ")";
}

TEST(Search, RefusesTheAssistAndImpossibleOptions) {
  const Trot t(0.5);
  sim::TrackingOptions assisted;
  assisted.assist = true;
  EXPECT_THROW(sim::search_tracking(t.model, t.motion, assisted, nullptr, &t.labels), motion::Error);
  sim::SearchOptions o;
  o.beam = 0;
  EXPECT_THROW(sim::search_tracking(t.model, t.motion, {}, nullptr, &t.labels, o), motion::Error);
  o = {};
  o.shift_m = -1;
  EXPECT_THROW(sim::search_tracking(t.model, t.motion, {}, nullptr, &t.labels, o), motion::Error);
}

TEST(Predictive, KeepsUpTheDogsTrotAndTheHumansWalkWherePlainTrackingFalls) {
  for (const auto& [creature, gait] : {std::pair<const char*, const char*>{"dog", "trot"}, {"human", "walk"}}) {
    SCOPED_TRACE(std::string(creature) + " " + gait);
    const Gait c(creature, gait, 3);
    const sim::TrackingTrace plain = sim::track(c.model, c.motion, {}, &c.torques, &c.labels);
    ASSERT_LT(plain.survived_frames, plain.frames) << "plain tracking no longer falls: this test needs a harder clip";
    const sim::PredictiveSummary p = sim::predictive_tracking(c.model, c.motion, {}, &c.torques, &c.labels);
    EXPECT_EQ(p.trace.survived_frames, p.trace.frames) << "plain " << plain.survived_frames << ", predictive " << p.trace.survived_frames
                                                       << " (" << p.trace.failure << ")";
    EXPECT_TRUE(p.trace.failure.empty()) << p.trace.failure;
  }
}

TEST(Predictive, ReplaysFromItsOffsetsAndDoesNotDependOnTheThreads) {
  const Trot c(1.5);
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
  expect_replays(c, one.target_offset_rad, one.trace);
}

TEST(Predictive, RefusesTheAssistAndImpossibleOptions) {
  const Trot c(0.5);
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

TEST(SupportLabels, CountASoleNearTheFloorAsDown) {
  const Trot t(1);
  const sim::ReplayTrace replay = sim::kinematic_replay(t.model, t.motion);
  const motion::ContactLabels support = sim::support_labels(t.labels, replay, 0.03);
  int added = 0;
  for (int k = 0; k < replay.feet; ++k) {
    for (int f = 0; f < replay.frames; ++f) {
      const bool low = replay.sole_height_m[static_cast<size_t>(f) * replay.feet + k] < 0.03;
      EXPECT_EQ(support.in_contact(k, f), t.labels.in_contact(k, f) || low) << "foot " << k << " frame " << f;
      added += support.in_contact(k, f) && !t.labels.in_contact(k, f);
    }
  }
  EXPECT_GT(added, 0) << "a trot's paws skim the floor at lift-off and touch-down";
  motion::ContactLabels short_labels = t.labels;
  short_labels.frames -= 1;
  EXPECT_THROW(sim::support_labels(short_labels, replay, 0.03), motion::Error);
}

}  // namespace
}  // namespace puppetry
