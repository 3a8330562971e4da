// puppetry train-transfer: a latent transfer model between two species' autoencoders, trained on
// procedural pairs in step; and the neural retargeting methods it makes, registered for
// `retarget` and `eval-retarget` in this (libtorch) binary.
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>

#include "commands.h"
#include "motion/error.h"
#include "retarget/cpu.h"
#include "motion/bvh.h"
#include "motion/file_io.h"
#include "retarget/neural_retarget.h"
#include "retarget/stream.h"
#include "transfer/retarget.h"
#include "transfer/source.h"

namespace puppetry::app {

namespace {

namespace fs = std::filesystem;

std::atomic<bool> g_stop{false};
extern "C" void on_transfer_interrupt(int) { g_stop.store(true); }

struct TransferCommand {
  std::string models, from = "human", to = "dog", method = "lst", source_model, target_model;
  std::vector<std::string> real;  // real clips of the source species (files or folders)
  FrameOptions frame;             // how they are read
  retarget::TransferTrainOptions train;
  int threads = 0;
  bool resume = false;
};

// What each method is: the thesis's FNN, full LST, and LST without one of its parts.
void configure(const std::string& method, retarget::TransferSpec& spec, retarget::TransferTrainOptions& train, bool* aligned) {
  *aligned = true;
  const auto latent_only = [&] { train.motion_weight = train.fk_weight = train.contact_weight = 0; };
  if (method == "lst") return;
  if (method == "fnn") {
    spec.network.kernel = 1, spec.network.layers = 1, spec.network.conditioned = false;
    *aligned = false;
    latent_only();
  } else if (method == "lst-unaligned") {
    *aligned = false;
  } else if (method == "lst-nocontext") {
    spec.network.kernel = 1;
  } else if (method == "lst-latent") {
    latent_only();
  } else if (method == "lst-nophase") {
    spec.network.conditioned = false;
  } else if (method == "sls" || method == "sls-dummy") {
    // One method, two ways to match the latents' sizes (the names keep both side by side): sls by
    // joint removal (the dog's tail pooled away), sls-dummy by a dummy joint (a tail added to the human).
    spec.shared = true;
    if (spec.source_channels != spec.target_channels || spec.time_ratio != 1)
      throw motion::Error("--method " + method + ": the autoencoders' latents differ in size (" + std::to_string(spec.source_channels) +
                          " and " + std::to_string(spec.target_channels) + " channels): give them as many primal joints (train-ae "
                          "--not-primal Tail1 for the dog, or --dummy Tail for the human) with --source-model/--target-model");
    // Fine-tuning trained autoencoders: a tenth of the map's rate, so they keep what they know.
    if (!train.learning_rate_given) train.learning_rate = 1e-4;
  } else {
    std::string list;
    for (const std::string& n : transfer::neural_method_names()) list += (list.empty() ? "" : ", ") + n;
    throw motion::Error("--method: '" + method + "' is not a neural method (" + list + ")");
  }
}

// Every species' transfer goes to and from the human: dog -> hexapod is dog -> human -> hexapod.
constexpr char kHub[] = "human";

// The species a body stands for, by its feet: the autoencoders are the built-in creatures'.
std::string species_of(const transfer::Body& body) {
  switch (body.roles.feet().size()) {
    case 2: return "human";
    case 4: return "dog";
    case 6: return "hexapod";
    default: throw motion::Error(body.name + ": no neural model for a creature with " + std::to_string(body.roles.feet().size()) + " feet");
  }
}

std::string minutes_seconds(double s) {
  const int total = static_cast<int>(std::lround(std::max(0.0, s)));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%dm%02ds", total / 60, total % 60);
  return buf;
}

int run_train_transfer(TransferCommand& o) {
  retarget::set_cpu_threads(o.threads);
  const fs::path dir(o.models);
  retarget::AeModel source = retarget::load_model(o.source_model.empty() ? (dir / (o.from + ".pmodel")).string() : o.source_model);
  retarget::AeModel target = retarget::load_model(o.target_model.empty() ? (dir / (o.to + ".pmodel")).string() : o.target_model);
  retarget::TransferSpec spec = retarget::transfer_spec(source, target, o.from, o.to);
  spec.method = o.method;
  bool aligned = true;
  configure(o.method, spec, o.train, &aligned);
  spec.aligned = aligned;
  const std::string out = retarget::transfer_model_path(o.models, o.method, o.from, o.to);
  fs::create_directories(fs::path(out).parent_path());
  o.train.checkpoint_path = out + ".ckpt";
  o.train.stop = &g_stop;
  if (o.resume && !fs::exists(o.train.checkpoint_path))
    throw motion::Error("--resume: no checkpoint " + o.train.checkpoint_path + " to resume from");
  retarget::ProceduralPairOptions po;
  po.fps = source.spec.fps;
  po.aligned = aligned;
  // The real clips first: a wrong one is refused before the pairs are made.
  std::vector<retarget::PairedClip> real;
  for (const std::string& file : motion::bvh_files(o.real)) {
    const transfer::Source s = transfer::prepare_source(load_canonical(file, o.frame), file);
    if (species_of(s.body) != o.from) throw motion::Error("--real " + file + ": a " + species_of(s.body) + ", not a " + o.from);
    try {
      real.push_back(retarget::real_pair(fs::path(file).stem().string(), s.motion, s.body, source, o.from, o.to));
    } catch (const motion::Error& e) {
      throw motion::Error("--real " + file + ": " + e.what());
    }
    if (real.back().source.frame_count() < target.spec.window_frames)
      throw motion::Error("--real " + file + ": " + std::to_string(real.back().source.frame_count()) + " frames at the models' pace, under one " +
                          std::to_string(target.spec.window_frames) + "-frame window");
  }
  retarget::TransferModel reverse;
  if (o.train.cycle_weight > 0) {
    if (real.empty()) throw motion::Error("--cycle-weight: the cycle runs on real clips; give them with --real");
    const std::string back = retarget::transfer_model_path(o.models, o.method, o.to, o.from);
    if (!fs::exists(back)) throw motion::Error("--cycle-weight: no map back " + back + " (train " + o.to + " -> " + o.from + " first)");
    reverse = retarget::load_transfer_model(back);
    retarget::check_transfer_fits(reverse, target, source, back);
    o.train.reverse = &reverse;
  }
  std::vector<retarget::PairedClip> pairs = retarget::procedural_pairs(models::load_creature(o.from), models::load_creature(o.to), po);
  const size_t procedural = pairs.size();
  pairs.insert(pairs.end(), std::make_move_iterator(real.begin()), std::make_move_iterator(real.end()));
  torch::manual_seed(o.train.seed);
  retarget::TransferModel model = retarget::make_transfer_model(spec);
  std::fprintf(stderr, "train-transfer: %s, %s -> %s, %zu procedural pairs%s, %zu real clips, %d threads\n", o.method.c_str(), o.from.c_str(),
               o.to.c_str(), procedural, aligned ? " in step" : " not in step (independent clips)", pairs.size() - procedural,
               torch::get_num_threads());
  const bool tty = isatty(fileno(stderr));
  double last_line = -1e9;
  auto progress = [&](const retarget::TransferProgress& p) {
    if (!tty && p.elapsed_s - last_line < 10) return;
    last_line = p.elapsed_s;
    char val[48] = "";
    if (p.validation_mpjpe_percent > 0) std::snprintf(val, sizeof val, " val MPJPE %.2f %%", p.validation_mpjpe_percent);
    std::fprintf(stderr, "%sepoch %d/%s batch %d/%d loss %.4g%s  %s elapsed, ETA %s%s", tty ? "\r" : "", p.epoch + 1,
                 p.planned_epochs ? std::to_string(p.planned_epochs).c_str() : "?", p.batch, p.batches, p.loss, val,
                 minutes_seconds(p.elapsed_s).c_str(), minutes_seconds(p.remaining_s).c_str(), tty ? "   " : "\n");
  };
  void (*previous)(int) = std::signal(SIGINT, on_transfer_interrupt);
  const retarget::TransferSummary summary = retarget::train_transfer(model, source, target, pairs, o.train, o.resume, progress);
  std::signal(SIGINT, previous);
  if (tty) std::fprintf(stderr, "\n");
  if (pairs.size() > procedural)
    std::fprintf(stderr, "train-transfer: %d windows of the real clips trained on\n", summary.real_windows);
  if (summary.interrupted) {
    std::fprintf(stderr, "train-transfer: interrupted; the state is in %s: run the same command with --resume to go on\n",
                 o.train.checkpoint_path.c_str());
    return 130;
  }
  retarget::save_transfer_model(out, model);
  if (spec.shared) {
    // The shared space's own autoencoders, and its record for the way back (the same networks).
    retarget::save_model((fs::path(out).parent_path() / (o.from + ".pmodel")).string(), source);
    retarget::save_model((fs::path(out).parent_path() / (o.to + ".pmodel")).string(), target);
    retarget::TransferModel back = model;
    std::swap(back.spec.source_species, back.spec.target_species);
    std::swap(back.spec.source_creature, back.spec.target_creature);
    std::swap(back.spec.source_channels, back.spec.target_channels);
    retarget::save_transfer_model(retarget::transfer_model_path(o.models, o.method, o.to, o.from), back);
  }
  std::error_code ignored;
  fs::remove(o.train.checkpoint_path, ignored);
  std::printf("train-transfer: %s %s -> %s: %d epochs, %lld steps in %s over %d windows; chose epoch %d (held-out pairs' "
              "decoded MPJPE %.2f %% of height); wrote %s\n",
              o.method.c_str(), o.from.c_str(), o.to.c_str(), model.record.epochs, model.record.steps,
              minutes_seconds(model.record.seconds).c_str(), summary.train_windows, summary.best_epoch,
              model.record.best_validation_mpjpe_percent, out.c_str());
  return kExitOk;
}

}  // namespace

Runner add_train_transfer_command(CLI::App& app) {
  auto o = std::make_shared<TransferCommand>();
  CLI::App* cmd = app.add_subcommand("train-transfer", "Train a latent transfer model between two species' autoencoders");
  cmd->add_option("--models", o->models, "Models folder: FROM.pmodel and TO.pmodel in, METHOD/FROM-TO.map out")->required();
  cmd->add_option("--from", o->from, "Source creature (built-in)")->capture_default_str();
  cmd->add_option("--to", o->to, "Target creature (built-in)")->capture_default_str();
  cmd->add_option("--method", o->method, "lst (full), sls or sls-dummy (shared latent space: sizes matched by joint removal or a dummy joint), fnn (the thesis's), or an ablation: lst-unaligned, lst-nocontext, lst-latent, lst-nophase")
      ->capture_default_str();
  cmd->add_option("--source-model", o->source_model, "The source's autoencoder (default MODELS/FROM.pmodel)");
  cmd->add_option("--target-model", o->target_model, "The target's autoencoder (default MODELS/TO.pmodel)");
  cmd->add_option("--real", o->real,
                  "Real clips of the source species (BVH files or folders) trained on beside the pairs: their kinematic carry onto "
                  "the target gives the footfalls and the root's travel, never the poses");
  cmd->add_option("--real-weight", o->train.real_weight, "Weight of the real clips' windows")->capture_default_str();
  cmd->add_option("--cycle-weight", o->train.cycle_weight,
                  "Weight of the cycle on the real clips: there and back through METHOD/TO-FROM.map (frozen), against the source's latent")
      ->capture_default_str();
  o->frame.add_to(*cmd);
  cmd->add_option("--epochs", o->train.epochs, "Epochs (0: as many as --minutes allow)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--minutes", o->train.minutes, "Wall-clock budget (0: none)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--batch", o->train.batch, "Windows per step")->capture_default_str();
  cmd->add_option("--lr", o->train.learning_rate, "AdamW learning rate (sls: 1e-4)")->capture_default_str()
      ->each([o](const std::string&) { o->train.learning_rate_given = true; });
  cmd->add_option("--seed", o->train.seed, "Seed of the initialisation and the order")->capture_default_str();
  cmd->add_option("--threads", o->threads, "CPU threads (0: all cores)")->capture_default_str();
  cmd->add_flag("--resume", o->resume, "Go on from the checkpoint an interrupted run of the same command left");
  return [o]() { return run_train_transfer(*o); };
}

int run_stream(const StreamRequest& r) {
  retarget::set_cpu_threads(1);
  std::istream* in = &std::cin;
  std::ifstream file;
  if (r.input != "-") {
    file.open(r.input);
    if (!file) throw motion::Error(r.input + ": cannot read");
    in = &file;
  }
  const std::string name = r.input == "-" ? "<stdin>" : r.input;
  // The header, up to its frame time; each MOTION line after it is parsed beneath the header.
  std::string header, line;
  int line_number = 0;
  double frame_time_s = 0;
  while (std::getline(*in, line)) {
    ++line_number;
    if (line.rfind("Frames:", 0) == 0) continue;
    if (line.rfind("Frame Time:", 0) == 0) {
      char* end = nullptr;
      frame_time_s = std::strtod(line.c_str() + 11, &end);
      break;
    }
    header += line + "\n";
  }
  if (!(frame_time_s > 0)) throw motion::Error(name + ": no BVH header ending in a positive 'Frame Time:' before the frames");
  char timing[64];
  std::snprintf(timing, sizeof timing, "Frames: 1\nFrame Time: %.9g\n", frame_time_s);
  const std::string prefix = header + timing;
  const motion::Skeleton skeleton = motion::parse_bvh(header + "Frames: 0\nFrame Time: 1\n", name).skeleton;
  const transfer::Body target = transfer::load_body(r.target);
  const std::string from = species_of(transfer::body_of_clip(motion::rest_motion(skeleton, 2, frame_time_s),
                                                              motion::detect_roles(motion::rest_motion(skeleton, 2, frame_time_s)), name));
  const retarget::NeuralModels models = retarget::load_neural_models(r.options.models, r.options.method, from, species_of(target));
  retarget::StreamRetargeter stream(models, skeleton, frame_time_s, r.options);
  // A file grows beside its name and is renamed whole at the end, its frame count filled in; on
  // stdout the count is not known while it streams (0).
  const bool to_file = r.output != "-";
  const std::string partial = r.output + ".partial";
  std::FILE* out = to_file ? std::fopen(partial.c_str(), "w") : stdout;
  if (!out) throw motion::Error(r.output + ": cannot write");
  const auto abandon = [&] {
    if (to_file) std::fclose(out), std::remove(partial.c_str());
  };
  std::string head = motion::format_bvh(retarget::without_dummies(models.target, motion::rest_motion(models.target.spec.skeleton, 1, stream.frame_time_s())));
  head = head.substr(0, head.find("Frames:")) + "Frames: ";
  const long count_at = static_cast<long>(head.size());
  std::fprintf(out, "%s%-12d\nFrame Time: %.9g\n", head.c_str(), 0, stream.frame_time_s());
  std::fflush(out);
  std::fprintf(stderr, "stream: %s -> %s (%s); output at %.0f fps, at most %d frames (%.2f s) behind its paced source\n", from.c_str(),
               target.name.c_str(), r.options.method.c_str(), 1 / stream.frame_time_s(), stream.latency_frames(),
               stream.latency_frames() * stream.frame_time_s());
  long long frames_out = 0;
  const auto write = [&](const std::vector<motion::Motion>& frames) {
    for (const motion::Motion& m : frames) {
      const std::string text = motion::format_bvh(m);
      const size_t last = text.rfind('\n', text.size() - 2);
      std::fputs(text.c_str() + last + 1, out);
      ++frames_out;
    }
    std::fflush(out);
  };
  try {
    while (std::getline(*in, line)) {
      ++line_number;
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      motion::Motion frame;
      try {
        frame = motion::parse_bvh(prefix + line + "\n", name + " (frame line " + std::to_string(line_number) + ")");
      } catch (const motion::Error& e) {
        throw motion::Error(name + ":" + std::to_string(line_number) + ": not a frame of the header's skeleton (" + e.what() + ")");
      }
      write(stream.push(frame));
    }
    write(stream.flush());  // the frames still in the window, the last source frame held
  } catch (...) {
    abandon();
    throw;
  }
  if (to_file) {
    const bool ok = std::fseek(out, count_at, SEEK_SET) == 0 && std::fprintf(out, "%-12lld", frames_out) == 12;
    if (std::fclose(out) != 0 || !ok || std::rename(partial.c_str(), r.output.c_str()) != 0) {
      std::remove(partial.c_str());
      throw motion::Error(r.output + ": cannot write");
    }
  }
  std::fprintf(stderr, "stream: %lld frames out\n", frames_out);
  return kExitOk;
}

void register_neural_methods() {
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const retarget::NeuralModels>> cache;
  auto models_for = [](const std::string& dir, const std::string& method, const std::string& from, const std::string& to) {
    const std::lock_guard<std::mutex> lock(mutex);
    auto& slot = cache[dir + "|" + method + "|" + from + "|" + to];
    if (!slot) slot = std::make_shared<const retarget::NeuralModels>(retarget::load_neural_models(dir, method, from, to));
    return slot;
  };
  for (const std::string& name : transfer::neural_method_names()) {
    transfer::register_method(name, [name, models_for](const motion::Motion& source, const transfer::Body& sb, const transfer::Body& tb,
                                                       const transfer::Correspondence&, const transfer::RetargetOptions& o) {
      const std::string from = species_of(sb), to = species_of(tb);
      if (tb.name != to) throw motion::Error(tb.name + ": the neural methods retarget onto the built-in creatures (human, dog, hexapod)");
      if (from == kHub || to == kHub) return retarget::retarget_neural(source, sb, *models_for(o.models, name, from, to), o);
      // Through the hub: onto the human, then from the human's clip onto the target.
      const transfer::RetargetResult half = retarget::retarget_neural(source, sb, *models_for(o.models, name, from, kHub), o);
      transfer::RetargetResult whole =
          retarget::retarget_neural(half.motion, transfer::load_body(kHub), *models_for(o.models, name, kHub, to), o);
      whole.summary.length_scale = tb.leg_length_m / sb.leg_length_m;
      whole.summary.time_scale = std::sqrt(whole.summary.length_scale);
      whole.summary.source_froude = half.summary.source_froude;
      whole.summary.method = name + " (" + from + " -> " + kHub + " -> " + to + ")";
      return whole;
    });
  }
}

}  // namespace puppetry::app
