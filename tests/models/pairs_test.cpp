// Matched pairs: the same gait class, Froude number, phase and duration for two creatures, and a
// manifest that says so.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "models/pairs.h"
#include "motion/bvh.h"
#include "motion/error.h"
#include "motion/file_io.h"

namespace puppetry {
namespace {

namespace fs = std::filesystem;

TEST(Pairs, WritesMatchedClipsAndAManifest) {
  models::PairOptions o;
  o.gaits = {"walk", "trot"};
  o.froudes = {0.2, 0.4};
  o.phases = {0, 0.5};
  o.seconds = 3;
  o.out_dir = (fs::temp_directory_path() / "puppetry_pairs_test").string();
  fs::remove_all(o.out_dir);
  std::vector<std::string> progress;
  const models::PairSet set = models::write_pairs(o, [&](const std::string& line) { progress.push_back(line); });
  ASSERT_EQ(set.pairs.size(), 8u);
  EXPECT_EQ(progress.size(), 8u);
  const nlohmann::json manifest = nlohmann::json::parse(motion::read_file(set.manifest_path));
  EXPECT_EQ(manifest["version"], 1);
  ASSERT_EQ(manifest["pairs"].size(), 8u);
  for (const nlohmann::json& p : manifest["pairs"]) {
    const nlohmann::json &a = p["a"], &b = p["b"];
    EXPECT_EQ(a["creature"], "human");
    EXPECT_EQ(b["creature"], "dog");
    EXPECT_EQ(a["gait_class"], p["gait_class"]);
    EXPECT_EQ(b["gait_class"], p["gait_class"]);
    if (p["gait_class"] == "trot") {
      EXPECT_EQ(a["gait"], "jog");  // a biped's trot is a jog
    }
    for (const nlohmann::json* clip : {&a, &b}) {
      EXPECT_NEAR((*clip)["froude"].get<double>(), p["froude"].get<double>(), 1e-12);
      EXPECT_EQ((*clip)["phase"], p["phase"]);
      const motion::Motion m = motion::read_bvh((fs::path(o.out_dir) / (*clip)["file"].get<std::string>()).string());
      EXPECT_EQ(m.frame_count(), 180);
    }
    // Dynamic similarity: equal dimensionless stride frequency f·sqrt(L/g).
    EXPECT_NEAR(a["stride_hz"].get<double>() * std::sqrt(a["leg_length_m"].get<double>()),
                b["stride_hz"].get<double>() * std::sqrt(b["leg_length_m"].get<double>()), 1e-9);
  }
  fs::remove_all(o.out_dir);
}

TEST(Pairs, BadOptionsAreRefusedBeforeAnythingIsWritten) {
  models::PairOptions o;
  o.out_dir = (fs::temp_directory_path() / "puppetry_pairs_refused").string();
  fs::remove_all(o.out_dir);
  o.froudes = {-1};
  EXPECT_THROW(models::write_pairs(o), motion::Error);
  o.froudes = {};
  o.creature_b = "unicorn";
  EXPECT_THROW(models::write_pairs(o), motion::Error);
  o.creature_b = "hexapod";
  o.gaits = {"sit"};  // a hexapod cannot sit
  EXPECT_THROW(models::write_pairs(o), motion::Error);
  EXPECT_FALSE(fs::exists(fs::path(o.out_dir) / "manifest.json"));
}

}  // namespace
}  // namespace puppetry
