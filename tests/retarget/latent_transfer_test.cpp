// Latent Space Transfer: its training pairs, its conditioning, its model file, its training and the
// neural retargeting it drives, with small autoencoders trained here on built-in gaits.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>

#include "metrics/gait_timing.h"
#include "motion/bvh.h"
#include "motion/contacts.h"
#include "motion/edit.h"
#include "motion/error.h"
#include "motion/file_io.h"
#include "motion/normalise.h"
#include "retarget/cpu.h"
#include "retarget/evaluate.h"
#include "retarget/features.h"
#include "retarget/neural_retarget.h"
#include "retarget/training.h"
#include "../test_data.h"
#include "transfer/body.h"
#include "transfer/source.h"
#include "transfer/yardstick.h"

namespace puppetry {
namespace {

namespace fs = std::filesystem;

std::string temp_dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("puppetry_lt_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

// The mean stride frequency of a clip's first foot, from its touchdowns.
double stride_hz(const motion::Motion& m) {
  const motion::ContactLabels l = motion::label_contacts(m, motion::detect_roles(m));
  std::vector<int> touchdowns;
  for (int f = 1; f < l.frames; ++f)
    if (l.in_contact(0, f) && !l.in_contact(0, f - 1)) touchdowns.push_back(f);
  if (touchdowns.size() < 2) return 0;
  return (touchdowns.size() - 1) / ((touchdowns.back() - touchdowns.front()) * m.frame_time_s);
}

retarget::ProceduralPairOptions few_pairs() {
  retarget::ProceduralPairOptions o;
  o.seeds = {1};
  o.yaw_rates_deg_s = {0};
  o.seconds = 4;
  return o;
}

TEST(TransferPairs, InStepThePairsShareTheirFramesAndStrideRateOtherwiseNot) {
  const models::Creature human = models::load_creature("human"), dog = models::load_creature("dog");
  const std::vector<retarget::PairedClip> pairs = retarget::procedural_pairs(human, dog, few_pairs());
  ASSERT_GT(pairs.size(), 10u);  // every stepping gait at its Froude numbers, idle and sit
  int compared = 0;
  for (const retarget::PairedClip& p : pairs) {
    EXPECT_EQ(p.source.frame_count(), p.target.frame_count()) << p.name;
    EXPECT_NEAR(p.source.fps(), 30, 1e-9);
    if (p.name.rfind("walk_fr0.20", 0) != 0) continue;
    // The human paced by √(L_dog / L_human) strides as often as the dog does.
    EXPECT_NEAR(stride_hz(p.source) / stride_hz(p.target), 1.0, 0.06) << p.name;
    ++compared;
  }
  EXPECT_EQ(compared, 1);
  retarget::ProceduralPairOptions apart = few_pairs();
  apart.aligned = false;
  for (const retarget::PairedClip& p : retarget::procedural_pairs(human, dog, apart)) {
    if (p.name.rfind("walk_fr0.20", 0) == 0) {
      EXPECT_LT(stride_hz(p.source) / stride_hz(p.target), 0.8) << "the thesis's pairs: each at its own pace";
    }
  }
  apart.seconds = 0.5;
  EXPECT_THROW(retarget::procedural_pairs(human, dog, apart), motion::Error);
}

TEST(TransferPairs, ConditioningIsThePhaseWhereTheClipStepsAndNothingWhereItStands) {
  const models::Creature human = models::load_creature("human");
  const transfer::Body body = transfer::load_body("human");
  models::GaitOptions g;
  g.seconds = 4, g.fps = 30;
  const torch::Tensor walk = retarget::frame_condition(models::generate_gait(human, g).motion, body.roles, body.leg_length_m);
  g.gait = "idle";
  const torch::Tensor idle = retarget::frame_condition(models::generate_gait(human, g).motion, body.roles, body.leg_length_m);
  ASSERT_EQ(walk.size(0), 4);
  EXPECT_GT(walk[2].mean().item<double>(), 0.99);
  EXPECT_NEAR((walk[0].pow(2) + walk[1].pow(2)).mean().item<double>(), 1.0, 1e-5);
  EXPECT_EQ(idle.narrow(0, 0, 3).abs().sum().item<double>(), 0.0);
  EXPECT_LT(idle[3].mean().item<double>(), walk[3].mean().item<double>());  // log Froude: standing is slower
  const torch::Tensor latent = retarget::latent_condition(walk.narrow(1, 0, 64), 8);
  ASSERT_EQ(latent.size(0), retarget::condition_channels(8));
  ASSERT_EQ(latent.size(1), 8);
  EXPECT_FLOAT_EQ(latent[2][3].item<float>(), walk[0][3 * 8 + 1].item<float>());  // frame 1 of latent frame 3: its sin φ
  EXPECT_THROW(retarget::latent_condition(walk.narrow(1, 0, 60), 8), motion::Error);
}

retarget::AeModel tiny_autoencoder(const std::string& creature, const std::vector<std::string>& gaits,
                                   const std::string& not_primal = "") {
  const models::Creature c = models::load_creature(creature);
  std::vector<retarget::TrainClip> clips;
  uint64_t seed = 1;
  for (const std::string& gait : gaits) {
    models::GaitOptions g;
    g.gait = gait, g.seconds = 4, g.fps = 30, g.seed = seed++;
    clips.push_back({creature + "_" + gait, models::generate_gait(c, g).motion});
  }
  retarget::ModelSpec spec = retarget::spec_for(clips[0].motion, creature);
  if (!not_primal.empty()) spec.primal.erase(std::find(spec.primal.begin(), spec.primal.end(), not_primal));
  spec.network.channels = {8, 8, 12, 16};
  spec.network.kernel = 5;
  spec.window_frames = 32;
  torch::manual_seed(1);
  retarget::AeModel m = retarget::make_model(spec);
  retarget::TrainOptions o;
  o.epochs = 12, o.batch = 16, o.stride_frames = 8, o.learning_rate = 3e-3, o.seed = 3;
  retarget::train_autoencoder(m, clips, o);
  return m;
}

// Two small autoencoders and a transfer between them, trained once for the tests below.
struct Trained {
  retarget::AeModel human, dog;
  std::vector<retarget::PairedClip> pairs;
  retarget::TransferModel lst;
  retarget::TransferSummary summary;
  double untrained_mpjpe_percent = 0;
};

retarget::TransferTrainOptions transfer_options(int epochs) {
  retarget::TransferTrainOptions o;
  o.epochs = epochs, o.batch = 16, o.stride_frames = 8, o.learning_rate = 4e-3, o.seed = 5;
  return o;
}

Trained& trained() {
  static Trained t = [] {
    retarget::set_cpu_threads(1);  // ctest runs cases side by side
    Trained t;
    t.human = tiny_autoencoder("human", {"walk", "jog", "run", "walk", "jog", "idle"});
    t.dog = tiny_autoencoder("dog", {"walk", "trot", "gallop", "walk", "trot", "idle"});
    t.pairs = retarget::procedural_pairs(models::load_creature("human"), models::load_creature("dog"), few_pairs());
    retarget::TransferSpec spec = retarget::transfer_spec(t.human, t.dog, "human", "dog");
    spec.network.hidden = 64;
    torch::manual_seed(2);
    t.lst = retarget::make_transfer_model(spec);
    retarget::TransferModel untrained = retarget::make_transfer_model(spec);
    t.untrained_mpjpe_percent = retarget::train_transfer(untrained, t.human, t.dog, t.pairs, transfer_options(1)).curve[0].validation_mpjpe_percent;
    t.summary = retarget::train_transfer(t.lst, t.human, t.dog, t.pairs, transfer_options(40));
    return t;
  }();
  return t;
}

TEST(LatentTransfer, TrainingBringsTheHeldOutPairsDecodedErrorNearTheDogAutoencodersOwn) {
  const Trained& t = trained();
  ASSERT_EQ(t.summary.curve.size(), 40u);
  // The floor: the dog autoencoder's own error on the held-out pairs' dogs (every seventh pair).
  std::vector<retarget::ReconstructionError> own;
  for (size_t i = 3; i < t.pairs.size(); i += 7)
    own.push_back(retarget::reconstruction_error(t.dog, t.pairs[i].target,
                                                 retarget::reconstruct(t.dog, t.pairs[i].target, retarget::network_alone())));
  const retarget::ReconstructionError floor = retarget::mean_error(own);
  const double best = t.lst.record.best_validation_mpjpe_percent;
  std::printf("tiny LST human -> dog: held-out pairs' decoded MPJPE %.2f %% after 1 epoch, %.2f %% at the best of 40 (epoch %d), "
              "%d windows; the dog autoencoder's own %.2f %%\n",
              t.untrained_mpjpe_percent, best, t.summary.best_epoch, t.summary.train_windows, floor.percent(floor.mpjpe_m));
  EXPECT_LT(best, 0.9 * t.untrained_mpjpe_percent);
  EXPECT_LT(best, 1.6 * floor.percent(floor.mpjpe_m));
  EXPECT_GT(t.lst.record.validation_pairs, 0);
  EXPECT_EQ(t.lst.record.pairs + t.lst.record.validation_pairs, static_cast<int>(t.pairs.size()));
}

TEST(LatentTransfer, TheFileRoundTripsAndRefusesCorruptionAndTheWrongSpecies) {
  const Trained& t = trained();
  const std::string dir = temp_dir("file");
  const std::string path = dir + "/human-dog.map";
  retarget::save_transfer_model(path, t.lst);
  const retarget::TransferModel back = retarget::load_transfer_model(path);
  EXPECT_EQ(back.spec.source_species, "human");
  EXPECT_EQ(back.record.best_epoch, t.lst.record.best_epoch);
  torch::NoGradGuard no_grad;
  const torch::Tensor z = torch::randn({2, t.lst.spec.source_channels, 4});
  const torch::Tensor c = torch::randn({2, retarget::condition_channels(8), 4});
  EXPECT_TRUE(torch::equal(back.net->forward(z, c), t.lst.net->forward(z, c)));
  retarget::check_transfer_fits(back, t.human, t.dog, path);
  try {
    retarget::check_transfer_fits(back, t.dog, t.human, path);
    ADD_FAILURE() << "the reverse direction was accepted";
  } catch (const motion::Error& e) {
    EXPECT_NE(std::string(e.what()).find("maps human to dog, not dog to human"), std::string::npos) << e.what();
  }
  std::string bytes = motion::read_file(path);
  bytes[bytes.size() / 2] ^= 0x5a;
  motion::write_file_atomic(path, bytes);
  EXPECT_THROW(retarget::load_transfer_model(path), motion::Error);
  retarget::save_model(path, t.dog);  // an autoencoder where a transfer model belongs
  try {
    retarget::load_transfer_model(path);
    ADD_FAILURE() << "an autoencoder file was read as a transfer model";
  } catch (const motion::Error& e) {
    EXPECT_NE(std::string(e.what()).find("not a Puppetry latent transfer model"), std::string::npos) << e.what();
  }
}

TEST(LatentTransfer, AResumedRunEndsWhereTheWholeOneDoes) {
  Trained& t = trained();
  retarget::TransferSpec spec = t.lst.spec;
  torch::manual_seed(9);
  retarget::TransferModel whole = retarget::make_transfer_model(spec);
  torch::manual_seed(9);
  retarget::TransferModel split = retarget::make_transfer_model(spec);
  retarget::train_transfer(whole, t.human, t.dog, t.pairs, transfer_options(2));
  const std::string dir = temp_dir("resume");
  retarget::TransferTrainOptions first = transfer_options(2);
  first.checkpoint_path = dir + "/ckpt";
  std::atomic<bool> stop{false};
  first.stop = &stop;
  int steps = 0;
  const retarget::TransferSummary cut = retarget::train_transfer(split, t.human, t.dog, t.pairs, first, false, [&](const retarget::TransferProgress&) {
    if (++steps == 5) stop = true;
  });
  ASSERT_TRUE(cut.interrupted);
  stop = false;
  torch::manual_seed(123);  // a resume takes nothing from torch's generator
  retarget::TransferModel resumed = retarget::make_transfer_model(spec);
  const retarget::TransferSummary rest = retarget::train_transfer(resumed, t.human, t.dog, t.pairs, first, true);
  EXPECT_TRUE(rest.resumed);
  EXPECT_FALSE(rest.interrupted);
  EXPECT_EQ(resumed.record.steps, whole.record.steps);
  for (const auto& p : whole.net->named_parameters())
    EXPECT_TRUE(torch::allclose(p.value(), resumed.net->named_parameters()[p.key()], 1e-6, 1e-7)) << p.key();
}

// The latents of a pair's two windows, by each species' encoder: their mean squared distance
// relative to their spread.
double latent_gap(const retarget::AeModel& a, const retarget::AeModel& b, const std::vector<retarget::PairedClip>& pairs) {
  torch::NoGradGuard no_grad;
  double gap = 0;
  for (const retarget::PairedClip& p : pairs) {
    auto latent = [](const retarget::AeModel& ae, const motion::Motion& m) {
      const torch::Tensor f = retarget::clip_features(m, ae.joints, ae.spec.heading).features.narrow(1, 0, 32).unsqueeze(0);
      return ae.net->encode(ae.net->primal_of(ae.net->normalise(f)));
    };
    const torch::Tensor za = latent(a, p.source), zb = latent(b, p.target);
    gap += (za - zb).pow(2).mean().item<double>() / (0.5 * (za.var() + zb.var())).item<double>() / pairs.size();
  }
  return gap;
}

TEST(SharedLatent, TrainingTogetherBringsCorrespondingMotionsLatentsTogether) {
  retarget::set_cpu_threads(1);
  Trained& t = trained();
  retarget::AeModel human = t.human;  // the models' modules are shared: train copies of their weights
  human.net = retarget::Autoencoder(human.plan, human.spec.network);
  {
    torch::NoGradGuard no_grad;
    auto into = human.net->named_parameters(true);
    for (const auto& p : t.human.net->named_parameters(true)) into[p.key()].copy_(p.value());
    auto into_b = human.net->named_buffers(true);
    for (const auto& b : t.human.net->named_buffers(true)) into_b[b.key()].copy_(b.value());
  }
  retarget::AeModel dog = tiny_autoencoder("dog", {"walk", "trot", "gallop", "walk", "trot", "idle"}, "Tail1");
  retarget::TransferSpec spec = retarget::transfer_spec(human, dog, "human", "dog");
  ASSERT_EQ(spec.source_channels, spec.target_channels) << "the tail left out, both latents have one size";
  spec.shared = true, spec.method = "sls";
  retarget::TransferModel sls = retarget::make_transfer_model(spec);
  const double before = latent_gap(human, dog, t.pairs);
  retarget::TransferTrainOptions o = transfer_options(6);
  o.learning_rate = 1e-3;
  const retarget::TransferSummary s = retarget::train_transfer(sls, human, dog, t.pairs, o);
  const double after = latent_gap(human, dog, t.pairs);
  std::printf("tiny SLS human <-> dog: latent gap %.3f -> %.3f (relative to the spread); cross-decoded MPJPE %.2f %% (epoch %d)\n",
              before, after, sls.record.best_validation_mpjpe_percent, s.best_epoch);
  EXPECT_LT(after, 0.75 * before);
  EXPECT_GT(sls.record.best_validation_mpjpe_percent, 0);
  for (const auto& p : human.net->parameters()) EXPECT_TRUE(p.requires_grad()) << "training gives the autoencoders back trainable";
}

// The fraction of frames on which foot `a` of one clip and foot `b` of another are both down or both up.
double contact_agreement(const motion::ContactLabels& lx, int a, const motion::ContactLabels& ly, int b) {
  const int F = std::min(lx.frames, ly.frames);
  int same = 0;
  for (int f = 0; f < F; ++f) same += lx.in_contact(a, f) == ly.in_contact(b, f);
  return F ? static_cast<double>(same) / F : 0;
}

TEST(TransferPairs, ARealClipIsPairedWithItsCarryInStepAtTheModelsPace) {
  REQUIRE_SHARED_DATA();
  const Trained& t = trained();
  const std::string file = test::shared_file("cmu-cgspeed-mb/06_01.bvh");
  const transfer::Source s = transfer::prepare_source(motion::normalise(motion::read_bvh(file)), file);
  const retarget::PairedClip pair = retarget::real_pair("06_01", s.motion, s.body, t.human, "human", "dog");
  EXPECT_TRUE(pair.real);
  EXPECT_EQ(pair.source.frame_count(), pair.target.frame_count());
  EXPECT_NEAR(pair.source.fps(), 30, 1e-9);
  EXPECT_NEAR(pair.target.fps(), 30, 1e-9);
  EXPECT_EQ(pair.source.skeleton.joint_count(), t.human.spec.skeleton.joint_count());
  EXPECT_EQ(pair.target.skeleton.joint_count(), t.dog.spec.skeleton.joint_count());
  // At the dog's pace: √(L_dog / L_capture) of the capture's 4.1 s.
  const double pace = std::sqrt(transfer::load_body("dog").leg_length_m / s.body.leg_length_m);
  EXPECT_NEAR(pair.source.duration_s(), s.motion.duration_s() * pace, 0.1);
  // Frame for frame in step: each human foot down when the dog's hind paw on its side is.
  const motion::Roles hr = motion::detect_roles(pair.source), dr = motion::detect_roles(pair.target);
  const motion::ContactLabels hl = motion::label_contacts(pair.source, hr), dl = motion::label_contacts(pair.target, dr);
  for (size_t i = 0; i < hl.feet.size(); ++i) {
    const motion::Effector* human_foot = nullptr;
    for (const motion::Effector& e : hr.effectors) if (e.joint == hl.feet[i]) human_foot = &e;
    ASSERT_NE(human_foot, nullptr);
    int hind = -1;
    for (size_t j = 0; j < dl.feet.size(); ++j)
      for (const motion::Effector& e : dr.effectors)
        if (e.joint == dl.feet[j] && e.role == motion::Role::Hindlimb && e.side == human_foot->side) hind = static_cast<int>(j);
    ASSERT_GE(hind, 0);
    const double agree = contact_agreement(hl, static_cast<int>(i), dl, hind);
    std::printf("06_01 at the dog's pace: foot %zu and its hind paw agree on %.2f of the frames\n", i, agree);
    EXPECT_GT(agree, 0.8);
  }
}

TEST(LatentTransfer, ARealClipTrainsTheMapOnItsFootfallsAndTravelNeverOnItsPoses) {
  Trained& t = trained();
  models::GaitOptions g;
  g.froude = 0.3, g.seconds = 4, g.fps = 30, g.seed = 41;
  const motion::Motion walk = models::generate_gait(models::load_creature("human"), g).motion;
  const transfer::Body human = transfer::load_body("human");
  std::vector<retarget::PairedClip> pairs = t.pairs;
  pairs.push_back(retarget::real_pair("walk", walk, human, t.human, "human", "dog"));
  // The same pair with the dog's head and tail turned: poses the carry makes up, not a truth.
  std::vector<retarget::PairedClip> turned = pairs;
  motion::Motion& carry = turned.back().target;
  const motion::Roles roles = motion::detect_roles(carry);
  int changed = 0;
  for (const motion::Effector& e : roles.effectors) {
    if (e.role != motion::Role::Head && e.role != motion::Role::Tail) continue;
    const int joint = carry.skeleton.joints[e.joint].parent;
    for (int f = 0; f < carry.frame_count(); ++f) carry.rotation(f, joint) = motion::mul(carry.rotation(f, joint), motion::from_angle_axis(0.6, motion::Vec3::UnitX()));
    ++changed;
  }
  ASSERT_EQ(changed, 2);
  retarget::TransferSpec spec = retarget::transfer_spec(t.human, t.dog, "human", "dog");
  spec.network.hidden = 64;
  auto train = [&](const std::vector<retarget::PairedClip>& set, retarget::TransferSummary* summary = nullptr) {
    torch::manual_seed(2);
    retarget::TransferModel m = retarget::make_transfer_model(spec);
    const retarget::TransferSummary s = retarget::train_transfer(m, t.human, t.dog, set, transfer_options(3));
    if (summary) *summary = s;
    return m;
  };
  retarget::TransferSummary with_real;
  const retarget::TransferModel a = train(pairs, &with_real), b = train(turned), procedural = train(t.pairs);
  EXPECT_EQ(a.record.real_clips, 1);
  EXPECT_EQ(a.record.validation_pairs, procedural.record.validation_pairs);  // a real clip is never a held-out pair
  EXPECT_GT(with_real.train_windows, t.summary.train_windows);
  double poses_moved = 0, real_moved = 0;
  const auto pa = a.net->named_parameters(), pb = b.net->named_parameters(), pp = procedural.net->named_parameters();
  for (const auto& p : pa) {
    poses_moved = std::max(poses_moved, (p.value() - pb[p.key()]).abs().max().item<double>());
    real_moved = std::max(real_moved, (p.value() - pp[p.key()]).abs().max().item<double>());
  }
  EXPECT_EQ(poses_moved, 0.0) << "the carry's head and tail were trained on";
  EXPECT_GT(real_moved, 1e-4) << "the real clip changed nothing";
  // A shared latent space trains its autoencoders on procedural pairs alone.
  retarget::TransferSpec shared = spec;
  shared.shared = true;
  retarget::TransferModel sls = retarget::make_transfer_model(shared);
  EXPECT_THROW(retarget::train_transfer(sls, t.human, t.dog, pairs, transfer_options(1)), motion::Error);
}

// A real pair's cycle error: its source's first window there through `there` and back through
// `back`, against its own latent, in `back`'s normalised units.
double cycle_error(const retarget::AeModel& human, const retarget::TransferModel& there, const retarget::TransferModel& back,
                   const retarget::PairedClip& pair) {
  torch::NoGradGuard no_grad;
  const transfer::Body hb = transfer::load_body("human"), db = transfer::load_body("dog");
  const torch::Tensor f = retarget::clip_features(pair.source, human.joints, human.spec.heading).features.narrow(1, 0, 32).unsqueeze(0);
  const torch::Tensor z = human.net->encode(human.net->primal_of(human.net->normalise(f)));
  const torch::Tensor c = retarget::latent_condition(retarget::frame_condition(pair.source, hb.roles, hb.leg_length_m).narrow(1, 0, 32), 8);
  const torch::Tensor cd = retarget::latent_condition(retarget::frame_condition(pair.target, db.roles, db.leg_length_m).narrow(1, 0, 32), 8);
  const torch::Tensor round = back.net->forward(there.net->forward(z, c.unsqueeze(0)), cd.unsqueeze(0));
  return torch::mse_loss(back.net->normalise_target(round), back.net->normalise_target(z)).item<double>();
}

TEST(LatentTransfer, TheCycleOnARealClipBringsItBackNearerItsOwnLatent) {
  Trained& t = trained();
  retarget::AeModel &human = t.human, &dog = t.dog;
  // The way back, dog → human, on its own pairs.
  retarget::TransferSpec back_spec = retarget::transfer_spec(dog, human, "dog", "human");
  back_spec.network.hidden = 64;
  torch::manual_seed(3);
  retarget::TransferModel back = retarget::make_transfer_model(back_spec);
  retarget::train_transfer(back, dog, human, retarget::procedural_pairs(models::load_creature("dog"), models::load_creature("human"), few_pairs()),
                           transfer_options(10));
  models::GaitOptions g;
  g.gait = "jog", g.froude = 0.7, g.seconds = 4, g.fps = 30, g.seed = 43;
  std::vector<retarget::PairedClip> pairs = t.pairs;
  pairs.push_back(retarget::real_pair("jog", models::generate_gait(models::load_creature("human"), g).motion, transfer::load_body("human"),
                                      human, "human", "dog"));
  retarget::TransferSpec spec = retarget::transfer_spec(human, dog, "human", "dog");
  spec.network.hidden = 64;
  auto train = [&](double cycle_weight) {
    torch::manual_seed(2);
    retarget::TransferModel m = retarget::make_transfer_model(spec);
    retarget::TransferTrainOptions o = transfer_options(6);
    o.real_weight = 3, o.cycle_weight = cycle_weight, o.reverse = &back;
    retarget::train_transfer(m, human, dog, pairs, o);
    return m;
  };
  const retarget::TransferModel plain = train(0), cycled = train(30);
  const double e_plain = cycle_error(human, plain, back, pairs.back()), e_cycled = cycle_error(human, cycled, back, pairs.back());
  std::printf("tiny LST: a real jog there and back, latent MSE %.3f without the cycle, %.3f with it\n", e_plain, e_cycled);
  EXPECT_LT(e_cycled, 0.8 * e_plain);
  EXPECT_NE(cycled.record.losses.find("cycle 30"), std::string::npos) << cycled.record.losses;
  for (const auto& p : back.net->parameters()) EXPECT_TRUE(p.requires_grad()) << "the frozen map back is given back trainable";
  // The way back must go from the target to the source.
  retarget::TransferTrainOptions wrong = transfer_options(1);
  wrong.cycle_weight = 1, wrong.reverse = &t.lst;
  retarget::TransferModel m = retarget::make_transfer_model(spec);
  EXPECT_THROW(retarget::train_transfer(m, human, dog, pairs, wrong), motion::Error);
  wrong.reverse = nullptr;
  EXPECT_THROW(retarget::train_transfer(m, human, dog, pairs, wrong), motion::Error);
}

TEST(NeuralRetarget, AHumanWalkBecomesADogThatTravelsAsFarAndStandsOnTheFloor) {
  const Trained& t = trained();
  retarget::NeuralModels models;
  models.source = t.human, models.target = t.dog, models.map = t.lst, models.method = "lst";
  models::GaitOptions g;
  g.froude = 0.25, g.seconds = 5, g.fps = 60, g.seed = 77;
  const motion::Motion walk = models::generate_gait(models::load_creature("human"), g).motion;
  const transfer::Body human = transfer::load_body("human"), dog = transfer::load_body("dog");
  transfer::RetargetOptions o;
  o.method = "lst";
  const transfer::RetargetResult r = retarget::retarget_neural(walk, human, models, o);
  EXPECT_EQ(r.motion.skeleton.joint_count(), dog.skeleton.joint_count());
  EXPECT_NEAR(r.motion.fps(), 60, 1e-9);
  EXPECT_NEAR(r.summary.seconds, walk.duration_s() * r.summary.time_scale, 0.1);
  // Dynamic similarity: the dog's Froude number is the human's.
  const double fr_in = std::pow(metrics::path_speed_m_s(walk), 2) / human.leg_length_m;
  const double fr_out = std::pow(metrics::path_speed_m_s(r.motion), 2) / dog.leg_length_m;
  EXPECT_NEAR(fr_out / fr_in, 1.0, 0.1);
  const motion::Poses poses = motion::forward_kinematics(r.motion);
  const motion::ContactLabels labels = motion::label_contacts(r.motion, dog.roles);
  for (size_t i = 0; i < labels.feet.size(); ++i) {
    EXPECT_GT(labels.stance_count(static_cast<int>(i)), 3) << "foot " << i;
    for (int f = 0; f < r.motion.frame_count(); ++f)
      EXPECT_GT(poses.position(f, dog.soles[i]).y(), -0.02) << "foot " << i << " frame " << f;
  }
  // Turning a source about the up axis turns its retarget with it.
  const transfer::RetargetResult turned = retarget::retarget_neural(motion::rotate_about_up(walk, 0.7), human, models, o);
  const motion::Vec3 a = r.motion.translation(r.motion.frame_count() - 1, 0) - r.motion.translation(0, 0);
  const motion::Vec3 b = turned.motion.translation(turned.motion.frame_count() - 1, 0) - turned.motion.translation(0, 0);
  EXPECT_NEAR(std::atan2(b.x(), b.z()) - std::atan2(a.x(), a.z()), 0.7, 0.05);
}

}  // namespace
}  // namespace puppetry
