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
// not move, nothing is under the floor, every planted foot is within reach.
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
    double worst = 0;
    for (const auto& [on, off] : r.summary.stances_s[i]) {
      const int first = static_cast<int>(std::ceil(on * 60 - 1e-9)), last = static_cast<int>(std::floor(off * 60 + 1e-9));
      for (int f = first; f <= last && f < m.frame_count(); ++f) {
        worst = std::max(worst, (poses.position(f, c.legs[i].tip) - poses.position(first, c.legs[i].tip)).norm());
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

INSTANTIATE_TEST_SUITE_P(Builtin, EveryGait, ::testing::ValuesIn(all_cases()), [](const auto& info) {
  return info.param.creature + "_" + info.param.gait;
});

}  // namespace
}  // namespace puppetry
