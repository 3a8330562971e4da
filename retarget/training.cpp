#include "retarget/training.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>

#include "motion/edit.h"
#include "motion/error.h"
#include "motion/normalise.h"
#include "retarget/adamw.h"
#include "retarget/features.h"
#include "retarget/schedule.h"

namespace puppetry::retarget {

namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

struct Split {
  std::vector<int> train, validation, test;
};

int index_of_file(const std::vector<std::string>& names, const std::string& name) {
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  throw motion::Error("train-ae: no clip named '" + name + "' to hold out (give the file's name as listed, e.g. 07_04.bvh)");
}

// Named files go where they are told; the sets not named are drawn at random from the rest.
Split split_files(const std::vector<std::string>& names, const TrainOptions& o) {
  const int n = static_cast<int>(names.size());
  if (n < 3) throw motion::Error("train-ae: needs at least 3 files (training, validation and test are split by file)");
  Split s;
  std::vector<int> role(n, 0);  // 0 free, 1 validation, 2 test
  for (const auto& [files, value] : {std::pair{&o.validation_files, 1}, std::pair{&o.test_files, 2}})
    for (const std::string& f : *files) {
      const int i = index_of_file(names, f);
      if (role[i] != 0) throw motion::Error("train-ae: '" + f + "' is named twice as held out");
      role[i] = value;
    }
  std::vector<int> order;
  for (int i = 0; i < n; ++i)
    if (role[i] == 0) order.push_back(i);
  std::mt19937_64 rng(o.seed);
  std::shuffle(order.begin(), order.end(), rng);
  size_t next = 0;
  auto draw = [&](std::vector<int>& set, const std::vector<std::string>& named, double fraction, int value) {
    if (!named.empty()) {
      for (int i = 0; i < n; ++i)
        if (role[i] == value) set.push_back(i);
      return;
    }
    const size_t count = std::max(1, static_cast<int>(std::lround(n * fraction)));
    for (; set.size() < count && next < order.size(); ++next) set.push_back(order[next]);
  };
  draw(s.test, o.test_files, o.test_fraction, 2);
  draw(s.validation, o.validation_files, o.validation_fraction, 1);
  s.train.assign(order.begin() + static_cast<long>(next), order.end());
  if (s.train.empty() || s.validation.empty() || s.test.empty())
    throw motion::Error("train-ae: no file left for training after the validation and test split");
  std::sort(s.train.begin(), s.train.end());
  return s;
}

struct ClipData {
  torch::Tensor features, mirrored;  // [C, F]; mirrored undefined when the creature has no sides
  torch::Tensor offsets;
  int frames = 0;
  // The clip and its mirror image as motions, kept for pose jitter only (empty otherwise).
  std::optional<motion::Motion> motion, mirrored_motion;
};

// `frames` frames of `clip` from `start`, every joint below the root turned by its own small
// rotation (about a random axis, by N(0, sigma) radians), the same all window long: postures the
// clips do not hold, from one walk a dog that carries its head a little lower or higher.
motion::Motion jittered_window(const motion::Motion& clip, int start, int frames, double sigma_rad, std::mt19937_64& rng) {
  motion::Motion w = motion::crop(clip, start, start + frames);
  std::normal_distribution<double> normal(0, 1);
  for (int j = 1; j < w.joint_count(); ++j) {
    motion::Vec3 axis(normal(rng), normal(rng), normal(rng));
    const motion::Quat turn = motion::from_angle_axis(sigma_rad * normal(rng), axis.normalized());
    for (int f = 0; f < w.frame_count(); ++f) w.rotation(f, j) = motion::mul(w.rotation(f, j), turn);
  }
  return w;
}

struct Window {
  int clip = 0, start = 0;
};

// Standard normal noise shaped like `t`, from `rng` (not torch's global generator), so a resumed
// run draws what the uninterrupted one would have.
torch::Tensor gaussian_like(const torch::Tensor& t, std::mt19937_64& rng) {
  torch::Tensor noise = torch::empty(t.sizes(), torch::kFloat);
  std::normal_distribution<float> normal(0, 1);
  float* p = noise.data_ptr<float>();
  for (int64_t i = 0; i < noise.numel(); ++i) p[i] = normal(rng);
  return noise;
}

std::vector<Window> windows_of(const std::vector<ClipData>& clips, int window, int stride) {
  std::vector<Window> out;
  for (size_t c = 0; c < clips.size(); ++c)
    for (int s = 0; s + window <= clips[c].frames; s += stride) out.push_back({static_cast<int>(c), s});
  return out;
}

class Trainer {
 public:
  Trainer(AeModel& model, const std::vector<TrainClip>& clips, const TrainOptions& o)
      : model_(model), clips_(clips), o_(o), adam_(model.net->named_parameters()) {
    if (o.batch < 1 || o.stride_frames < 1) throw motion::Error("train-ae: batch and stride must be positive");
    if (o.epochs < 0 || o.minutes < 0 || (o.epochs == 0 && o.minutes == 0))
      throw motion::Error("train-ae: give a number of epochs or minutes");
    if (!(o.learning_rate > 0) || o.weight_decay < 0 || o.root_weight < 0 || o.fk_weight < 0)
      throw motion::Error("train-ae: learning rate must be positive and the weights not negative");
    if (!(o.input_noise >= 0 && o.input_noise <= 10)) throw motion::Error("train-ae: --input-noise must be within 0..10 deviations");
    if (!(o.pose_jitter_deg >= 0 && o.pose_jitter_deg <= 45)) throw motion::Error("train-ae: --pose-jitter must be within 0..45 degrees");
    if (o.speeds.empty()) throw motion::Error("train-ae: --speeds needs at least one factor (1 trains on the clips as they are)");
    for (double s : o.speeds)
      if (!(s >= 0.25 && s <= 4)) throw motion::Error("train-ae: --speeds: factor " + std::to_string(s) + " is outside 0.25..4");
    window_ = model.spec.window_frames;
    const int nodes = static_cast<int>(model.joints.size()) + 1;
    std::vector<int64_t> root_channels;
    for (int node : {0, nodes - 1})
      for (int c = 0; c < kDualQuatChannels; ++c) root_channels.push_back(static_cast<int64_t>(node) * kDualQuatChannels + c);
    root_channels_ = torch::tensor(root_channels, torch::kLong);
    parents_ = model.plan.levels[0].parents;
    int files = 0;
    for (const TrainClip& c : clips)
      if (!c.synthesised) height_m_ += body_height_m(c.motion), ++files;
    if (files == 0) throw motion::Error("train-ae: no clip of a file among the clips, only synthesised ones");
    height_m_ /= files;
  }

  TrainSummary run(bool resume, const std::function<void(const TrainProgress&)>& progress) {
    TrainSummary summary;
    // The split is of the files; what was synthesised from the training files joins training.
    std::vector<std::string> names;
    std::vector<int> file_clip, synthesised;
    for (size_t i = 0; i < clips_.size(); ++i) {
      if (clips_[i].synthesised) {
        synthesised.push_back(static_cast<int>(i));
        continue;
      }
      names.push_back(clips_[i].name);
      file_clip.push_back(static_cast<int>(i));
    }
    Split split = split_files(names, o_);
    for (std::vector<int>* set : {&split.train, &split.validation, &split.test})
      for (int& i : *set) i = file_clip[i];
    split.train.insert(split.train.end(), synthesised.begin(), synthesised.end());
    if (resume) restore(split); else start(split);
    summary.resumed = resume;
    std::vector<Window> train = windows_of(train_, window_, o_.stride_frames);
    const std::vector<Window> validation = windows_of(validation_, window_, o_.stride_frames);
    summary.train_windows = static_cast<int>(train.size());
    const int batch = std::min<int>(o_.batch, static_cast<int>(train.size()));
    const int batches = static_cast<int>(train.size()) / batch;
    const Clock::time_point began = Clock::now();
    auto elapsed = [&] { return elapsed_before_ + std::chrono::duration<double>(Clock::now() - began).count(); };
    Clock::time_point last_checkpoint = Clock::now();

    while (!finished(elapsed()) && !stopped()) {
      std::mt19937_64 order_rng = rng_for(o_.seed, epoch_, -1);
      std::vector<Window> order = train;
      std::shuffle(order.begin(), order.end(), order_rng);
      const Clock::time_point epoch_began = Clock::now();
      for (; batch_ < batches; ++batch_) {
        if (stopped() || out_of_time(elapsed())) break;
        std::mt19937_64 rng = rng_for(o_.seed, epoch_, batch_);
        torch::Tensor x, offsets;
        make_batch(train_, std::vector<Window>(order.begin() + batch_ * batch, order.begin() + (batch_ + 1) * batch), &rng, x, offsets);
        adam_.zero_grad();
        const torch::Tensor loss = loss_of(x, offsets, &rng);
        loss.backward();
        const double lr = learning_rate(batches, elapsed());
        adam_.step(lr, o_.weight_decay);
        epoch_loss_ += loss.item<double>();
        ++epoch_batches_;
        if (progress) {
          TrainProgress p{epoch_, planned_epochs_, batch_ + 1, batches, epoch_loss_ / epoch_batches_, last_validation_,
                          elapsed(), 0};
          p.remaining_s = remaining(elapsed(), batches, epoch_began);
          p.validation_mpjpe_percent = curve_.empty() ? 0 : curve_.back().validation_mpjpe_percent;
          progress(p);
        }
      }
      if (batch_ < batches) break;  // stopped or out of time mid-epoch
      EpochLog log{epoch_ + 1, adam_.steps(), epoch_loss_ / std::max(1, epoch_batches_), 0, elapsed(), learning_rate(batches, elapsed())};
      log.validation_loss = validation_loss(validation);
      log.validation_mpjpe_percent = validation_mpjpe_percent();
      last_validation_ = log.validation_loss;
      curve_.push_back(log);
      // Chosen by the error reported, not the loss: the loss weighs rotations that FK hides and
      // the root's channels ten times, and a flat loss can hide a falling error.
      if (best_epoch_ == 0 || log.validation_mpjpe_percent < best_validation_) keep_best(log);
      if (o_.minutes > 0) plan_epochs(std::chrono::duration<double>(Clock::now() - epoch_began).count(), elapsed());
      ++epoch_, batch_ = 0, epoch_loss_ = 0, epoch_batches_ = 0;
      if (!o_.checkpoint_path.empty() && std::chrono::duration<double>(Clock::now() - last_checkpoint).count() > 30) {
        checkpoint(elapsed());
        last_checkpoint = Clock::now();
      }
    }
    summary.interrupted = stopped() && !finished(elapsed());  // a stop after the last epoch is no interruption
    if (!o_.checkpoint_path.empty() && summary.interrupted) checkpoint(elapsed());
    finish(summary, elapsed());
    return summary;
  }

 private:
  bool stopped() const { return o_.stop && o_.stop->load(); }
  bool out_of_time(double elapsed_s) const { return o_.minutes > 0 && elapsed_s >= o_.minutes * 60; }
  bool finished(double elapsed_s) const {
    return out_of_time(elapsed_s) || (planned_epochs_ > 0 && epoch_ >= planned_epochs_);
  }

  double learning_rate(int batches, double elapsed_s) const {
    return cosine_rate(o_.learning_rate, o_.final_learning_rate_fraction,
                       run_progress(o_.epochs, o_.minutes, epoch_, batch_, batches, elapsed_s));
  }

  // A run by minutes plans its epochs after each one from the time it took (the first is slow).
  void plan_epochs(double epoch_s, double elapsed_s) {
    const double left_s = std::max(0.0, o_.minutes * 60 - elapsed_s);
    int planned = std::max(epoch_ + 2, epoch_ + 1 + static_cast<int>(left_s / std::max(epoch_s, 1e-3)));
    if (o_.epochs > 0) planned = std::min(planned, o_.epochs);
    planned_epochs_ = planned;
  }

  double remaining(double elapsed_s, int batches, Clock::time_point epoch_began) const {
    if (o_.minutes > 0 && (planned_epochs_ == 0 || o_.epochs == 0)) return std::max(0.0, o_.minutes * 60 - elapsed_s);
    const double per_batch = std::chrono::duration<double>(Clock::now() - epoch_began).count() / std::max(1, batch_ + 1);
    const double left = static_cast<double>(planned_epochs_ - epoch_) * batches - (batch_ + 1);
    double r = std::max(0.0, left * per_batch);
    if (o_.minutes > 0) r = std::min(r, std::max(0.0, o_.minutes * 60 - elapsed_s));
    return r;
  }

  // A clip shorter than the window holds its last frame to fill it, as reconstruct_features does:
  // CMU's run and jog clips are 1.2–1.5 s, and would otherwise never be trained on.
  ClipData data_of(const motion::Motion& clip, bool with_mirror, bool training) const {
    ClipData d;
    const ClipFeatures f = clip_features(clip, model_.joints, model_.spec.heading);
    d.features = hold_last_frame(f.features, window_), d.offsets = f.offsets, d.frames = static_cast<int>(d.features.size(1));
    motion::Motion mirrored;
    if (with_mirror) {
      mirrored = motion::mirror(clip, mirror_map_, lateral_axis_);
      d.mirrored = hold_last_frame(clip_features(mirrored, model_.joints, mirrored_heading_).features, window_);
    }
    // Jitter needs the motions; a clip shorter than a window (held last frame) goes unjittered.
    if (training && o_.pose_jitter_deg > 0 && clip.frame_count() >= window_) {
      d.motion = clip;
      if (with_mirror) d.mirrored_motion = std::move(mirrored);
    }
    return d;
  }

  // The clip played `speed` times as fast, at the model's frame rate.
  motion::Motion at_speed(const motion::Motion& clip, double speed) const {
    if (speed == 1) return clip;
    motion::Motion faster = clip;
    faster.frame_time_s /= speed;
    return motion::resample(faster, model_.spec.fps);
  }

  void prepare(const Split& split) {
    bool mirror = false;
    if (o_.mirror) {
      try {
        mirror_map_ = motion::mirror_map_from_names(model_.spec.skeleton);
        for (size_t j = 0; j < mirror_map_.size(); ++j) mirror = mirror || mirror_map_[j] != static_cast<int>(j);
        if (mirror) {
          lateral_axis_ = motion::lateral_axis(model_.spec.skeleton, mirror_map_);
          mirrored_heading_ = mirror_heading_frame(model_.spec.heading, mirror_map_, lateral_axis_);
        }
      } catch (const motion::Error&) {
        mirror = false;  // no left/right partners to swap: the creature is trained unmirrored
      }
    }
    for (int i : split.train)
      for (double speed : o_.speeds) train_.push_back(data_of(at_speed(clips_[i].motion, speed), mirror, true));
    for (int i : split.validation) validation_.push_back(data_of(clips_[i].motion, false, false));
    auto names = [&](const std::vector<int>& ids) {
      std::vector<std::string> out;
      for (int i : ids) out.push_back(clips_[i].name);
      return out;
    };
    model_.record.train_files = names(split.train);
    model_.record.validation_files = names(split.validation);
    model_.record.test_files = names(split.test);
    test_ = split.test, validation_files_ = split.validation;
  }

  void start(const Split& split) {
    prepare(split);
    std::vector<torch::Tensor> frames, offsets;
    for (const ClipData& c : train_) {
      for (const torch::Tensor& f : {c.features, c.mirrored})
        if (f.defined()) frames.push_back(f);
      offsets.push_back(c.offsets);
    }
    torch::Tensor fm, fs, varying, om, os;
    feature_stats(torch::cat(frames, 1), fm, fs, varying);
    // Offsets are scaled by the mean bone length, not per channel: a handful of skeletons (CMU's
    // subjects) gives deviations so small that an unseen subject's bones would be blown up.
    channel_stats(torch::stack(offsets, 1), om, os);
    os = torch::full_like(os, std::max(1e-3, om.abs().view({-1, 3}).norm(2, 1).mean().item<double>()));
    model_.net->set_normalisation(fm, fs, om, os, varying);
    planned_epochs_ = o_.minutes > 0 ? 0 : o_.epochs;
    model_.record.seed = o_.seed;
  }

  void restore(const Split& split) {
    if (o_.checkpoint_path.empty()) throw motion::Error("train-ae: --resume needs a checkpoint path");
    CheckpointState state;
    AeModel saved = load_model(o_.checkpoint_path, &state);
    if (state.json.empty()) throw motion::Error(o_.checkpoint_path + ": a model, not a training checkpoint");
    prepare(split);
    if (saved.record.train_files != model_.record.train_files || saved.record.test_files != model_.record.test_files)
      throw motion::Error(o_.checkpoint_path + ": the checkpoint was trained on other files; resume with the same data and seed");
    {
      torch::NoGradGuard no_grad;
      auto into = model_.net->named_parameters(), from = saved.net->named_parameters();
      for (const auto& p : from) into[p.key()].copy_(p.value());
      auto into_b = model_.net->named_buffers(), from_b = saved.net->named_buffers();
      for (const auto& b : from_b) into_b[b.key()].copy_(b.value());
    }
    model_.record.seed = saved.record.seed;
    const json s = json::parse(state.json);
    epoch_ = s.at("epoch"), batch_ = s.at("batch"), planned_epochs_ = s.at("planned_epochs");
    epoch_loss_ = s.at("epoch_loss"), epoch_batches_ = s.at("epoch_batches");
    best_epoch_ = s.at("best_epoch"), best_validation_ = s.at("best_validation");
    best_validation_loss_ = s.at("best_validation_loss");
    last_validation_ = s.at("last_validation"), elapsed_before_ = s.at("elapsed_s");
    for (const json& e : s.at("curve"))
      curve_.push_back({e.at(0).get<int>(), e.at(1).get<long long>(), e.at(2).get<double>(), e.at(3).get<double>(),
                        e.at(4).get<double>(), e.at(5).get<double>(), e.at(6).get<double>()});
    adam_.load(state.tensors, s.at("steps").get<long long>());
    for (const auto& [name, t] : state.tensors)
      if (name.rfind("best.", 0) == 0) best_[name.substr(5)] = t;
  }

  void checkpoint(double elapsed_s) {
    CheckpointState state;
    json curve = json::array();
    for (const EpochLog& e : curve_)
      curve.push_back({e.epoch, e.steps, e.train_loss, e.validation_loss, e.seconds, e.learning_rate, e.validation_mpjpe_percent});
    state.json = json{{"epoch", epoch_}, {"batch", batch_}, {"planned_epochs", planned_epochs_},
                      {"epoch_loss", epoch_loss_}, {"epoch_batches", epoch_batches_}, {"best_epoch", best_epoch_},
                      {"best_validation", best_validation_}, {"best_validation_loss", best_validation_loss_},
                      {"last_validation", last_validation_},
                      {"elapsed_s", elapsed_s}, {"steps", adam_.steps()}, {"curve", curve}}
                     .dump();
    adam_.save(state.tensors);
    for (const auto& [name, t] : best_) state.tensors["best." + name] = t;
    model_.record.steps = adam_.steps(), model_.record.epochs = epoch_, model_.record.seconds = elapsed_s;
    save_model(o_.checkpoint_path, model_, &state);
  }

  void keep_best(const EpochLog& log) {
    best_epoch_ = log.epoch, best_validation_ = log.validation_mpjpe_percent, best_validation_loss_ = log.validation_loss;
    for (const auto& p : model_.net->named_parameters()) best_[p.key()] = p.value().detach().clone();
  }

  void finish(TrainSummary& summary, double elapsed_s) {
    {
      torch::NoGradGuard no_grad;
      auto params = model_.net->named_parameters();
      for (const auto& [name, t] : best_) params[name].copy_(t);
    }
    model_.record.steps = adam_.steps(), model_.record.epochs = epoch_, model_.record.seconds = elapsed_s;
    model_.record.best_validation_loss = best_validation_loss_;
    model_.record.best_validation_mpjpe_percent = best_validation_;
    summary.curve = curve_;
    summary.best_epoch = best_epoch_;
    if (summary.interrupted) return;
    std::vector<ClipErrors> errors;
    for (int i : test_) {
      const ClipErrors e = clip_errors(model_, clips_[i].motion);
      summary.test_files.emplace_back(clips_[i].name, e);
      errors.push_back(e);
    }
    summary.test = mean_error(errors);
  }

  // Windows of `clips` as raw features [B, C, W] and offsets, jittered and mirrored when `rng` is
  // given (training), as they are otherwise (validation). Turning needs no augmentation: the
  // features are seen from the root's heading.
  void make_batch(const std::vector<ClipData>& clips, const std::vector<Window>& windows, std::mt19937_64* rng,
                  torch::Tensor& x, torch::Tensor& offsets) const {
    std::vector<torch::Tensor> xs, os;
    std::uniform_real_distribution<double> unit(0, 1);
    // Jitter draws from a generator of its own (seeded from a copy of `rng`, which it leaves as
    // it is), so turning it on changes no window's start or mirroring.
    std::optional<std::mt19937_64> jitter_rng;
    if (rng && o_.pose_jitter_deg > 0) {
      std::mt19937_64 copy = *rng;
      std::seed_seq seq{static_cast<uint32_t>(copy()), static_cast<uint32_t>(copy()), 0x9e37u};
      jitter_rng.emplace(seq);
    }
    for (const Window& w : windows) {
      const ClipData& c = clips[w.clip];
      int start = w.start;
      const torch::Tensor* source = &c.features;
      bool mirrored = false;
      if (rng) {
        start = std::min(c.frames - window_, start + static_cast<int>(unit(*rng) * o_.stride_frames));
        if (c.mirrored.defined() && unit(*rng) < 0.5) source = &c.mirrored, mirrored = true;
      }
      if (jitter_rng && c.motion) {
        // One frame past the window where there is one: its last frame's travel is the step to it.
        const motion::Motion& clip = mirrored ? *c.mirrored_motion : *c.motion;
        const int frames = std::min(window_ + 1, clip.frame_count() - start);
        const motion::Motion w = jittered_window(clip, start, frames, o_.pose_jitter_deg * M_PI / 180, *jitter_rng);
        xs.push_back(clip_features(w, model_.joints, mirrored ? mirrored_heading_ : model_.spec.heading).features.narrow(1, 0, window_));
      } else {
        xs.push_back(source->narrow(1, start, window_));
      }
      os.push_back(c.offsets);
    }
    x = torch::stack(xs);
    offsets = torch::stack(os);
  }

  // The training loss of a batch; `rng` (training only) draws the input noise.
  torch::Tensor loss_of(const torch::Tensor& raw, const torch::Tensor& offsets, std::mt19937_64* rng = nullptr) const {
    const torch::Tensor target = model_.net->normalise(raw);
    torch::Tensor primal = model_.net->primal_of(target);
    if (rng && o_.input_noise > 0) primal = primal + o_.input_noise * gaussian_like(primal, *rng);
    const torch::Tensor out = model_.net->decode(model_.net->encode(primal), model_.net->normalise_offsets(offsets));
    // Constant channels are left out: denormalise() replaces them by their constant.
    const torch::Tensor w = model_.net->varying().view({1, -1, 1});
    const torch::Tensor err = (out - target).pow(2) * w;
    torch::Tensor loss = err.mean();
    if (o_.root_weight > 0) loss = loss + o_.root_weight * err.index_select(1, root_channels_).mean();
    if (o_.fk_weight > 0) {
      const int64_t B = raw.size(0), T = raw.size(2);
      const torch::Tensor bones = offsets.view({B, -1, 3});
      auto positions = [&](const torch::Tensor& normalised) {
        return fk_positions(model_.net->denormalise(normalised).view({B, -1, kDualQuatChannels, T}), bones, parents_);
      };
      loss = loss + o_.fk_weight * torch::mse_loss(positions(out), positions(target)) / (height_m_ * height_m_);
    }
    return loss;
  }

  double validation_loss(const std::vector<Window>& windows) const {
    if (windows.empty()) return 0;
    torch::NoGradGuard no_grad;
    double sum = 0;
    int count = 0;
    for (size_t i = 0; i < windows.size(); i += o_.batch) {
      const std::vector<Window> part(windows.begin() + i, windows.begin() + std::min(windows.size(), i + o_.batch));
      torch::Tensor x, offsets;
      make_batch(validation_, part, nullptr, x, offsets);
      sum += loss_of(x, offsets).item<double>() * part.size();
      count += static_cast<int>(part.size());
    }
    return sum / count;
  }

  // Frame-weighted MPJPE of the validation clips, each reconstructed whole as `reconstruct` does
  // but not pinned to the input: the epoch is chosen on what the network itself does. Choosing on
  // the pinned error (its IK under 1 % of a CMU epoch's time) was not tried.
  double validation_mpjpe_percent() const {
    std::vector<ReconstructionError> errors;
    for (int i : validation_files_)
      errors.push_back(reconstruction_error(model_, clips_[i].motion, reconstruct(model_, clips_[i].motion, network_alone())));
    const ReconstructionError e = mean_error(errors);
    return e.percent(e.mpjpe_m);
  }

  AeModel& model_;
  const std::vector<TrainClip>& clips_;
  const TrainOptions& o_;
  AdamW adam_;
  int window_ = 64;
  torch::Tensor root_channels_;
  std::vector<int> parents_;  // of the modelled joints, as level-0 indices
  double height_m_ = 0;
  std::vector<int> mirror_map_;
  int lateral_axis_ = 0;
  HeadingFrame mirrored_heading_;  // signs for mirrored clips (mirror_heading_frame)
  std::vector<ClipData> train_, validation_;
  std::vector<int> test_, validation_files_;
  int epoch_ = 0, batch_ = 0, planned_epochs_ = 0, epoch_batches_ = 0, best_epoch_ = 0;
  double epoch_loss_ = 0, last_validation_ = 0, elapsed_before_ = 0;
  double best_validation_ = 0, best_validation_loss_ = 0;  // the best epoch's validation MPJPE (%) and loss
  std::vector<EpochLog> curve_;
  std::map<std::string, torch::Tensor> best_;
};

}  // namespace

TrainSummary train_autoencoder(AeModel& model, const std::vector<TrainClip>& clips, const TrainOptions& options,
                               bool resume, const std::function<void(const TrainProgress&)>& progress) {
  Trainer trainer(model, clips, options);
  return trainer.run(resume, progress);
}

std::vector<std::string> training_files(const std::vector<std::string>& names, const TrainOptions& options) {
  std::vector<std::string> out;
  for (int i : split_files(names, options).train) out.push_back(names[i]);
  return out;
}

ModelSpec spec_for(const motion::Motion& reference, const std::string& species) {
  ModelSpec spec;
  spec.species = species;
  spec.skeleton = reference.skeleton;
  spec.heading = heading_frame_of(reference);
  const motion::Roles roles = motion::detect_roles(reference);
  for (int j : primal_effectors(roles)) spec.primal.push_back(reference.skeleton.joints[j].name);
  return spec;
}

}  // namespace puppetry::retarget
