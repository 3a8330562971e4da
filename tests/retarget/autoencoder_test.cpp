// The skeleton-aware layers, the network, its model file and its training.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "../fixtures.h"
#include "motion/edit.h"
#include "motion/error.h"
#include "motion/file_io.h"
#include "motion/fk.h"
#include "retarget/adamw.h"
#include "retarget/cpu.h"
#include "retarget/evaluate.h"
#include "retarget/features.h"
#include "retarget/training.h"

namespace puppetry {
namespace {

namespace fs = std::filesystem;

motion::Motion dog_gait(const std::string& gait, double seconds, uint64_t seed = 1) {
  models::GaitOptions o;
  o.gait = gait;
  o.seconds = seconds;
  o.seed = seed;
  o.fps = 30;
  return models::generate_gait(models::load_creature("dog"), o).motion;
}

retarget::ModelSpec tiny_spec(const motion::Motion& reference) {
  retarget::ModelSpec spec = retarget::spec_for(reference, "dog");
  spec.network.channels = {8, 8, 12, 16};
  spec.network.kernel = 5;
  spec.window_frames = 32;
  return spec;
}

std::string temp_path(const std::string& name) { return (fs::temp_directory_path() / ("puppetry_ae_" + name)).string(); }

// A gradient of every parameter, flattened in registration order.
torch::Tensor gradients(const torch::nn::Module& m) {
  std::vector<torch::Tensor> g;
  for (const auto& p : m.parameters()) g.push_back(p.grad().flatten());
  return torch::cat(g);
}

TEST(SkeletalConv, MatchesTheMaskedDenseConvolutionInOutputsAndGradients) {
  const motion::Motion walk = test::human_walk(1);
  const retarget::PoolingPlan plan = retarget::pooling_plan(retarget::parents_of(walk.skeleton),
                                                            retarget::primal_effectors(motion::detect_roles(walk)));
  const retarget::LevelGraph graph = retarget::level_graph(plan.levels[0]);
  for (int stride : {1, 2, 0, -1}) {  // 0: the upsampling form; -1: it on a clip shorter than its padding
    torch::manual_seed(3);
    const bool upsample = stride <= 0;
    retarget::SkeletalConv conv(graph.neighbours, 4, 3, upsample ? 7 : 5, upsample ? 1 : stride, upsample);
    ASSERT_GT(conv->blocks().size(), 1u) << "the test must cover several blocks";
    const int64_t nodes = graph.joints + 1;
    // 40 frames: both ways of the weight gradient (up to 32 output frames, and more) are covered.
    const torch::Tensor x = torch::randn({2, nodes * 4, stride < 0 ? 2 : 40}, torch::requires_grad());
    const torch::Tensor bias = torch::randn({2, nodes * 3});
    const torch::Tensor y = conv->forward(x, bias);
    const torch::Tensor r = torch::randn_like(y);
    (y * r).sum().backward();
    const torch::Tensor gx = x.grad().clone(), gw = gradients(*conv);
    x.grad().zero_();
    for (auto& p : conv->parameters()) p.grad().zero_();

    const torch::Tensor yd =
        (upsample ? retarget::masked_dense_upsampled_conv(x, conv->dense_weight(), conv->dense_mask(), conv->bias())
                  : retarget::masked_dense_conv(x, conv->dense_weight(), conv->dense_mask(), conv->bias(), stride)) +
        bias.unsqueeze(-1);
    (yd * r).sum().backward();
    EXPECT_EQ(y.sizes(), yd.sizes());
    EXPECT_LT((y - yd).abs().max().item<double>(), 1e-5) << "stride " << stride;
    EXPECT_LT((gx - x.grad()).abs().max().item<double>(), 1e-5) << "stride " << stride;
    EXPECT_LT((gw - gradients(*conv)).abs().max().item<double>(), 1e-4) << "stride " << stride;
    {
      // Without a graph the weights are prepacked and cached: the same outputs, also after a change.
      torch::NoGradGuard no_grad;
      EXPECT_LT((conv->forward(x, bias) - y).abs().max().item<double>(), 1e-5) << "stride " << stride;
      conv->parameters()[0].mul_(2);
      EXPECT_GT((conv->forward(x, bias) - y).abs().max().item<double>(), 1e-3) << "stride " << stride;
    }
    // The sparse one does less work than the dense one, and no less than the useful work.
    EXPECT_LT(conv->executed_macs_per_frame(), conv->dense_mask().numel() * 1);
    // Polyphase, the upsampling form runs fewer than the masked dense one's non-zero multiply-adds.
    if (upsample) EXPECT_LT(conv->executed_macs_per_frame(), conv->useful_macs_per_frame());
    else EXPECT_GE(conv->executed_macs_per_frame(), conv->useful_macs_per_frame());
  }
}

TEST(SkeletalConv, BlocksCoverEveryJointOnceAndHoldItsNeighbours) {
  const std::vector<std::vector<int>> chain = {{0, 1}, {0, 1, 2}, {1, 2, 3}, {2, 3, 4}, {3, 4, 5}, {4, 5}};
  const std::vector<retarget::ConvBlock> blocks = retarget::conv_blocks(chain, 2);
  int next = 0;
  for (const retarget::ConvBlock& b : blocks) {
    EXPECT_EQ(b.first, next);
    for (int j = b.first; j < b.first + b.count; ++j)
      for (int n : chain[j]) EXPECT_TRUE(std::binary_search(b.inputs.begin(), b.inputs.end(), n));
    next += b.count;
  }
  EXPECT_EQ(next, 6);
  EXPECT_GT(blocks.size(), 1u);  // a chain is cheaper cut than dense
}

TEST(Autoencoder, LatentIsThePrimalSkeletonAtAnEighthOfTheFrames) {
  const motion::Motion trot = dog_gait("trot", 2);
  retarget::ModelSpec spec = retarget::spec_for(trot, "dog");
  torch::manual_seed(1);
  const retarget::AeModel m = retarget::make_model(spec);
  ASSERT_EQ(m.plan.joint_counts(), (std::vector<int>{21, 12, 9, 7}));
  EXPECT_EQ(m.spec.network.channels, (std::vector<int>{8, 16, 32, 64}));
  const torch::Tensor x = torch::randn({3, (21 + 1) * 8, 64});
  const torch::Tensor z = m.net->encode(m.net->primal_of(x));
  EXPECT_EQ(z.sizes(), (std::vector<int64_t>{3, (7 + 1) * 64, 8}));
  const torch::Tensor y = m.net->decode(z, torch::zeros({3, 22 * 3}));
  EXPECT_EQ(y.sizes(), x.sizes());
  EXPECT_THROW(m.net->encode(m.net->primal_of(torch::randn({1, 22 * 8, 60}))), motion::Error);
}

TEST(Autoencoder, RefusesImpossibleConfigurations) {
  const motion::Motion trot = dog_gait("trot", 1);
  retarget::ModelSpec spec = retarget::spec_for(trot, "dog");
  spec.network.channels = {8, 16};
  EXPECT_THROW(retarget::make_model(spec), motion::Error);
  spec = retarget::spec_for(trot, "dog");
  spec.network.kernel = 4;
  EXPECT_THROW(retarget::make_model(spec), motion::Error);
  spec = retarget::spec_for(trot, "dog");
  spec.window_frames = 60;  // not a multiple of 8
  EXPECT_THROW(retarget::make_model(spec), motion::Error);
  spec = retarget::spec_for(trot, "dog");
  spec.dropped = {"NoSuchJoint"};
  EXPECT_THROW(retarget::make_model(spec), motion::Error);
}

TEST(Autoencoder, DummyJointsAreAddedToEveryInputAndTakenFromEveryOutput) {
  const motion::Motion trot = dog_gait("trot", 2);
  const motion::Motion reference = motion::add_leaf_joint(trot, "Stub", 0, motion::Vec3(0, 0, -0.05));
  retarget::ModelSpec spec = tiny_spec(reference);
  spec.dummies = {"Stub"};
  spec.primal.push_back("Stub");
  torch::manual_seed(1);
  const retarget::AeModel m = retarget::make_model(spec);
  EXPECT_EQ(m.plan.joint_counts().back(), 8);  // the dog's seven and the stub
  // A clip without the dummy is taken, and has it once prepared; a decoded one loses it again.
  const motion::Motion prepared = retarget::prepare_clip(m, trot, "trot");
  EXPECT_EQ(prepared.joint_count(), trot.joint_count() + 1);
  EXPECT_EQ(retarget::without_dummies(m, prepared).joint_count(), trot.joint_count());
  EXPECT_EQ(retarget::with_dummies(m, prepared).joint_count(), prepared.joint_count());
  // Saved and loaded, the model still knows its dummy.
  const std::string path = temp_path("dummy.pmodel");
  retarget::save_model(path, m);
  EXPECT_EQ(retarget::load_model(path).spec.dummies, spec.dummies);
  fs::remove(path);
  spec.dummies = {"LeftHand"};  // not under the root
  EXPECT_THROW(retarget::make_model(spec), motion::Error);
}

class ModelFile : public ::testing::Test {
 protected:
  void SetUp() override {
    trot_ = dog_gait("trot", 2);
    torch::manual_seed(5);
    model_ = retarget::make_model(tiny_spec(trot_));
    // Per test: ctest runs the cases side by side, and each writes and removes its own file.
    path_ = temp_path(std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + ".pmodel");
    retarget::save_model(path_, model_);
  }
  void TearDown() override { fs::remove(path_); }
  void expect_refused(const std::string& contents, const std::string& words) {
    motion::write_file_atomic(path_, contents);
    try {
      retarget::load_model(path_);
      ADD_FAILURE() << "loaded a bad file; expected an error with '" << words << "'";
    } catch (const motion::Error& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path_), std::string::npos) << e.what();
    }
  }
  motion::Motion trot_;
  retarget::AeModel model_;
  std::string path_;
};

TEST_F(ModelFile, SaveThenLoadGivesIdenticalOutputs) {
  const retarget::AeModel loaded = retarget::load_model(path_);
  const motion::Motion clip = retarget::prepare_clip(model_, trot_, "trot");
  const retarget::ClipFeatures f = retarget::clip_features(clip, model_.joints, model_.spec.heading);
  const torch::Tensor a = retarget::reconstruct_features(model_, f.features, f.offsets);
  const torch::Tensor b = retarget::reconstruct_features(loaded, f.features, f.offsets);
  EXPECT_TRUE(torch::equal(a, b));
  EXPECT_EQ(loaded.spec.species, "dog");
  EXPECT_EQ(loaded.plan.joint_counts(), model_.plan.joint_counts());
}

TEST_F(ModelFile, RefusesCorruptedTruncatedAndForeignFiles) {
  const std::string good = motion::read_file(path_);
  std::string flipped = good;
  flipped[good.size() / 2] ^= 0x40;
  expect_refused(flipped, "checksum");
  expect_refused(good.substr(0, good.size() - 100), "checksum");
  expect_refused("HIERARCHY\nROOT Hips\n", "not a Puppetry autoencoder model");
  std::string future = good;
  future[12] = static_cast<char>(retarget::kModelFileVersion + 1);  // the version field follows the 12-byte magic
  expect_refused(future, "version " + std::to_string(retarget::kModelFileVersion + 1));
}

TEST_F(ModelFile, RefusesAClipOfAnotherSpecies) {
  try {
    retarget::prepare_clip(model_, test::human_walk(1), "walk.bvh");
    FAIL() << "a human clip was taken by the dog model";
  } catch (const motion::Error& e) {
    EXPECT_NE(std::string(e.what()).find("walk.bvh"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("another skeleton"), std::string::npos) << e.what();
  }
}

TEST_F(ModelFile, PinningPutsTheRootAndEffectorsWhereTheInputHasThem) {
  const motion::Motion clip = retarget::prepare_clip(model_, trot_, "trot");
  // A decoded motion 15° off at every joint, its root moved and tilted.
  motion::Motion off = clip;
  for (int f = 0; f < clip.frame_count(); ++f) {
    for (int j = 0; j < clip.joint_count(); ++j)
      off.rotation(f, j) = motion::normalize(motion::mul(clip.rotation(f, j), motion::from_angle_axis(0.26, motion::Vec3(1, j % 3, 2).normalized())));
    off.translation(f, 0) += motion::Vec3(0.3, 0.05, -0.2);
  }
  const retarget::ReconstructOptions options;
  const motion::IkSummary summary = retarget::pin_inputs(model_, clip, off, options);
  const motion::Poses in = motion::forward_kinematics(clip), out = motion::forward_kinematics(off);
  const std::vector<int>& primal = model_.plan.levels.back().joint;
  double miss_m = 0, turn = 1;
  for (int f = 0; f < clip.frame_count(); ++f) {
    EXPECT_EQ(off.translation(f, 0), clip.translation(f, 0));
    turn = std::min(turn, std::abs(motion::dot(out.rotation(f, 0), in.rotation(f, 0))));
    for (int e : std::vector<int>(primal.begin() + 1, primal.end())) {
      miss_m = std::max(miss_m, (out.position(f, e) - in.position(f, e)).norm());
      turn = std::min(turn, std::abs(motion::dot(out.rotation(f, e), in.rotation(f, e))));
    }
  }
  std::printf("joints 15° off: pinned, effectors %.3f mm from the input's at most; %.1f iterations a frame\n", miss_m * 1e3,
              double(summary.iterations) / summary.frames);
  EXPECT_LT(miss_m, 1e-3);
  EXPECT_NEAR(summary.max_miss_m, miss_m, 1e-9);
  EXPECT_GT(turn, 1 - 1e-9) << "the root and the effectors take the input's rotations";
  // reconstruct is the network's output, then this.
  motion::Motion raw = retarget::reconstruct(model_, clip, retarget::network_alone());
  retarget::pin_inputs(model_, clip, raw, options);
  EXPECT_EQ(raw.rotations.size(), clip.rotations.size());
  const motion::Motion pinned = retarget::reconstruct(model_, clip);
  for (size_t i = 0; i < raw.rotations.size(); ++i) {
    const motion::Quat &p = raw.rotations[i], &q = pinned.rotations[i];
    ASSERT_TRUE(p.w == q.w && p.x == q.x && p.y == q.y && p.z == q.z) << i;
  }
  motion::Motion short_clip = raw;
  short_clip.resize(raw.frame_count() - 1);
  EXPECT_THROW(retarget::pin_inputs(model_, clip, short_clip), motion::Error);
}

// Built-in dog clips: several gaits, so the split by file has training, validation and test.
std::vector<retarget::TrainClip> dog_clips(const retarget::AeModel& m) {
  std::vector<retarget::TrainClip> clips;
  const char* gaits[] = {"walk", "trot", "canter", "gallop", "walk", "trot"};
  for (int i = 0; i < 6; ++i) {
    const std::string name = std::string(gaits[i]) + std::to_string(i) + ".bvh";
    clips.push_back({name, retarget::prepare_clip(m, dog_gait(gaits[i], 4, 1 + i), name)});
  }
  return clips;
}

TEST(AdamW, StepsAsTorchsAdamWDoes) {
  // The fused update against libtorch's AdamW on the same parameters and gradients, over a few steps.
  torch::manual_seed(3);
  torch::nn::Linear ours(7, 5), theirs(7, 5);
  {
    torch::NoGradGuard no_grad;
    for (size_t i = 0; i < ours->parameters().size(); ++i) theirs->parameters()[i].copy_(ours->parameters()[i]);
  }
  const torch::Tensor initial = ours->weight.detach().clone();
  const int64_t version_before = ours->weight._version();
  retarget::AdamW adam(ours->named_parameters());
  torch::optim::AdamW reference(theirs->parameters(), torch::optim::AdamWOptions(2e-2).weight_decay(0.1));
  const torch::Tensor x = torch::randn({9, 7}), target = torch::randn({9, 5});
  for (int step = 0; step < 4; ++step) {
    adam.zero_grad();
    reference.zero_grad();
    torch::mse_loss(ours->forward(x), target).backward();
    torch::mse_loss(theirs->forward(x), target).backward();
    adam.step(2e-2, 0.1);
    reference.step();
  }
  EXPECT_EQ(adam.steps(), 4);
  EXPECT_GE(ours->weight._version(), version_before + 4);  // caches keyed on the version see each step
  for (size_t i = 0; i < ours->parameters().size(); ++i)
    EXPECT_TRUE(torch::allclose(ours->parameters()[i], theirs->parameters()[i], 1e-5, 1e-6));
  EXPECT_GT((ours->weight - initial).abs().max().item<double>(), 0.05);  // four steps of about lr each
}

// Every parameter of a model, flattened into one tensor.
torch::Tensor weights(const retarget::AeModel& m) {
  std::vector<torch::Tensor> w;
  for (const auto& p : m.net->parameters()) w.push_back(p.detach().flatten());
  return torch::cat(w);
}

retarget::TrainOptions tiny_options(int epochs) {
  retarget::TrainOptions o;
  o.epochs = epochs;
  o.batch = 16;
  o.stride_frames = 8;
  o.learning_rate = 3e-3;
  o.seed = 7;
  return o;
}

TEST(Training, ATinyConfigurationLearnsTenfoldWithinMinutes) {
  retarget::set_cpu_threads(1);  // ctest runs cases side by side
  const motion::Motion reference = dog_gait("trot", 2);
  torch::manual_seed(1);
  retarget::AeModel m = retarget::make_model(tiny_spec(reference));
  const std::vector<retarget::TrainClip> clips = dog_clips(m);
  const retarget::TrainSummary s = retarget::train_autoencoder(m, clips, tiny_options(60));
  ASSERT_EQ(s.curve.size(), 60u);
  const double first = s.curve.front().train_loss, last = s.curve.back().train_loss;
  const retarget::ReconstructionError &network = s.test.network, &pinned = s.test.pinned, &mean_pose = s.test.mean_pose;
  std::printf("tiny dog autoencoder: training loss %.4g → %.4g, validation %.4g, test MPJPE %.2f cm (%.2f %%), "
              "effectors %.2f cm; pinned to the input: %.2f cm (%.2f %%), effectors %.3f cm; the mean pose pinned: %.2f cm\n",
              first, last, s.curve.back().validation_loss, network.mpjpe_m * 100, network.percent(network.mpjpe_m),
              network.effector_m * 100, pinned.mpjpe_m * 100, pinned.percent(pinned.mpjpe_m), pinned.effector_m * 100,
              mean_pose.mpjpe_m * 100);
  EXPECT_GT(first, 10 * last);
  EXPECT_EQ(m.record.train_files.size() + m.record.validation_files.size() + m.record.test_files.size(), clips.size());
  EXPECT_EQ(s.test_files.size(), m.record.test_files.size());
  EXPECT_GT(network.frames, 0);
  EXPECT_EQ(pinned.frames, network.frames);
  // Pinned, the effectors are where the input has them, and the joints the network infers are
  // nearer than both its raw output and the IK from the training data's mean pose put them.
  EXPECT_LT(pinned.effector_m, 1e-3);
  EXPECT_LT(pinned.inferred_m, network.inferred_m);
  EXPECT_LT(pinned.inferred_m, mean_pose.inferred_m);

  // The epoch kept is the one of least validation MPJPE, and the model holds its weights: its
  // validation clips reconstruct to that error again.
  const auto chosen = std::min_element(s.curve.begin(), s.curve.end(), [](const auto& a, const auto& b) {
    return a.validation_mpjpe_percent < b.validation_mpjpe_percent;
  });
  EXPECT_EQ(s.best_epoch, chosen->epoch);
  EXPECT_GT(s.curve.front().validation_mpjpe_percent, 1.5 * chosen->validation_mpjpe_percent);
  EXPECT_DOUBLE_EQ(m.record.best_validation_mpjpe_percent, chosen->validation_mpjpe_percent);
  std::vector<retarget::ReconstructionError> validation;
  for (const retarget::TrainClip& c : clips)
    if (std::count(m.record.validation_files.begin(), m.record.validation_files.end(), c.name))
      validation.push_back(retarget::reconstruction_error(m, c.motion, retarget::reconstruct(m, c.motion, retarget::network_alone())));
  const retarget::ReconstructionError again = retarget::mean_error(validation);
  EXPECT_NEAR(again.percent(again.mpjpe_m), chosen->validation_mpjpe_percent, 1e-9);
}

TEST(Training, TheSameSeedGivesIdenticalWeightsAndAResumeCarriesOnExactly) {
  retarget::set_cpu_threads(1);  // ctest runs cases side by side
  const motion::Motion reference = dog_gait("trot", 2);
  auto fresh = [&] {
    torch::manual_seed(1);
    return retarget::make_model(tiny_spec(reference));
  };
  // With input noise and pose jitter, whose draws must follow the seed and the step too.
  auto noisy = [](int epochs) {
    retarget::TrainOptions o = tiny_options(epochs);
    o.input_noise = 0.1;
    o.pose_jitter_deg = 5;
    return o;
  };
  retarget::AeModel a = fresh(), b = fresh(), clean = fresh();
  const std::vector<retarget::TrainClip> clips = dog_clips(a);
  retarget::train_autoencoder(a, clips, noisy(3));
  retarget::train_autoencoder(b, clips, noisy(3));
  retarget::train_autoencoder(clean, clips, tiny_options(3));
  EXPECT_TRUE(torch::equal(weights(a), weights(b)));
  EXPECT_FALSE(torch::equal(weights(a), weights(clean)));

  // Stop in the middle of epoch 2, then resume from the checkpoint.
  retarget::AeModel c = fresh();
  retarget::TrainOptions o = noisy(3);
  o.checkpoint_path = temp_path("resume.ckpt");
  std::atomic<bool> stop{false};
  o.stop = &stop;
  const retarget::TrainSummary first = retarget::train_autoencoder(c, clips, o, false, [&](const retarget::TrainProgress& p) {
    if (p.epoch == 1 && p.batch == 2) stop = true;
  });
  EXPECT_TRUE(first.interrupted);
  ASSERT_TRUE(fs::exists(o.checkpoint_path));
  stop = false;
  retarget::AeModel d = fresh();
  const retarget::TrainSummary second = retarget::train_autoencoder(d, clips, o, true);
  EXPECT_TRUE(second.resumed);
  EXPECT_FALSE(second.interrupted);
  EXPECT_EQ(second.curve.size(), 3u);
  EXPECT_TRUE(torch::equal(weights(a), weights(d)));
  fs::remove(o.checkpoint_path);
}

TEST(Training, RefusesTooFewFilesAndImpossibleOptions) {
  const motion::Motion reference = dog_gait("trot", 2);
  torch::manual_seed(1);
  retarget::AeModel m = retarget::make_model(tiny_spec(reference));
  std::vector<retarget::TrainClip> clips = dog_clips(m);
  const std::vector<retarget::TrainClip> two(clips.begin(), clips.begin() + 2);
  EXPECT_THROW(retarget::train_autoencoder(m, two, tiny_options(1)), motion::Error);
  retarget::TrainOptions o = tiny_options(0);
  EXPECT_THROW(retarget::train_autoencoder(m, clips, o), motion::Error);  // neither epochs nor minutes
  o = tiny_options(1);
  o.learning_rate = -1;
  EXPECT_THROW(retarget::train_autoencoder(m, clips, o), motion::Error);
}

TEST(Training, NamedFilesAreHeldOutAndSpeedsAndShortClipsAddWindows) {
  retarget::set_cpu_threads(1);
  const motion::Motion reference = dog_gait("trot", 2);
  torch::manual_seed(1);
  retarget::AeModel m = retarget::make_model(tiny_spec(reference));
  std::vector<retarget::TrainClip> clips = dog_clips(m);
  retarget::TrainOptions o = tiny_options(1);
  o.test_files = {"gallop3.bvh"};
  o.validation_files = {"walk0.bvh", "trot5.bvh"};
  const retarget::TrainSummary plain = retarget::train_autoencoder(m, clips, o);
  EXPECT_EQ(m.record.test_files, (std::vector<std::string>{"gallop3.bvh"}));
  EXPECT_EQ(m.record.validation_files, (std::vector<std::string>{"walk0.bvh", "trot5.bvh"}));
  EXPECT_EQ(m.record.train_files, (std::vector<std::string>{"trot1.bvh", "canter2.bvh", "walk4.bvh"}));

  // Played at 0.5× a clip has twice the frames, at 2× half: more windows than the clips alone.
  o.speeds = {0.5, 1, 2};
  torch::manual_seed(1);
  retarget::AeModel warped = retarget::make_model(tiny_spec(reference));
  const retarget::TrainSummary s = retarget::train_autoencoder(warped, clips, o);
  EXPECT_GT(s.train_windows, 3 * plain.train_windows / 2);

  // A clip shorter than the window still gives one window.
  std::vector<retarget::TrainClip> shorter = clips;
  for (int i : {1, 2, 4}) shorter[i].motion = motion::crop(shorter[i].motion, 0, m.spec.window_frames / 2);
  o.speeds = {1};
  torch::manual_seed(1);
  retarget::AeModel cut = retarget::make_model(tiny_spec(reference));
  EXPECT_EQ(retarget::train_autoencoder(cut, shorter, o).train_windows, 3);

  o.test_files = {"no-such-clip.bvh"};
  EXPECT_THROW(retarget::train_autoencoder(m, clips, o), motion::Error);
  o.test_files = {"walk0.bvh"};  // named twice
  EXPECT_THROW(retarget::train_autoencoder(m, clips, o), motion::Error);
  o.test_files = {};
  o.speeds = {0};
  EXPECT_THROW(retarget::train_autoencoder(m, clips, o), motion::Error);
  o.speeds = {1};
  o.input_noise = -0.1;
  EXPECT_THROW(retarget::train_autoencoder(m, clips, o), motion::Error);
  o.input_noise = 0;
  o.pose_jitter_deg = 90;
  EXPECT_THROW(retarget::train_autoencoder(m, clips, o), motion::Error);
}

TEST(Training, PoseJitterRebuildsEachWindowsFeaturesExactly) {
  // Jittered windows are cut from the motions and their features made anew (a frame past the
  // window for its last step): turned by next to nothing, they must train as the stored ones do.
  retarget::set_cpu_threads(1);
  const motion::Motion reference = dog_gait("trot", 2);
  auto trained = [&](double jitter_deg) {
    torch::manual_seed(1);
    retarget::AeModel m = retarget::make_model(tiny_spec(reference));
    retarget::TrainOptions o = tiny_options(2);
    o.pose_jitter_deg = jitter_deg;
    retarget::train_autoencoder(m, dog_clips(m), o);
    return weights(m);
  };
  const torch::Tensor plain = trained(0), barely = trained(1e-9), jittered = trained(5);
  // Float rounding of the rebuilt features, through AdamW's normalised steps, moves weights by
  // about 2e-5; 5° of jitter, by a hundred times more.
  const double rounding = (plain - barely).abs().max().item<double>(), real = (plain - jittered).abs().max().item<double>();
  std::printf("weights moved by %.3g (1e-9 degrees of jitter) and %.3g (5 degrees)\n", rounding, real);
  EXPECT_LT(rounding, 1e-4);
  EXPECT_GT(real, 100 * rounding);
}

}  // namespace
}  // namespace puppetry
