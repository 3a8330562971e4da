// puppetry train-ae / reconstruct / eval-ae: a species' skeleton-aware autoencoder, trained,
// applied to clips and measured.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "metrics/svg.h"
#include "motion/bvh.h"
#include "motion/edit.h"
#include "motion/error.h"
#include "motion/file_io.h"
#include "motion/fk.h"
#include "motion/roles.h"
#include "retarget/cpu.h"
#include "retarget/evaluate.h"
#include "retarget/training.h"
#include "synth/feet.h"
#include "synth/genmm.h"
#include "transfer/analysis.h"

namespace puppetry::app {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::atomic<bool> g_stop{false};
extern "C" void on_interrupt(int) { g_stop.store(true); }

std::vector<int> parse_channels(const std::string& text) {
  std::vector<int> out;
  size_t at = 0;
  while (at < text.size()) {
    const size_t comma = text.find(',', at);
    const std::string part = text.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
    try {
      size_t used = 0;
      out.push_back(std::stoi(part, &used));
      if (used != part.size()) throw std::invalid_argument(part);
    } catch (const std::exception&) {
      throw motion::Error("--channels " + text + ": expected comma-separated integers such as 8,16,32,64");
    }
    if (comma == std::string::npos) break;
    at = comma + 1;
  }
  return out;
}

std::string minutes_seconds(double s) {
  const int total = static_cast<int>(std::lround(s));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%dm%02ds", total / 60, total % 60);
  return buf;
}

// Training and validation loss per epoch on a log scale (left), the validation MPJPE on its own
// log scale (right, % of height), and the epoch it chose.
std::string curve_svg(const std::vector<retarget::EpochLog>& curve, int best_epoch, const std::string& title) {
  const double left = 60, top = 30, w = 520, h = 260;
  metrics::Svg svg(left + w + 60, top + h + 50);
  svg.text(left, 18, title, 13);
  if (curve.empty()) return svg.str();
  auto decades = [](double lo, double hi) {
    const double l0 = std::floor(std::log10(lo));
    return std::pair{l0, std::max(l0 + 1, std::ceil(std::log10(hi)))};
  };
  double lo = 1e30, hi = 0, mlo = 1e30, mhi = 0;
  for (const auto& e : curve) {
    for (double v : {e.train_loss, e.validation_loss})
      if (v > 0) lo = std::min(lo, v), hi = std::max(hi, v);
    if (e.validation_mpjpe_percent > 0) mlo = std::min(mlo, e.validation_mpjpe_percent), mhi = std::max(mhi, e.validation_mpjpe_percent);
  }
  const auto [l0, l1] = decades(lo, hi);
  const auto [m0, m1] = decades(std::min(mlo, 1.0), std::max(mhi, 1.0));
  const double epochs = curve.back().epoch;
  auto px = [&](double epoch) { return left + w * (epoch / std::max(1.0, epochs)); };
  auto py = [&](double v) { return top + h * (1 - (std::log10(v) - l0) / (l1 - l0)); };
  auto pm = [&](double v) { return top + h * (1 - (std::log10(v) - m0) / (m1 - m0)); };
  svg.rect(left, top, w, h, "#f7f7f7");
  for (double d = l0; d <= l1; ++d) {
    svg.line(left, py(std::pow(10, d)), left + w, py(std::pow(10, d)), "#ddd");
    svg.text(left - 6, py(std::pow(10, d)) + 4, "1e" + std::to_string(static_cast<int>(d)), 10, "end");
  }
  for (double d = m0; d <= m1; ++d)
    for (double f : {1.0, 2.0, 5.0})
      if (d + std::log10(f) <= m1) {
        char label[32];
        std::snprintf(label, sizeof label, "%g %%", f * std::pow(10, d));
        svg.text(left + w + 6, pm(f * std::pow(10, d)) + 4, label, 10, "start", "#2ca02c");
      }
  std::vector<std::pair<double, double>> train, validation, mpjpe;
  for (const auto& e : curve) {
    if (e.train_loss > 0) train.emplace_back(px(e.epoch), py(e.train_loss));
    if (e.validation_loss > 0) validation.emplace_back(px(e.epoch), py(e.validation_loss));
    if (e.validation_mpjpe_percent > 0) mpjpe.emplace_back(px(e.epoch), pm(e.validation_mpjpe_percent));
  }
  if (best_epoch > 0) svg.line(px(best_epoch), top, px(best_epoch), top + h, "#999");
  svg.polyline(train, "#1f77b4", 1.5);
  svg.polyline(validation, "#d62728", 1.5);
  svg.polyline(mpjpe, "#2ca02c", 1.5);
  svg.text(left + w / 2, top + h + 34, "epoch (last " + std::to_string(curve.back().epoch) + ", chosen " +
           std::to_string(best_epoch) + ")", 11, "middle");
  svg.text(left + 8, top + 16, "training loss", 11, "start", "#1f77b4");
  svg.text(left + 8, top + 30, "validation loss", 11, "start", "#d62728");
  svg.text(left + 8, top + 44, "validation MPJPE, % of height (right)", 11, "start", "#2ca02c");
  return svg.str();
}

json error_json(const retarget::ReconstructionError& e) {
  auto cm = [](double m) { return std::round(m * 1e4) / 100; };
  auto pct = [&](double m) { return std::round(e.percent(m) * 100) / 100; };
  return {{"frames", e.frames},
          {"height_m", e.height_m},
          {"mpjpe_cm", cm(e.mpjpe_m)},
          {"mpjpe_percent_height", pct(e.mpjpe_m)},
          {"mpjpe_world_cm", cm(e.mpjpe_world_m)},
          {"mpjpe_world_percent_height", pct(e.mpjpe_world_m)},
          {"effector_cm", cm(e.effector_m)},
          {"effector_percent_height", pct(e.effector_m)},
          {"effector_world_cm", cm(e.effector_world_m)},
          {"effector_world_percent_height", pct(e.effector_world_m)},
          {"inferred_cm", cm(e.inferred_m)},
          {"inferred_percent_height", pct(e.inferred_m)}};
}

// The pinned errors (what reconstruct writes), with the network's alone under "network".
json error_json(const retarget::ClipErrors& e) {
  json j = error_json(e.pinned);
  j["network"] = error_json(e.network);
  j["mean_pose_pinned"] = error_json(e.mean_pose);
  return j;
}

// Each modelled joint's pose error in cm, by name: where a reconstruction goes wrong.
json joint_errors_json(const retarget::AeModel& model, const retarget::ReconstructionError& e) {
  json j = json::object();
  for (size_t k = 0; k < e.joint_m.size() && k < model.joints.size(); ++k)
    j[model.spec.skeleton.joints[model.joints[k]].name] = std::round(e.joint_m[k] * 1e4) / 100;
  return j;
}

std::string error_line(const std::string& name, const retarget::ReconstructionError& e) {
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "%s: MPJPE %.2f cm (%.2f %% of height), inferred joints %.2f cm (%.2f %%), world %.2f cm (%.2f %%); "
                "end effectors %.2f cm (%.2f %%), world %.2f cm (%.2f %%); %d frames",
                name.c_str(), e.mpjpe_m * 100, e.percent(e.mpjpe_m), e.inferred_m * 100, e.percent(e.inferred_m),
                e.mpjpe_world_m * 100, e.percent(e.mpjpe_world_m), e.effector_m * 100, e.percent(e.effector_m),
                e.effector_world_m * 100, e.percent(e.effector_world_m), e.frames);
  return buf;
}

// Pinned to the input (what reconstruct writes), the network alone, and the IK without the network.
std::string error_lines(const std::string& name, const retarget::ClipErrors& e) {
  auto brief = [](const retarget::ReconstructionError& r) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "MPJPE %.2f cm (%.2f %%), inferred joints %.2f cm (%.2f %%)", r.mpjpe_m * 100,
                  r.percent(r.mpjpe_m), r.inferred_m * 100, r.percent(r.inferred_m));
    return std::string(buf);
  };
  return error_line(name, e.pinned) + "\n  " + error_line("network alone", e.network) +
         "\n  mean training pose pinned (no network): " + brief(e.mean_pose);
}

struct TrainCommand {
  std::vector<std::string> data;
  std::string out, species, channels, curve, json_path, reference;
  std::vector<std::string> dropped, not_primal, dummies;
  FrameOptions frame;
  retarget::TrainOptions train;
  int window = 64, kernel = retarget::NetworkConfig{}.kernel, downsample = retarget::NetworkConfig{}.downsample_levels, threads = 0;
  double fps = 30;
  double synthesize_s = 0;  // of synthesised motion per training file; 0: none
  bool resume = false, no_mirror = false;
};

struct ReconstructCommand {
  std::string model, input, output;
  bool no_ik = false;
  FrameOptions frame;
};

struct EvalCommand {
  std::string model, json_path;
  std::vector<std::string> inputs;
  bool joints = false;
  FrameOptions frame;
};

std::vector<retarget::TrainClip> load_clips(const retarget::AeModel& model, const std::vector<std::string>& files,
                                            const FrameOptions& frame) {
  std::vector<retarget::TrainClip> clips;
  for (const std::string& f : files)
    clips.push_back({fs::path(f).filename().string(), retarget::prepare_clip(model, load_canonical(f, frame), f)});
  return clips;
}

// `seconds` of new motion from each training file alone (GenMM-style, feet locked as `synthesize`
// does), each with its own seed: augmentation that never sees a validation or test file.
std::vector<retarget::TrainClip> synthesised_clips(const retarget::AeModel& model, const std::vector<std::string>& files,
                                                   const std::vector<retarget::TrainClip>& clips, const TrainCommand& o) {
  std::vector<std::string> names;
  for (const retarget::TrainClip& c : clips) names.push_back(c.name);
  const std::vector<std::string> training = retarget::training_files(names, o.train);
  std::vector<retarget::TrainClip> out;
  const auto began = std::chrono::steady_clock::now();
  for (size_t i = 0; i < files.size(); ++i) {
    if (std::find(training.begin(), training.end(), names[i]) == training.end()) continue;
    const motion::Motion exemplar = load_canonical(files[i], o.frame);
    synth::SynthesisOptions options;
    options.seconds = o.synthesize_s;
    options.seed = o.train.seed * 1000003ULL + i;
    options.threads = o.threads;
    std::string why;
    if (!options.Validate(&why)) throw motion::Error("--synthesize " + std::to_string(o.synthesize_s) + ": " + why);
    synth::Synthesis s = synth::synthesize({exemplar}, options);
    synth::lock_feet(s.motion, exemplar, s.contact, o.threads > 0 ? o.threads : 2);
    out.push_back({names[i] + " (synthesised)", retarget::prepare_clip(model, s.motion, files[i] + " (synthesised)"), true});
  }
  std::fprintf(stderr, "train-ae: synthesised %g s from each of the %zu training files in %.1f s\n", o.synthesize_s, out.size(),
               std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count());
  return out;
}

// Each dummy joint hangs from the root and points backward at a tenth of the leg's length, where a
// quadruped's tail is: a bone of its own, so its effector is a point apart from the root.
motion::Motion with_dummy_joints(const motion::Motion& reference, const std::vector<std::string>& names) {
  if (names.empty()) return reference;
  const motion::Roles roles = motion::detect_roles(reference);
  const double leg_m = motion::leg_length(reference.skeleton, roles);
  if (!(leg_m > 0)) throw motion::Error("--dummy: the reference clip has no legs to size a dummy joint by");
  const double yaw = transfer::heading_yaw_rad(reference, roles, motion::forward_kinematics(reference)).front();
  const motion::Vec3 back_world(-std::sin(yaw) * 0.1 * leg_m, 0, -std::cos(yaw) * 0.1 * leg_m);
  const motion::Vec3 back = motion::rotate(motion::conjugate(reference.rotation(0, 0)), back_world);
  motion::Motion m = reference;
  for (const std::string& name : names) m = motion::add_leaf_joint(m, name, 0, back);
  return m;
}

int run_train(TrainCommand& o) {
  retarget::set_cpu_threads(o.threads);
  const std::vector<std::string> files = motion::bvh_files(o.data);
  // The model's skeleton (its rest offsets, heading frame and primal joints) is one file's: the first
  // unless named, so that a set mixing rigs of one topology keeps the rig the model is meant for.
  std::string reference_file = files[0];
  if (!o.reference.empty()) {
    const auto it = std::find_if(files.begin(), files.end(), [&](const std::string& f) { return fs::path(f).filename() == o.reference; });
    if (it == files.end()) throw motion::Error("--reference " + o.reference + ": not one of the training files");
    reference_file = *it;
  }
  const motion::Motion reference = with_dummy_joints(load_canonical(reference_file, o.frame), o.dummies);
  retarget::ModelSpec spec = retarget::spec_for(reference, o.species.empty() ? fs::path(files[0]).parent_path().filename().string() : o.species);
  spec.dummies = o.dummies;
  for (const std::string& name : o.dummies)
    if (std::find(spec.primal.begin(), spec.primal.end(), name) == spec.primal.end()) spec.primal.push_back(name);
  spec.dropped = o.dropped;
  for (const std::string& name : o.not_primal) {
    const auto it = std::find(spec.primal.begin(), spec.primal.end(), name);
    if (it == spec.primal.end()) throw motion::Error("--not-primal " + name + ": not one of the primal joints found");
    spec.primal.erase(it);
  }
  spec.fps = o.fps;
  spec.window_frames = o.window;
  spec.network.kernel = o.kernel;
  spec.network.downsample_levels = o.downsample;
  if (!o.channels.empty()) spec.network.channels = parse_channels(o.channels);
  torch::manual_seed(o.train.seed);
  retarget::AeModel model = retarget::make_model(spec);
  std::vector<retarget::TrainClip> clips = load_clips(model, files, o.frame);
  if (o.synthesize_s > 0) {
    std::vector<retarget::TrainClip> more = synthesised_clips(model, files, clips, o);
    clips.insert(clips.end(), std::make_move_iterator(more.begin()), std::make_move_iterator(more.end()));
  }
  o.train.mirror = !o.no_mirror;
  o.train.checkpoint_path = o.out + ".ckpt";
  o.train.stop = &g_stop;
  if (o.resume && !fs::exists(o.train.checkpoint_path))
    throw motion::Error("--resume: no checkpoint " + o.train.checkpoint_path + " to resume from");

  std::fprintf(stderr, "train-ae: %s, %d joints modelled (%s), %zu files, %d threads\n", spec.species.c_str(),
               static_cast<int>(model.joints.size()), [&] {
                 std::string s;
                 for (int c : model.plan.joint_counts()) s += (s.empty() ? "" : "→") + std::to_string(c);
                 return s;
               }().c_str(), files.size(), torch::get_num_threads());
  const bool tty = isatty(fileno(stderr));
  double last_line = -1e9;
  auto progress = [&](const retarget::TrainProgress& p) {
    if (!tty && p.elapsed_s - last_line < 10) return;
    last_line = p.elapsed_s;
    const int width = 24;
    const int filled = p.batches ? width * p.batch / p.batches : 0;
    std::string bar(filled, '#');
    bar.resize(width, '.');
    char val[48] = "";
    if (p.validation_loss > 0) std::snprintf(val, sizeof val, " val %.4g (%.2f %%)", p.validation_loss, p.validation_mpjpe_percent);
    std::fprintf(stderr, "%sepoch %d/%s [%s] loss %.4g%s  %s elapsed, ETA %s%s", tty ? "\r" : "", p.epoch + 1,
                 p.planned_epochs ? std::to_string(p.planned_epochs).c_str() : "?", bar.c_str(), p.loss, val,
                 minutes_seconds(p.elapsed_s).c_str(), minutes_seconds(p.remaining_s).c_str(), tty ? "   " : "\n");
  };
  void (*previous)(int) = std::signal(SIGINT, on_interrupt);
  const retarget::TrainSummary summary = retarget::train_autoencoder(model, clips, o.train, o.resume, progress);
  std::signal(SIGINT, previous);
  if (tty) std::fprintf(stderr, "\n");
  if (summary.interrupted) {
    std::fprintf(stderr, "train-ae: interrupted; the state is in %s: run the same command with --resume to go on\n",
                 o.train.checkpoint_path.c_str());
    return 130;
  }
  retarget::save_model(o.out, model);
  std::error_code ignored;
  fs::remove(o.train.checkpoint_path, ignored);
  const std::string curve_path = o.curve.empty() ? o.out + ".curve.svg" : o.curve;
  motion::write_file_atomic(curve_path, curve_svg(summary.curve, summary.best_epoch, spec.species + " autoencoder: losses and validation error per epoch"));
  std::fprintf(stderr,
               "train-ae: %d epochs, %lld steps in %s; chose epoch %d (validation MPJPE %.2f %% of height, loss %.4g); "
               "wrote %s and %s\n",
               model.record.epochs, model.record.steps, minutes_seconds(model.record.seconds).c_str(), summary.best_epoch,
               model.record.best_validation_mpjpe_percent, model.record.best_validation_loss, o.out.c_str(), curve_path.c_str());
  for (const auto& [name, e] : summary.test_files) std::printf("test %s\n", error_lines(name, e).c_str());
  std::printf("%s\n", error_lines("test (all files)", summary.test).c_str());
  if (!o.json_path.empty()) {
    json j;
    j["species"] = spec.species;
    j["epochs"] = model.record.epochs;
    j["steps"] = model.record.steps;
    j["seconds"] = model.record.seconds;
    j["best_epoch"] = summary.best_epoch;
    j["train_windows"] = summary.train_windows;
    j["files"] = {{"train", model.record.train_files}, {"validation", model.record.validation_files}, {"test", model.record.test_files}};
    j["test"] = error_json(summary.test);
    json curve = json::array();
    for (const auto& e : summary.curve)
      curve.push_back({{"epoch", e.epoch}, {"steps", e.steps}, {"train_loss", e.train_loss}, {"validation_loss", e.validation_loss},
                       {"validation_mpjpe_percent", e.validation_mpjpe_percent},
                       {"seconds", e.seconds}, {"learning_rate", e.learning_rate}});
    j["curve"] = curve;
    motion::write_file_atomic(o.json_path, j.dump(2) + "\n");
  }
  return kExitOk;
}

}  // namespace

Runner add_train_ae_command(CLI::App& app) {
  auto o = std::make_shared<TrainCommand>();
  CLI::App* cmd = app.add_subcommand("train-ae", "Train a species' skeleton-aware autoencoder on its BVH clips");
  cmd->add_option("--data", o->data, "BVH files or directories of them (one skeleton)")->required();
  cmd->add_option("--out", o->out, "Model file to write (.pmodel); OUT.ckpt holds the checkpoint meanwhile")->required();
  cmd->add_option("--species", o->species, "Name of the species (default: the data folder's name)");
  cmd->add_option("--dummy", o->dummies, "Dummy joints to add under the root, kept as end effectors (a human's 'Tail', so its "
                                         "latent has the dog's size for a shared latent space)");
  cmd->add_option("--reference", o->reference, "The file (by name) whose skeleton the model takes (default: the first)");
  cmd->add_option("--epochs", o->train.epochs, "Epochs to train (0: as many as --minutes allow)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--minutes", o->train.minutes, "Wall-clock budget (0: none)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--batch", o->train.batch, "Windows per step")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--window", o->window, "Frames per training window")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--stride", o->train.stride_frames, "Frames between window starts")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--fps", o->fps, "Frame rate every clip is resampled to")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--lr", o->train.learning_rate, "AdamW learning rate")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--weight-decay", o->train.weight_decay, "AdamW decoupled weight decay")->capture_default_str();
  cmd->add_option("--root-weight", o->train.root_weight, "Weight of the root and travel term")->capture_default_str();
  cmd->add_option("--fk-weight", o->train.fk_weight, "Weight of the FK joint-position term (0: off)")->capture_default_str();
  cmd->add_option("--channels", o->channels, "Channels per joint at each level, e.g. 8,16,32,64 (default min(8·2^level, 64))");
  cmd->add_option("--kernel", o->kernel, "Temporal kernel of the skeletal convolutions (odd)")->capture_default_str();
  cmd->add_option("--downsample", o->downsample, "Levels that halve the frames (the latent's frame rate is fps / 2^this)")
      ->capture_default_str()->check(CLI::Range(0, 4));
  cmd->add_option("--not-primal", o->not_primal, "End effectors to pool away like any joint (a dog's tail, so its latent "
                                                 "has the human's size for a shared latent space)");
  cmd->add_option("--drop", o->dropped, "Joints to leave out of the model, with their subtrees (fingers, toe tips)");
  cmd->add_option("--seed", o->train.seed, "Seed of the split, initialisation and augmentation")->capture_default_str();
  cmd->add_option("--threads", o->threads, "CPU threads (0: all cores)")->capture_default_str();
  cmd->add_option("--curve", o->curve, "SVG of the loss per epoch (default OUT.curve.svg)");
  cmd->add_option("--json", o->json_path, "Write the training summary and test errors as JSON");
  cmd->add_flag("--resume", o->resume, "Go on from OUT.ckpt, left by an interrupted run of the same command");
  cmd->add_option("--validation", o->train.validation_files, "Files (by name) to hold out for choosing the epoch, instead of a random draw");
  cmd->add_option("--test", o->train.test_files, "Files (by name) to hold out for the test report, instead of a random draw");
  cmd->add_option("--input-noise", o->train.input_noise, "Denoising: Gaussian noise (in deviations) on the encoder's input while training")->capture_default_str();
  cmd->add_option("--pose-jitter", o->train.pose_jitter_deg, "Pose augmentation: each training window's joints turned by N(0, this) degrees")->capture_default_str();
  cmd->add_option("--speeds", o->train.speeds, "Time-warp augmentation: speed factors each training clip is also played at")->delimiter(',')->capture_default_str();
  cmd->add_option("--synthesize", o->synthesize_s,
                  "Augmentation: this many seconds of new motion synthesised from each training file alone (as `puppetry "
                  "synthesize`), never from the validation or test files; 0: none")
      ->check(CLI::Range(0.0, 600.0))->capture_default_str();
  cmd->add_flag("--no-mirror", o->no_mirror, "Do not augment by mirroring left and right");
  o->frame.add_to(*cmd);
  return [o]() { return run_train(*o); };
}

Runner add_reconstruct_command(CLI::App& app) {
  auto o = std::make_shared<ReconstructCommand>();
  CLI::App* cmd = app.add_subcommand("reconstruct", "Encode and decode a clip with a species' autoencoder");
  cmd->add_option("--model", o->model, "Model file written by train-ae")->required();
  cmd->add_option("input", o->input, "BVH file of the model's species")->required();
  cmd->add_option("-o,--output", o->output, "Output BVH (metres, Y-up, at the model's frame rate)")->required();
  cmd->add_flag("--no-ik", o->no_ik, "Write the network's output as it is, without pinning the root and end effectors to the input");
  o->frame.add_to(*cmd);
  return [o]() {
    retarget::set_cpu_threads(0);
    const retarget::AeModel model = retarget::load_model(o->model);
    const motion::Motion clip = retarget::prepare_clip(model, load_canonical(o->input, o->frame), o->input);
    motion::Motion decoded = retarget::reconstruct(model, clip, retarget::network_alone());
    const retarget::ReconstructionError network = retarget::reconstruction_error(model, clip, decoded);
    if (!o->no_ik) retarget::pin_inputs(model, clip, decoded);
    motion::write_bvh(decoded, o->output);
    if (o->no_ik)
      std::printf("%s\n", error_line(o->input + " (network alone)", network).c_str());
    else
      std::printf("%s\n  %s\n", error_line(o->input, retarget::reconstruction_error(model, clip, decoded)).c_str(),
                  error_line("network alone", network).c_str());
    return kExitOk;
  };
}

Runner add_eval_ae_command(CLI::App& app) {
  auto o = std::make_shared<EvalCommand>();
  CLI::App* cmd = app.add_subcommand("eval-ae", "Reconstruction errors of a species' autoencoder on clips");
  cmd->add_option("--model", o->model, "Model file written by train-ae")->required();
  cmd->add_option("inputs", o->inputs, "BVH files or directories of the model's species")->required();
  cmd->add_option("--json", o->json_path, "Write the errors as JSON (each joint's too)");
  cmd->add_flag("--joints", o->joints, "Also print each modelled joint's error over all files, worst first");
  o->frame.add_to(*cmd);
  return [o]() {
    retarget::set_cpu_threads(0);
    const retarget::AeModel model = retarget::load_model(o->model);
    std::vector<retarget::ClipErrors> errors;
    json files = json::array();
    for (const std::string& f : motion::bvh_files(o->inputs)) {
      const motion::Motion clip = retarget::prepare_clip(model, load_canonical(f, o->frame), f);
      const retarget::ClipErrors e = retarget::clip_errors(model, clip);
      const std::string name = fs::path(f).filename().string();
      const auto& r = model.record;
      const char* role = std::find(r.test_files.begin(), r.test_files.end(), name) != r.test_files.end() ? "test"
                         : std::find(r.validation_files.begin(), r.validation_files.end(), name) != r.validation_files.end()
                             ? "validation"
                         : std::find(r.train_files.begin(), r.train_files.end(), name) != r.train_files.end() ? "train"
                                                                                                               : "unseen";
      std::printf("%s\n", error_lines(f + " [" + role + "]", e).c_str());
      json j = error_json(e);
      j["joints_cm"] = joint_errors_json(model, e.pinned);
      j["network"]["joints_cm"] = joint_errors_json(model, e.network);
      j["file"] = f;
      j["split"] = role;
      files.push_back(j);
      errors.push_back(e);
    }
    const retarget::ClipErrors all = retarget::mean_error(errors);
    std::printf("%s\n", error_lines("all files", all).c_str());
    if (o->joints) {
      const std::vector<double>& pinned = all.pinned.joint_m;
      std::vector<size_t> order(pinned.size());
      for (size_t k = 0; k < order.size(); ++k) order[k] = k;
      std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return pinned[a] > pinned[b]; });
      std::printf("  %-24s %18s %18s\n", "joint", "pinned", "network alone");
      for (size_t k : order)
        std::printf("  %-24s %6.2f cm (%.2f %%) %6.2f cm (%.2f %%)\n", model.spec.skeleton.joints[model.joints[k]].name.c_str(),
                    pinned[k] * 100, all.pinned.percent(pinned[k]), all.network.joint_m[k] * 100,
                    all.network.percent(all.network.joint_m[k]));
    }
    if (!o->json_path.empty()) {
      json j{{"model", o->model}, {"species", model.spec.species}, {"files", files}, {"all", error_json(all)}};
      j["all"]["joints_cm"] = joint_errors_json(model, all.pinned);
      j["all"]["network"]["joints_cm"] = joint_errors_json(model, all.network);
      motion::write_file_atomic(o->json_path, j.dump(2) + "\n");
    }
    return kExitOk;
  };
}

}  // namespace puppetry::app
