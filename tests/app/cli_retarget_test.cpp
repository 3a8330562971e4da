// End to end: `puppetry retarget` on real and built-in clips, its refusals, and eval-retarget's files.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../test_data.h"
#include "cli.h"
#include "motion/bvh.h"
#include "motion/file_io.h"
#include "motion/fk.h"

namespace fs = std::filesystem;
using puppetry::test::Result;
using puppetry::test::run;
using puppetry::test::tmp;
using puppetry::test::shared_file;

namespace {

nlohmann::json read_json(const std::string& path) { return nlohmann::json::parse(puppetry::motion::read_file(path)); }

double metric(const nlohmann::json& report, const char* id) { return report["metrics"][id]["value"].get<double>(); }

}  // namespace

// The bar for human walks → dog: no fail, feet planted, contacts in step, stride timing by Froude.
TEST(CliRetarget, CmuWalksDriveTheDogWithBothMethods) {
  REQUIRE_SHARED_DATA();
  for (const char* clip : {"02_01", "07_04"}) {
    for (const char* method : {"kinematic", "gait"}) {
      const std::string out = tmp(std::string("walk_") + clip + method + ".bvh"), dir = tmp(std::string("walk_") + clip + method);
      const Result r = run("retarget " + shared_file(std::string("cmu-cgspeed-mb/") + clip + ".bvh") + " --to dog --method " +
                           method + " -o " + out + " --validate " + dir + " --no-sim");
      ASSERT_EQ(r.status, 0) << r.err;
      const nlohmann::json report = read_json(dir + "/report.json");
      const std::string what = std::string(clip) + " " + method;
      EXPECT_NE(report["verdict"], "fail") << what;
      EXPECT_EQ(report["metrics"]["foot_slip"]["verdict"], "pass") << what;
      EXPECT_GE(metric(report, "contact_correlation"), 0.8) << what;
      EXPECT_LT(std::abs(std::log(metric(report, "stride_frequency_ratio"))), std::log(1.25)) << what;
    }
  }
}

TEST(CliRetarget, DogToHumanAndHumanToHexapodAndFox) {
  REQUIRE_SHARED_DATA();
  const Result d = run("retarget " + shared_file("mann-dog/bvh/D1_047z_KAN01_004.bvh") + " --to human -o " + tmp("d2h.bvh"));
  ASSERT_EQ(d.status, 0) << d.err;
  EXPECT_NE(d.out.find("LeftToeBase (foot) <- LeftFoot"), std::string::npos) << d.out;  // a human's feet meet the hind paws
  const Result h = run("retarget " + shared_file("cmu-cgspeed-mb/07_04.bvh") + " --to hexapod -o " + tmp("h2x.bvh") + " --summary " + tmp("h2x.json"));
  ASSERT_EQ(h.status, 0) << h.err;
  const nlohmann::json s = read_json(tmp("h2x.json"));
  int stepped = 0;
  for (const auto& f : s["feet"]) {
    stepped += f["delay_cycles"].get<double>() > 0;
    EXPECT_GE(f["stances"].get<int>(), 1) << f;  // every leg is put down, none left hanging
  }
  EXPECT_GE(stepped, 3);  // the fore and middle legs take the hind legs' steps later in the tripod
  const Result fox = run("retarget " + shared_file("cmu-cgspeed-mb/07_04.bvh") + " --to " +
                         shared_file("mesh2motion-cc0/bvh/fox_Walk.bvh") + " -o " + tmp("h2fox.bvh"));
  EXPECT_EQ(fox.status, 0) << fox.err;
}

TEST(CliRetarget, BadInputExitsTwoNamingTheCulpritAndWritesNothing) {
  const std::string out = tmp("never.bvh");
  fs::remove(out);
  // A map naming a missing joint.
  const std::string map = tmp("bad_map.toml");
  std::ofstream(map) << "[pairs]\nLeftFoot = \"NoSuchPaw\"\n";
  Result r = run("retarget builtin:human-walk --to dog --map " + map + " -o " + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("NoSuchPaw"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("bad_map.toml"), std::string::npos) << r.err;
  // A map needing a leg the target lacks: a human has no fourth foot to pair.
  std::ofstream(map) << "[pairs]\nLeftHand = \"LeftToeBase\"\nRightHand = \"LeftToeBase\"\n";
  r = run("retarget builtin:dog-walk --to human --map " + map + " -o " + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("paired twice"), std::string::npos) << r.err;
  // A source too short for a stride.
  r = run("convert builtin:human-walk --crop 0:10 -o " + tmp("short.bvh"));
  ASSERT_EQ(r.status, 0) << r.err;
  r = run("retarget " + tmp("short.bvh") + " --to dog -o " + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("too short for a stride"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("short.bvh"), std::string::npos) << r.err;
  // A source with no feet: a single chain (a snake's spine) has nothing to stand on.
  std::ofstream(tmp("chain.bvh")) << "HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
                                    " JOINT b\n {\n  OFFSET 0 0 10\n  CHANNELS 3 Zrotation Xrotation Yrotation\n  End Site\n  {\n   OFFSET 0 0 10\n  }\n }\n}\n"
                                    "MOTION\nFrames: 40\nFrame Time: 0.033333\n" + [] {
    std::string rows;
    for (int i = 0; i < 40; ++i) rows += std::to_string(i) + " 5 0 0 0 0 0 0 0\n";
    return rows;
  }();
  r = run("retarget " + tmp("chain.bvh") + " --to dog -o " + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no feet"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("chain.bvh"), std::string::npos) << r.err;
  // Impossible options; the gait method on a target without a body plan.
  EXPECT_EQ(run("retarget builtin:human-walk --to dog --method teleport -o " + out).status, 2);
  EXPECT_EQ(run("retarget builtin:human-walk --to dog --stride-warp 0 -o " + out).status, 2);
  EXPECT_FALSE(fs::exists(out));
}

// Same inputs, same bytes: every method without a network, whatever the thread count.
TEST(CliRetarget, IsDeterministic) {
  for (const char* method : {"kinematic", "gait", "examples"}) {
    const std::string a = tmp(std::string("det_a_") + method + ".bvh"), b = tmp(std::string("det_b_") + method + ".bvh");
    ASSERT_EQ(run(std::string("retarget builtin:human-jog --to dog --method ") + method + " -o " + a).status, 0);
    ASSERT_EQ(run(std::string("retarget builtin:human-jog --to dog --method ") + method + " --threads 2 -o " + b).status, 0);
    EXPECT_EQ(puppetry::motion::read_file(a), puppetry::motion::read_file(b)) << method;
  }
}

// The examples method re-makes the kinematic result from the dog's own clips (its built-in gaits
// unless given): a jog stays in step with its source, its paws planted; a rig of another topology
// is refused by name, and examples meant for another species are left to it.
TEST(CliRetarget, ExamplesMethodFollowsTheSourceOnTheTargetsOwnSteps) {
  const std::string out = tmp("examples_jog.bvh"), dir = tmp("examples_jog"), summary = tmp("examples_jog.json");
  Result r = run("retarget builtin:human-jog --to dog --method examples -o " + out + " --summary " + summary + " --validate " + dir + " --no-sim");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(read_json(summary)["method"], "examples");
  const nlohmann::json report = read_json(dir + "/report.json");
  EXPECT_NE(report["verdict"], "fail");
  EXPECT_GE(metric(report, "contact_correlation"), 0.8);
  EXPECT_LT(metric(report, "foot_slip"), 0.15);
  EXPECT_LT(std::abs(std::log(metric(report, "stride_frequency_ratio"))), std::log(1.25));
  EXPECT_NEAR(metric(report, "speed_ratio"), 1.0, 0.05);  // the root travels the source's scaled path
  ASSERT_EQ(run("convert builtin:human-walk -o " + tmp("examples_human.bvh")).status, 0);
  const std::string never = tmp("examples_never.bvh");
  fs::remove(never);
  r = run("retarget builtin:human-jog --to dog --method examples --examples " + tmp("examples_human.bvh") + " -o " + never);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--examples " + tmp("examples_human.bvh")), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("topology"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(never));
  r = run("retarget builtin:human-jog --to dog --method examples --examples human=" + tmp("examples_human.bvh") + " -o " + never);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(puppetry::motion::read_file(never), puppetry::motion::read_file(out));
}

// Procedural pairs carry their truth: the kinematic method lands near the dog the generator made.
TEST(CliRetarget, KinematicNearsTheProceduralTruth) {
  const std::string dir = tmp("truth_pairs");
  Result r = run("pairs --a human --b dog --gaits walk --froude 0.25 --seconds 5 --seed 77 -o " + dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json manifest = read_json(dir + "/manifest.json");
  const std::string human = dir + "/" + manifest["pairs"][0]["a"]["file"].get<std::string>();
  r = run("retarget " + human + " --to dog -o " + tmp("truth_out.bvh") + " --validate " + tmp("truth_val") + " --no-sim");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json report = read_json(tmp("truth_val") + "/report.json");
  EXPECT_EQ(report["metrics"]["foot_slip"]["verdict"], "pass");
  EXPECT_GE(metric(report, "contact_correlation"), 0.8);
  // The pair's own dog is the truth: root-relative joint error over the frames both have, in % of
  // the dog's rest height (eval-retarget's MPJPE). 3.3 % here until the generator's dog stopped
  // dipping at every footfall: held smoothly under its legs' reach it walks about 3 cm lower at
  // this speed than the kinematic method puts it, 6.5 %.
  namespace motion = puppetry::motion;
  const motion::Motion out = motion::read_bvh(tmp("truth_out.bvh"));
  const motion::Motion truth = motion::read_bvh(dir + "/" + manifest["pairs"][0]["b"]["file"].get<std::string>());
  ASSERT_EQ(out.joint_count(), truth.joint_count());
  ASSERT_NEAR(out.fps(), truth.fps(), 1e-6);
  const motion::Poses a = motion::forward_kinematics(out, motion::Space::RootRelative);
  const motion::Poses b = motion::forward_kinematics(truth, motion::Space::RootRelative);
  const int frames = std::min(out.frame_count(), truth.frame_count());
  ASSERT_GT(frames, 100);
  double sum = 0, top = 0;
  for (int f = 0; f < frames; ++f)
    for (int j = 0; j < out.joint_count(); ++j) sum += (a.position(f, j) - b.position(f, j)).norm();
  for (const motion::Vec3& p : truth.skeleton.rest_positions()) top = std::max(top, p.y());
  const double mpjpe_percent = 100 * sum / (frames * out.joint_count()) / top;
  EXPECT_LT(mpjpe_percent, 7.0);
  EXPECT_GT(mpjpe_percent, 0.5) << "the truth was copied, not retargeted";
  std::printf("kinematic against the procedural truth: MPJPE %.2f %% of height\n", mpjpe_percent);
}
