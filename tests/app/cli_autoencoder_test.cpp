// End to end: train-ae, reconstruct and eval-ae, their files, their errors and a Ctrl-C.
#include <gtest/gtest.h>

#include <algorithm>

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
  r = run("train-ae --data " + dir_ + " --out " + tmp("ae_none.pmodel") + " --epochs 1 --reference trott.bvh" + tiny());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--reference trott.bvh: not one of the training files"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp("ae_none.pmodel")));
  fs::remove(model);
}

TEST_F(CliAutoencoder, CtrlCSavesAndResumeFinishes) {
  const std::string model = tmp("ae_int.pmodel");
  const std::string args = "train-ae --data " + dir_ + " --out " + model + " --epochs 100" + tiny();
  // `run` puts the binary first: let it print its version, then run the real one in the background
  // and interrupt it half a second into training (its first line is printed as training starts),
  // not at a fixed time from launch, which a fast machine outruns.
  const std::string log = tmp("ae_int_" + std::to_string(::getpid()) + ".log");
  auto r = run("--version >/dev/null; { " + std::string(PUPPETRY_BIN) + " " + args + " 2>" + log + " & pid=$!; " +
               "until grep -q '^train-ae:' " + log + " || ! kill -0 $pid 2>/dev/null; do sleep 0.05; done; sleep 0.5; " +
               "kill -INT $pid; wait $pid; s=$?; cat " + log + " >&2; rm -f " + log + "; (exit $s); }");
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

// The neural retargeting path end to end: two small autoencoders, a transfer between them, a
// human clip through it onto the dog, and what it refuses.
TEST(CliTransfer, TrainsATransferAndRetargetsAHumanOntoTheDogThroughIt) {
  const std::string root = tmp("lst_" + std::to_string(::getpid())), models = root + "/models";
  fs::create_directories(models);
  for (const std::string creature : {"human", "dog"}) {
    const std::string data = root + "/" + creature;
    fs::create_directories(data);
    const std::vector<std::string> gaits = creature == "human" ? std::vector<std::string>{"walk", "jog", "run", "idle"}
                                                               : std::vector<std::string>{"walk", "trot", "gallop", "idle"};
    for (const std::string& gait : gaits) {
      const auto r = run("gait --creature " + creature + " --gait " + gait + " --seconds 4 --fps 30 -o " + data + "/" + gait + ".bvh");
      ASSERT_EQ(r.status, 0) << r.err;
    }
    const auto r = run("train-ae --data " + data + " --out " + models + "/" + creature + ".pmodel --species " + creature +
                       " --epochs 4 --window 32 --channels 8,8,12,16 --kernel 5 --batch 16 --stride 8 --threads 1");
    ASSERT_EQ(r.status, 0) << r.err;
  }
  auto r = run("retarget builtin:human-walk --to dog --method lst --models " + models + " -o " + root + "/none.bvh");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("train it with puppetry train-transfer"), std::string::npos) << r.err;
  r = run("train-transfer --models " + models + " --from human --to dog --method lst --epochs 2 --threads 1");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("chose epoch"), std::string::npos) << r.out;
  ASSERT_TRUE(fs::exists(models + "/lst/human-dog.map"));
  EXPECT_FALSE(fs::exists(models + "/lst/human-dog.map.ckpt"));

  // `puppetry retarget` hands a neural method over to puppetry-ae and writes a dog clip.
  const std::string out = root + "/dog.bvh";
  r = run("retarget builtin:human-walk --to dog --method lst --models " + models + " -o " + out + " --summary " + root +
          "/s.json --validate " + root + "/report --no-sim");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("-> dog (lst)"), std::string::npos) << r.out;
  // … and validates it through `puppetry validate` (puppetry-ae has no simulator), reading the
  // output as it is: its floor is its zero.
  EXPECT_NE(r.out.find("validation: "), std::string::npos) << r.out;
  const auto report = nlohmann::json::parse(puppetry::motion::read_file(root + "/report/report.json"));
  EXPECT_EQ(report["floor"]["mode"], "file");
  EXPECT_EQ(report["creature"], "dog");
  EXPECT_TRUE(report["metrics"].contains("speed_ratio"));  // compared with its source
  const puppetry::motion::Motion dog = puppetry::motion::read_bvh(out);
  EXPECT_EQ(dog.joint_count(), 21);
  const auto summary = nlohmann::json::parse(puppetry::motion::read_file(root + "/s.json"));
  EXPECT_EQ(summary["method"], "lst");
  EXPECT_NEAR(summary["seconds"].get<double>(), dog.duration_s(), 0.05);

  // Streaming: frames in on stdin, the dog's out as they settle, a fixed latency behind.
  r = run("gait --creature human --gait walk --seconds 4 --fps 60 -o " + root + "/walk.bvh");
  ASSERT_EQ(r.status, 0) << r.err;
  r = run("retarget - --stream --to dog --method lst --models " + models + " -o " + root + "/stream.bvh < " + root + "/walk.bvh");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("at most 15 frames (0.50 s) behind"), std::string::npos) << r.err;
  const std::string streamed = puppetry::motion::read_file(root + "/stream.bvh");
  const size_t motion_at = streamed.find("Frame Time:");
  ASSERT_NE(motion_at, std::string::npos);
  const size_t body = streamed.find('\n', motion_at) + 1;
  const long lines = std::count(streamed.begin() + static_cast<long>(body), streamed.end(), '\n');
  // 4 s of human at the dog's pace (× √(L_dog / L_human) ≈ 0.69) at 30 fps, every frame out at the end.
  EXPECT_NEAR(lines, 4 * 0.69 * 30, 3);
  // A file gets its frame count once the stream ends, and reads back as a whole clip.
  const puppetry::motion::Motion live = puppetry::motion::parse_bvh(streamed, "stream");
  EXPECT_EQ(live.frame_count(), lines);
  EXPECT_EQ(live.joint_count(), 21);
  EXPECT_NEAR(live.fps(), 30, 1e-6);
  // A broken frame line is refused by its line number.
  std::string broken = puppetry::motion::read_file(root + "/walk.bvh");
  broken.insert(broken.find('\n', broken.find("Frame Time:") + 200 * 0) + 1, "0 0 oops\n");
  puppetry::motion::write_file_atomic(root + "/broken.bvh", broken);
  r = run("retarget - --stream --to dog --method lst --models " + models + " -o " + root + "/broken_out.bvh < " + root + "/broken.bvh");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("not a frame of the header's skeleton"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(root + "/broken_out.bvh")) << "a refused stream leaves no file";
  EXPECT_FALSE(fs::exists(root + "/broken_out.bvh.partial"));

  // Refusals: no transfer for the other direction, a corrupted model, an unknown method, a target
  // the networks were not trained for.
  r = run("retarget builtin:dog-trot --to human --method lst --models " + models + " -o " + root + "/none.bvh");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no lst model from dog to human"), std::string::npos) << r.err;
  std::string bytes = puppetry::motion::read_file(models + "/lst/human-dog.map");
  bytes[bytes.size() - 40] ^= 0x11;
  puppetry::motion::write_file_atomic(models + "/lst/human-dog.map", bytes);
  r = run("retarget builtin:human-walk --to dog --method lst --models " + models + " -o " + root + "/none.bvh");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("checksum"), std::string::npos) << r.err;
  r = run("retarget builtin:human-walk --to dog --method lstm --models " + models + " -o " + root + "/none.bvh");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("is not a method"), std::string::npos) << r.err;
  // Real clips: of the source species, at least a window long at the models' pace.
  r = run("gait --creature dog --gait trot --seconds 4 --fps 30 -o " + root + "/trot.bvh");
  ASSERT_EQ(r.status, 0) << r.err;
  r = run("train-transfer --models " + models + " --from human --to dog --method lst --epochs 1 --real " + root + "/trot.bvh");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("trot.bvh: a dog, not a human"), std::string::npos) << r.err;
  r = run("gait --creature human --gait walk --seconds 1 --fps 30 -o " + root + "/short.bvh");
  ASSERT_EQ(r.status, 0) << r.err;
  r = run("train-transfer --models " + models + " --from human --to dog --method lst --epochs 1 --real " + root + "/short.bvh");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("frames at the models' pace, under one 32-frame window"), std::string::npos) << r.err;
  r = run("train-transfer --models " + models + " --from human --to dog --method lst --epochs 1 --threads 1 --real " + root + "/walk.bvh");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find(", 1 real clips,"), std::string::npos) << r.err;
  // The cycle runs on real clips, back through the map the other way.
  r = run("train-transfer --models " + models + " --from human --to dog --method lst --epochs 1 --cycle-weight 1");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("give them with --real"), std::string::npos) << r.err;
  r = run("train-transfer --models " + models + " --from human --to dog --method lst --epochs 1 --cycle-weight 1 --real " + root + "/walk.bvh");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no map back"), std::string::npos) << r.err;
  r = run("train-transfer --models " + models + " --from human --to dog --method lstx --epochs 1");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("not a neural method"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(root + "/none.bvh"));
  fs::remove_all(root);
}

}  // namespace
