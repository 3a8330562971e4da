// Gait phase and balance geometry: sinusoid fits recover what they are given, every built-in gait
// is named by its relative phases, contact patterns compare across species, hulls measure right.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "metrics/phase.h"
#include "models/creature.h"
#include "models/gait.h"
#include "motion/contacts.h"

namespace puppetry {
namespace {

TEST(Phase, TheSinusoidFitRecoversFrequencyAndPhaseThroughNoise) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 0.2);
  const double dt = 1.0 / 60, hz = 1.7;
  std::vector<std::vector<double>> y(2, std::vector<double>(360));
  for (int i = 0; i < 360; ++i) {
    y[0][i] = 0.8 * std::sin(2 * M_PI * (hz * i * dt + 0.3)) + 0.5 + noise(rng);
    y[1][i] = 0.4 * std::sin(2 * M_PI * (hz * i * dt + 0.8)) - 0.1 + noise(rng);
  }
  const metrics::SinusoidFit fit = metrics::fit_sinusoids(y, dt);
  EXPECT_NEAR(fit.frequency_hz, hz, 0.01);
  EXPECT_NEAR(fit.phase_cycles[0], 0.3, 0.02);
  EXPECT_NEAR(fit.phase_cycles[1], 0.8, 0.03);
  EXPECT_NEAR(fit.amplitude[0], 0.8, 0.05);
  EXPECT_NEAR(fit.offset[1], -0.1, 0.03);
  EXPECT_GT(fit.r2, 0.7);
}

// Eight seconds of a built-in gait as the phase analysis sees it: contact labels and foot places.
struct GaitContacts {
  std::vector<uint8_t> contact;  // [frame * feet + foot]
  int feet = 0;
  double frame_time_s = 0;
  std::vector<metrics::FootPlace> places;
  metrics::GaitPhase phase;
};

GaitContacts gait_contacts(const std::string& creature, const std::string& gait) {
  const models::Creature c = models::load_creature(creature);
  models::GaitOptions o;
  o.gait = gait;
  o.seconds = 8;
  const motion::Motion m = models::generate_gait(c, o).motion;
  const motion::ContactLabels labels = motion::label_contacts(m, c.roles());
  GaitContacts g;
  for (int f = 0; f < labels.frames; ++f) {
    for (size_t k = 0; k < labels.feet.size(); ++k) g.contact.push_back(labels.in_contact(static_cast<int>(k), f));
  }
  g.feet = static_cast<int>(labels.feet.size());
  g.frame_time_s = m.frame_time_s;
  g.places = metrics::foot_places(m, c.roles(), labels.feet);
  g.phase = metrics::analyse_phase(g.contact, g.feet, g.frame_time_s, g.places);
  return g;
}

struct NamedGait {
  const char* creature;
  const char* gait;
  const char* expected;
};

class PhaseOfGait : public ::testing::TestWithParam<NamedGait> {};

TEST_P(PhaseOfGait, RelativePhasesNameTheGait) {
  const metrics::GaitPhase p = gait_contacts(GetParam().creature, GetParam().gait).phase;
  ASSERT_TRUE(p.valid);
  EXPECT_EQ(p.nearest_gait, GetParam().expected);
  EXPECT_LT(p.distance_cycles, 0.05);
  EXPECT_EQ(p.fitted_windows, p.windows);
}

INSTANTIATE_TEST_SUITE_P(Builtin, PhaseOfGait,
                         ::testing::Values(NamedGait{"human", "walk", "walk or run"}, NamedGait{"human", "run", "walk or run"},
                                           NamedGait{"dog", "walk", "lateral-sequence walk"}, NamedGait{"dog", "trot", "trot"},
                                           NamedGait{"dog", "canter", "canter (left lead)"},
                                           NamedGait{"dog", "gallop", "rotary gallop (left lead)"},
                                           NamedGait{"hexapod", "tripod", "tripod"}, NamedGait{"hexapod", "wave", "wave"}),
                         [](const ::testing::TestParamInfo<NamedGait>& info) {
                           return std::string(info.param.creature) + "_" + info.param.gait;
                         });

TEST(Phase, FootPlacesFollowTheBody) {
  const std::vector<metrics::FootPlace> p = gait_contacts("dog", "walk").places;
  ASSERT_EQ(p.size(), 4u);  // left fore, right fore, left hind, right hind
  EXPECT_EQ(p[0].side, 0);
  EXPECT_EQ(p[1].side, 1);
  EXPECT_EQ(p[0].rank_from_front, 0);
  EXPECT_EQ(p[2].rank_from_front, 1);
  EXPECT_EQ(p[3].rank_from_back, 0);
}

TEST(Phase, ContactPatternsCorrelateWhenTheFeetAlternateAlike) {
  // A human's alternating feet against a dog's hind paws: a walk matches, a gallop (hind paws
  // nearly together) does not.
  const GaitContacts human = gait_contacts("human", "walk"), walk = gait_contacts("dog", "walk"),
                     gallop = gait_contacts("dog", "gallop");
  auto against_human = [&](const GaitContacts& g) {
    return metrics::contact_correlation(g.contact, g.places, g.frame_time_s, g.phase.frequency_hz, human.contact, human.places,
                                        human.frame_time_s, human.phase.frequency_hz);
  };
  const auto with_walk = against_human(walk), with_gallop = against_human(gallop);
  ASSERT_TRUE(with_walk && with_gallop);
  EXPECT_GT(*with_walk, 0.8);
  EXPECT_LT(*with_gallop, 0.5);
}


}  // namespace
}  // namespace puppetry
