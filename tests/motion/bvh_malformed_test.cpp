// Every file in tests/data/malformed gives a clear error naming the file and line, never a crash.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>

#include "../test_data.h"
#include "motion/bvh.h"
#include "motion/error.h"

using namespace puppetry::motion;

namespace {

// file → (line, words the message must hold)
const std::map<std::string, std::pair<int, std::string>> kExpected = {
    {"bad_channel_count.bvh", {10, "expected a channel name"}},
    {"channel_count_over_six.bvh", {9, "channel count must be 0 to 6"}},
    {"duplicate_name.bvh", {7, "duplicate joint name 'Hips'"}},
    {"empty.bvh", {1, "expected 'HIERARCHY'"}},
    {"frame_count_less_data.bvh", {21, "file ends after 2 of the 5 frames"}},
    {"frame_count_more_data.bvh", {20, "more frame data than the 1 frames"}},
    {"garbage.bvh", {1, "expected 'HIERARCHY'"}},
    {"huge_frame_count.bvh", {20, "file ends after 1 of the 4000000000000 frames"}},
    {"inf_value.bvh", {20, "not finite"}},
    {"missing_brace.bvh", {15, "found 'MOTION'"}},
    {"missing_hierarchy.bvh", {1, "expected 'HIERARCHY'"}},
    {"missing_motion.bvh", {16, "expected 'MOTION'"}},
    {"missing_offset.bvh", {5, "has no OFFSET"}},
    {"misspelled_keyword.bvh", {8, "found 'OFSET'"}},
    {"nan_value.bvh", {20, "not finite"}},
    {"negative_frame_count.bvh", {17, "negative frame count"}},
    {"non_numeric.bvh", {20, "expected a channel value, found 'abc'"}},
    {"non_numeric_offset.bvh", {8, "expected an OFFSET value, found '-1O'"}},
    {"out_of_range.bvh", {19, "out of range"}},
    {"overflow_frame_count.bvh", {17, "expected a frame count"}},
    {"too_many_values.bvh", {20, "more than the 9 values"}},
    {"truncated.bvh", {20, "frame 1 has 5 values, expected 9"}},
    {"truncated_header.bvh", {8, "found end of file"}},
    {"two_roots.bvh", {17, "second ROOT"}},
    {"unknown_channel.bvh", {5, "found 'Wrotation'"}},
    {"zero_frame_time.bvh", {18, "frame time must be positive"}},
};

}  // namespace

TEST(BvhMalformed, EachFileGivesItsErrorWithFileAndLine) {
  const std::string dir = puppetry::test::fixture("malformed");
  size_t seen = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    SCOPED_TRACE(name);
    auto it = kExpected.find(name);
    ASSERT_NE(it, kExpected.end()) << "add an expectation for " << name;
    ++seen;
    try {
      read_bvh(entry.path().string());
      ADD_FAILURE() << "accepted a malformed file";
    } catch (const Error& e) {
      const std::string msg = e.what();
      const std::string where = entry.path().string() + ":" + std::to_string(it->second.first) + ": ";
      EXPECT_EQ(msg.rfind(where, 0), 0u) << msg;
      EXPECT_NE(msg.find(it->second.second), std::string::npos) << msg;
    }
  }
  EXPECT_EQ(seen, kExpected.size());
}

TEST(BvhMalformed, EveryTruncationOfAValidFileIsRejectedOrReadCleanly) {
  // Cut a valid file at every byte: the parser must either read a motion or throw Error.
  const std::string text = "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
                           "JOINT Leg\n{\nOFFSET 0 -10 0\nCHANNELS 3 Zrotation Xrotation Yrotation\nEnd Site\n{\nOFFSET 0 -10 0\n}\n}\n}\n"
                           "MOTION\nFrames: 2\nFrame Time: 0.0333333\n0 10 0 0 0 0 0 0 0\n0 10 0 0 0 0 0 0 0\n";
  int accepted = 0;
  for (size_t n = 0; n < text.size(); ++n) {
    try {
      parse_bvh(text.substr(0, n), "cut");
      ++accepted;
    } catch (const Error&) {
    }
  }
  EXPECT_EQ(accepted, 1);  // only the cut of the final newline leaves a whole file
  EXPECT_NO_THROW(parse_bvh(text, "whole"));
}
