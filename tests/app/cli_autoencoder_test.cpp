// End to end: train-ae, reconstruct and eval-ae, their files, their errors and a Ctrl-C.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli.h"
#include "motion/bvh.h"
#include "motion/file_io.h"

namespace {

using puppetry::test::run;
using puppetry::test::tmp;
namespace fs = std::filesystem;

// Four built-in dog gaits written as BVH files, and a tiny network to train on them quickly.
class CliAutoencoder : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = tmp("ae_data_" + std::to_string(::getpid()));  // ctest runs each case in its own process, in parallel
    fs::create_directories(dir_);
    for (const char* gait : {"walk", "trot", "canter", "gallop"}) {
      const auto r = run(std::string("convert builtin:dog-") + gait + " -o " + dir_ + "/" + gait + ".bvh");
      ASSERT_EQ(r.status, 0) << r.err;
    }
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static std::string tiny() { return " --window 32 --channels 8,8,12,16 --kernel 5 --batch 16 --stride 8 --lr 3e-3 --threads 1 "; }
  static std::string dir_;
};
std::string CliAutoencoder::dir_;

TEST_F(CliAutoencoder, TrainsReconstructsAndEvaluates) {
  const std::string model = tmp("ae.pmodel"), json = tmp("ae_train.json"), out = tmp("ae_trot.bvh"), eval = tmp("ae_eval.json");
  auto r = run("train-ae --data " + dir_ + " --out " + model + " --epochs 30 --species dog --json " + json + tiny());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("train-ae: dog, 21 joints modelled (21→12→9→7)"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("test (all files): MPJPE"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(model + ".curve.svg"));
  EXPECT_FALSE(fs::exists(model + ".ckpt"));
  const std::string summary = puppetry::motion::read_file(json);
  EXPECT_NE(summary.find("\"mpjpe_percent_height\""), std::string::npos);
  EXPECT_NE(summary.find("\"validation\""), std::string::npos);

  r = run("reconstruct --model " + model + " " + dir_ + "/trot.bvh -o " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("MPJPE"), std::string::npos);
  const puppetry::motion::Motion decoded = puppetry::motion::read_bvh(out);
  EXPECT_EQ(decoded.joint_count(), 21);
  EXPECT_NEAR(decoded.fps(), 30, 1e-6);
  EXPECT_NE(r.out.find("network alone: MPJPE"), std::string::npos) << r.out;
  const std::string raw = tmp("ae_trot_raw.bvh");
  r = run("reconstruct --no-ik --model " + model + " " + dir_ + "/trot.bvh -o " + raw);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(puppetry::motion::read_file(raw), puppetry::motion::read_file(out)) << "--no-ik writes the network's output as it is";

  r = run("eval-ae --model " + model + " " + dir_ + " --joints --json " + eval);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("all files: MPJPE"), std::string::npos);
  EXPECT_NE(r.out.find("[test]"), std::string::npos) << "eval-ae says which files the model was tested on";
  const nlohmann::json errors = nlohmann::json::parse(puppetry::motion::read_file(eval));
  EXPECT_EQ(errors.at("files").size(), 4u);
  EXPECT_TRUE(errors.at("files").at(0).contains("split"));
  // Each joint's error, by name, and their mean is the MPJPE (to the 0.01 cm they are rounded to).
  const nlohmann::json& joints = errors.at("all").at("joints_cm");
  ASSERT_EQ(joints.size(), 21u);
  double sum = 0;
  for (const auto& [name, cm] : joints.items()) {
    sum += cm.get<double>();
    EXPECT_NE(r.out.find("  " + name + " "), std::string::npos) << "--joints prints " << name;
  }
  EXPECT_NEAR(sum / 21, errors.at("all").at("mpjpe_cm").get<double>(), 0.01);
  // Pinned to the input (the figures above), the network alone, and the IK from the mean pose.
  const nlohmann::json& network = errors.at("all").at("network");
  EXPECT_EQ(network.at("joints_cm").size(), 21u);
  EXPECT_LT(errors.at("all").at("effector_cm").get<double>(), 0.1 * network.at("effector_cm").get<double>());
  EXPECT_TRUE(errors.at("all").at("mean_pose_pinned").contains("inferred_cm"));
  EXPECT_NE(r.out.find("mean training pose pinned (no network)"), std::string::npos) << r.out;
  for (const std::string& f : {model, model + ".curve.svg", json, out, raw, eval}) fs::remove(f);
}

TEST_F(CliAutoencoder, RefusesForeignClipsBadModelsAndImpossibleOptions) {
  const std::string model = tmp("ae_bad.pmodel");
  auto r = run("train-ae --data " + dir_ + " --out " + model + " --epochs 1" + tiny());
  ASSERT_EQ(r.status, 0) << r.err;
  r = run("reconstruct --model " + model + " builtin:walk -o " + tmp("ae_walk.bvh"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("another skeleton"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp("ae_walk.bvh")));
  r = run("eval-ae --model " + dir_ + "/trot.bvh " + dir_);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("not a Puppetry autoencoder model"), std::string::npos) << r.err;
  r = run("train-ae --data " + dir_ + " --out " + tmp("ae_none.pmodel") + " --epochs 1 --resume" + tiny());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no checkpoint"), std::string::npos) << r.err;
  r = run("train-ae --data " + dir_ + " --out " + tmp("ae_none.pmodel") + " --epochs 1 --channels 8,16" + tiny());
  EXPECT_EQ(r.status, 2);
  r = run("train-ae --data " + dir_ + "/trot.bvh " + dir_ + "/walk.bvh --out " + tmp("ae_none.pmodel") + " --epochs 1" + tiny());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("at least 3 files"), std::string::npos) << r.err;
  fs::remove(model);
}

TEST_F(CliAutoencoder, CtrlCSavesAndResumeFinishes) {
  const std::string model = tmp("ae_int.pmodel");
  const std::string args = "train-ae --data " + dir_ + " --out " + model + " --epochs 50" + tiny();
  // `run` puts the binary first: let it print its version, then run the real one under timeout.
  auto r = run("--version >/dev/null; timeout --preserve-status -s INT 3 " + std::string(PUPPETRY_BIN) + " " + args);
  EXPECT_EQ(r.status, 130) << r.err;
  EXPECT_NE(r.err.find("interrupted"), std::string::npos) << r.err;
  ASSERT_TRUE(fs::exists(model + ".ckpt"));
  EXPECT_FALSE(fs::exists(model));
  r = run(args + " --resume");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(model));
  EXPECT_FALSE(fs::exists(model + ".ckpt"));
  fs::remove(model);
  fs::remove(model + ".curve.svg");
}

}  // namespace
