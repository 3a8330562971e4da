#include <gtest/gtest.h>

#include "../test_data.h"
#include "motion/bvh.h"
#include "motion/contacts.h"
#include "motion/fk.h"
#include "motion/normalise.h"
#include "../fixtures.h"

using namespace puppetry::motion;

namespace {

// Stance onsets of all feet in time order, as foot indices.
std::vector<int> onset_sequence(const ContactLabels& c) {
  std::vector<std::pair<int, int>> onsets;
  for (size_t i = 0; i < c.feet.size(); ++i)
    for (int f = 1; f < c.frames; ++f)
      if (c.in_contact(static_cast<int>(i), f) && !c.in_contact(static_cast<int>(i), f - 1)) onsets.push_back({f, static_cast<int>(i)});
  std::sort(onsets.begin(), onsets.end());
  std::vector<int> seq;
  for (auto [f, i] : onsets) seq.push_back(i);
  return seq;
}

ContactLabels labels_of(const std::string& rel, Motion* out = nullptr) {
  const Motion m = normalise(read_bvh(puppetry::test::shared_file(rel)));
  if (out) *out = m;
  return label_contacts(m, detect_roles(m));
}

}  // namespace

TEST(Contacts, BuiltinWalkHasTheDutyFactorItWasMadeWith) {
  const Motion m = puppetry::test::human_walk();
  const ContactLabels c = label_contacts(m, detect_roles(m));
  ASSERT_EQ(c.feet.size(), 2u);
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(c.duty_factor(i), 0.62, 0.05);  // the human walk's duty factor
  const std::vector<int> seq = onset_sequence(c);
  for (size_t k = 1; k < seq.size(); ++k) EXPECT_NE(seq[k], seq[k - 1]);
}

TEST(ContactsShared, CmuWalksAlternateFeetWithWalkingDutyFactors) {
  REQUIRE_SHARED_DATA();
  for (const char* rel : {"cmu-cgspeed-mb/02_01.bvh", "cmu-cgspeed-mb/06_01.bvh", "cmu-cgspeed-mb/07_04.bvh",
                          "cmu-cgspeed-mb/07_12.bvh"}) {
    SCOPED_TRACE(rel);
    const ContactLabels c = labels_of(rel);
    ASSERT_EQ(c.feet.size(), 2u);
    for (int i = 0; i < 2; ++i) {
      EXPECT_GT(c.duty_factor(i), 0.45);  // walking: each foot down more than half the time
      EXPECT_LT(c.duty_factor(i), 0.85);
      EXPECT_GE(c.stance_count(i), 2);
    }
    const std::vector<int> seq = onset_sequence(c);
    ASSERT_GE(seq.size(), 3u);
    for (size_t k = 1; k < seq.size(); ++k) EXPECT_NE(seq[k], seq[k - 1]) << "two onsets of one foot in a row";
    // Double support exists in a walk, flight does not.
    int both = 0, none = 0;
    for (int f = 0; f < c.frames; ++f) {
      both += c.in_contact(0, f) && c.in_contact(1, f);
      none += !c.in_contact(0, f) && !c.in_contact(1, f);
    }
    EXPECT_GT(both, 0);
    EXPECT_LT(none, c.frames / 20);
  }
}

TEST(ContactsShared, CmuRunsHaveFlight) {
  REQUIRE_SHARED_DATA();
  for (const char* rel : {"cmu-cgspeed-mb/02_03.bvh", "cmu-cgspeed-mb/09_01.bvh"}) {
    const ContactLabels c = labels_of(rel);
    int none = 0;
    for (int f = 0; f < c.frames; ++f) none += !c.in_contact(0, f) && !c.in_contact(1, f);
    EXPECT_GT(none, c.frames / 10) << rel;
    for (int i = 0; i < 2; ++i) EXPECT_LT(c.duty_factor(i), 0.45) << rel;
  }
}

TEST(ContactsShared, DogWalkAndTrotFeetStepInTurnWithSensibleDutyFactors) {
  REQUIRE_SHARED_DATA();
  // D1_047z: continuous walk. D1_009: idle, walk, trot (first 3 s are standing).
  for (const auto& [rel, first_s] : std::vector<std::pair<std::string, double>>{
           {"mann-dog/bvh/D1_047z_KAN01_004.bvh", 0.0}, {"mann-dog/bvh/D1_009_KAN01_001.bvh", 3.5}}) {
    SCOPED_TRACE(rel);
    Motion m;
    const ContactLabels c = labels_of(rel, &m);
    ASSERT_EQ(c.feet.size(), 4u);
    const int first = static_cast<int>(first_s * m.fps());
    for (int i = 0; i < 4; ++i) {
      int down = 0;
      for (int f = first; f < c.frames; ++f) down += c.in_contact(i, f);
      const double duty = static_cast<double>(down) / (c.frames - first);
      EXPECT_GT(duty, 0.3);  // a trot goes down to about 0.35
      EXPECT_LT(duty, 0.9);
      EXPECT_GE(c.stance_count(i), 5);
    }
    // Left and right of each pair alternate: each is often down alone, both up only in the trot's swings.
    for (int pair : {0, 2}) {
      int both_up = 0, left_only = 0, right_only = 0;
      for (int f = first; f < c.frames; ++f) {
        const bool l = c.in_contact(pair, f), r = c.in_contact(pair + 1, f);
        both_up += !l && !r;
        left_only += l && !r;
        right_only += r && !l;
      }
      EXPECT_LT(both_up, (c.frames - first) / 4);
      EXPECT_GT(left_only, (c.frames - first) / 10);
      EXPECT_GT(right_only, (c.frames - first) / 10);
    }
  }
}
