// The sampled tracking search: a rollout resumes exactly where it was saved, the search's result
// replays from its offsets and does not depend on the thread count, it keeps a creature up where
// plain tracking falls, and it refuses what it cannot do.
#include <gtest/gtest.h>

#include "models/creature.h"
#include "models/gait.h"
#include "motion/contacts.h"
#include "motion/error.h"
#include "sim/dynamics.h"
#include "sim/replay.h"
#include "sim/search.h"

namespace puppetry {
namespace {

struct Trot {
  models::Creature creature = models::load_creature("dog");
  sim::Creature model;
  motion::Motion motion;
  motion::ContactLabels labels;
  std::vector<double> torques;
  explicit Trot(double seconds) {
    models::MjcfOptions mo;
    mo.self_collision = false;
    model = sim::Creature::build(models::body_spec(creature), mo);
    models::GaitOptions o;
    o.gait = "trot";
    o.seconds = seconds;
    motion = models::generate_gait(creature, o).motion;
    labels = motion::label_contacts(motion, creature.roles());
    torques = sim::inverse_dynamics(model, motion, labels).hinge_torque_nm;
  }
};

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
  // One continuous rollout with the offsets it found goes exactly where the search went.
  sim::Tracker tracker(t.model, t.motion, {}, &t.torques, &t.labels);
  sim::DataPtr d = tracker.start();
  const int nu = tracker.model()->nu;
  for (int f = 0; f + 1 < one.trace.survived_frames; ++f) {
    tracker.advance(d.get(), f, &one.target_offset_rad[static_cast<size_t>(f + 1) * nu]);
    const sim::FrameCheck check = tracker.check(d.get(), f + 1);
    ASSERT_TRUE(check.failure.empty()) << "frame " << f + 1 << ": " << check.failure;
    ASSERT_EQ(check.tracking_error_m, one.trace.tracking_error_m[f + 1]) << "frame " << f + 1;
  }
}

TEST(Search, KeepsTheTrotUpAtLeastTwiceAsLongAsPlainTracking) {
  const Trot t(2);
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
