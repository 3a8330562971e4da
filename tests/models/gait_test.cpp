// Every built-in creature × gait: loads in the motion core, no slip, no penetration, and the
// requested stride frequency and duty factor, all measured with the motion core's contact labels.
#include <gtest/gtest.h>

#include <cmath>

#include "gait_checks.h"
#include "metrics/gait_timing.h"
#include "models/creature.h"
#include "models/gait.h"
#include "motion/bvh.h"
#include "motion/fk.h"

namespace puppetry {
namespace {

struct Case {
  std::string creature, gait;
};

std::vector<Case> all_cases() {
  std::vector<Case> cases;
  for (const std::string& c : models::builtin_creature_names()) {
    for (const models::GaitSpec& g : models::gaits_for(models::load_creature(c).plan.kind)) cases.push_back({c, g.name});
  }
  return cases;
}

class EveryGait : public ::testing::TestWithParam<Case> {
 protected:
  models::GaitResult generate(double fps) const {
    models::GaitOptions o;
    o.gait = GetParam().gait;
    o.seconds = 10;
    o.fps = fps;
    return models::generate_gait(models::load_creature(GetParam().creature), o);
  }
};

// The generator's own promise, at the default 60 fps: through the commanded stances the foot does
// not move where it stands, nothing is under the floor, every planted foot is within reach.
TEST_P(EveryGait, HoldsPlantedFeetStillAndStaysAboveTheFloor) {
  const Case& tc = GetParam();
  const models::Creature c = models::load_creature(tc.creature);
  const models::GaitResult r = generate(60);
  // Through the motion core: BVH text and back, as a user's tool would read it.
  const motion::Motion m = motion::parse_bvh(motion::format_bvh(r.motion), tc.creature + "_" + tc.gait + ".bvh");
  ASSERT_EQ(m.frame_count(), 600);
  EXPECT_EQ(r.summary.unreachable_frames, 0);
  EXPECT_GE(test::lowest_point_m(m), -0.001);
  const motion::Poses poses = motion::forward_kinematics(m);
  for (size_t i = 0; i < c.legs.size(); ++i) {
    const int p = test::standing_point(c, static_cast<int>(i));
    double worst = 0;
    for (const auto& [on, off] : r.summary.stances_s[i]) {
      const int first = static_cast<int>(std::ceil(on * 60 - 1e-9)), last = static_cast<int>(std::floor(off * 60 + 1e-9));
      for (int f = first; f <= last && f < m.frame_count(); ++f) {
        worst = std::max(worst, (poses.position(f, p) - poses.position(first, p)).norm());
      }
    }
    EXPECT_LE(worst, 0.001) << c.plan.legs[i].name;
  }
}

// Measured as any tool would: the motion core's contact labels. At 120 fps, so a frame's
// quantisation (±1 frame per touchdown and liftoff) stays well inside the 5 % tolerance.
TEST_P(EveryGait, ContactLabelsShowNoSlipAndTheRequestedTiming) {
  const Case& tc = GetParam();
  const models::Creature c = models::load_creature(tc.creature);
  const models::GaitResult r = generate(120);
  const motion::Motion& m = r.motion;
  const motion::ContactLabels labels = motion::label_contacts(m, c.roles());
  ASSERT_EQ(labels.feet.size(), c.legs.size());
  EXPECT_LE(test::max_stance_slip_m(m, labels), 0.01);
  const metrics::GaitTiming timing = metrics::gait_timing(labels, m.frame_time_s);
  for (size_t i = 0; i < labels.feet.size(); ++i) {
    const metrics::LimbTiming& limb = timing.limbs[i];
    SCOPED_TRACE(m.skeleton.joints[labels.feet[i]].name);
    if (!models::find_gait(c.plan.kind, tc.gait).stepping) {
      EXPECT_TRUE(limb.touchdowns.empty());
      EXPECT_EQ(limb.duty_factor, 1.0);
      continue;
    }
    EXPECT_NEAR(limb.stride_hz, r.summary.stride_hz, 0.05 * r.summary.stride_hz);
    EXPECT_NEAR(limb.duty_factor, r.summary.duty_factor, 0.05 * r.summary.duty_factor);
  }
}

// How far each leg's ankle rises over the last part of its stances (not the last): the push-off.
double heel_rise_m(const std::string& gait) {
  const models::Creature c = models::load_creature("human");
  models::GaitOptions o;
  o.gait = gait;
  o.seconds = 6;
  const models::GaitResult r = models::generate_gait(c, o);
  const motion::Poses poses = motion::forward_kinematics(r.motion);
  double least = 1e9;
  for (size_t i = 0; i < c.legs.size(); ++i) {
    const auto& stances = r.summary.stances_s[i];
    for (size_t k = 0; k + 1 < stances.size(); ++k) {
      const int first = static_cast<int>(std::ceil(stances[k].first * 60)), last = static_cast<int>(std::floor(stances[k].second * 60));
      if (first <= 0 || last >= r.motion.frame_count()) continue;  // cut by the clip's ends
      const int ankle = c.legs[i].joints[2];
      least = std::min(least, poses.position(last, ankle).y() - poses.position((first + last) / 2, ankle).y());
    }
  }
  return least;
}

// A walking human pushes off from its toes: the heel rises before the foot leaves (the toe stays
// put: EveryGait above). A running one lands and leaves on a level foot.
TEST(HumanGait, WalkingRisesOnTheToesBeforeLiftOffRunningDoesNot) {
  EXPECT_GT(heel_rise_m("walk"), 0.03);
  EXPECT_LT(std::abs(heel_rise_m("run")), 0.01);
}

INSTANTIATE_TEST_SUITE_P(Builtin, EveryGait, ::testing::ValuesIn(all_cases()), [](const auto& info) {
  return info.param.creature + "_" + info.param.gait;
});

}  // namespace
}  // namespace puppetry
