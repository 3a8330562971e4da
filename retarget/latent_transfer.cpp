#include "retarget/latent_transfer.h"

#include <chrono>
#include <nlohmann/json.hpp>

#include "motion/contacts.h"
#include "motion/error.h"
#include "retarget/adamw.h"
#include "retarget/evaluate.h"
#include "retarget/features.h"
#include "retarget/schedule.h"
#include "retarget/tensor_file.h"
#include "transfer/body.h"

namespace puppetry::retarget {

namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

constexpr char kMagic[] = "PUPPETRY-LT\n";
constexpr char kKind[] = "latent transfer model";

json spec_json(const TransferSpec& s) {
  return {{"method", s.method},
          {"source_species", s.source_species},
          {"target_species", s.target_species},
          {"source_creature", s.source_creature},
          {"target_creature", s.target_creature},
          {"hidden", s.network.hidden},
          {"layers", s.network.layers},
          {"kernel", s.network.kernel},
          {"conditioned", s.network.conditioned},
          {"aligned", s.aligned},
          {"shared", s.shared},
          {"source_channels", s.source_channels},
          {"target_channels", s.target_channels},
          {"frames_per_latent", s.frames_per_latent},
          {"time_ratio", s.time_ratio}};
}

TransferSpec spec_from_json(const json& j) {
  TransferSpec s;
  s.method = j.at("method").get<std::string>();
  s.source_species = j.at("source_species").get<std::string>();
  s.target_species = j.at("target_species").get<std::string>();
  s.source_creature = j.at("source_creature").get<std::string>();
  s.target_creature = j.at("target_creature").get<std::string>();
  s.network.hidden = j.at("hidden").get<int>();
  s.network.layers = j.at("layers").get<int>();
  s.network.kernel = j.at("kernel").get<int>();
  s.network.conditioned = j.at("conditioned").get<bool>();
  s.aligned = j.at("aligned").get<bool>();
  s.shared = j.value("shared", false);
  s.source_channels = j.at("source_channels").get<int>();
  s.target_channels = j.at("target_channels").get<int>();
  s.frames_per_latent = j.at("frames_per_latent").get<int>();
  s.time_ratio = j.value("time_ratio", 1);
  return s;
}

json record_json(const TransferRecord& r) {
  return {{"steps", r.steps}, {"epochs", r.epochs}, {"best_epoch", r.best_epoch}, {"pairs", r.pairs},
          {"validation_pairs", r.validation_pairs}, {"seconds", r.seconds},
          {"best_validation_mpjpe_percent", r.best_validation_mpjpe_percent}, {"seed", r.seed}, {"losses", r.losses},
          {"real_clips", r.real_clips}};
}

TransferRecord record_from_json(const json& j) {
  TransferRecord r;
  r.steps = j.at("steps").get<long long>();
  r.epochs = j.at("epochs").get<int>();
  r.best_epoch = j.at("best_epoch").get<int>();
  r.pairs = j.at("pairs").get<int>();
  r.validation_pairs = j.at("validation_pairs").get<int>();
  r.seconds = j.at("seconds").get<double>();
  r.best_validation_mpjpe_percent = j.at("best_validation_mpjpe_percent").get<double>();
  r.seed = j.at("seed").get<unsigned long long>();
  r.losses = j.at("losses").get<std::string>();
  r.real_clips = j.value("real_clips", 0);
  return r;
}

std::map<std::string, torch::Tensor> own_tensors(const TransferModel& m) {
  std::map<std::string, torch::Tensor> own;
  for (const auto& p : m.net->named_parameters()) own[p.key()] = p.value();
  for (const auto& b : m.net->named_buffers()) own[b.key()] = b.value();
  return own;
}

// The latent of raw feature windows [B, C, W] through a frozen autoencoder's encoder.
torch::Tensor encode(const AeModel& ae, const torch::Tensor& raw) { return ae.net->encode(ae.net->primal_of(ae.net->normalise(raw))); }


}  // namespace

TransferSpec transfer_spec(const AeModel& source, const AeModel& target, const std::string& source_creature,
                           const std::string& target_creature) {
  TransferSpec s;
  s.source_species = source.spec.species, s.target_species = target.spec.species;
  s.source_creature = source_creature, s.target_creature = target_creature;
  s.source_channels = static_cast<int>(source.plan.levels.back().joint_count() + 1) * source.net->latent_channels();
  s.target_channels = static_cast<int>(target.plan.levels.back().joint_count() + 1) * target.net->latent_channels();
  s.frames_per_latent = source.net->frame_multiple();
  const int target_step = target.net->frame_multiple();
  if (source.spec.fps != target.spec.fps || source.spec.window_frames != target.spec.window_frames || s.frames_per_latent % target_step != 0)
    throw motion::Error("train-transfer: the two autoencoders differ in frame rate or window, or the target's latent steps less often "
                        "than the source's");
  s.time_ratio = s.frames_per_latent / target_step;
  return s;
}

TransferModel make_transfer_model(const TransferSpec& spec) {
  TransferModel m;
  m.spec = spec;
  m.net = LatentMap(spec.source_channels, spec.target_channels, spec.frames_per_latent, spec.network, spec.time_ratio);
  return m;
}

void save_transfer_model(const std::string& path, const TransferModel& model, const CheckpointState* checkpoint) {
  TensorFile file;
  for (const auto& [name, t] : own_tensors(model)) file.tensors.emplace_back(name, t);
  if (checkpoint)
    for (const auto& [name, t] : checkpoint->tensors) file.tensors.emplace_back("checkpoint/" + name, t);
  json header = {{"spec", spec_json(model.spec)}, {"training", record_json(model.record)}};
  if (checkpoint) header["checkpoint"] = json::parse(checkpoint->json);
  file.header_json = header.dump();
  write_tensor_file(path, kMagic, kTransferFileVersion, file);
}

TransferModel load_transfer_model(const std::string& path, CheckpointState* checkpoint) {
  const TensorFile file = read_tensor_file(path, kMagic, kTransferFileVersion, kKind);
  TransferModel m;
  try {
    const json header = json::parse(file.header_json);
    m = make_transfer_model(spec_from_json(header.at("spec")));
    m.record = record_from_json(header.at("training"));
    if (checkpoint && header.contains("checkpoint")) checkpoint->json = header.at("checkpoint").dump();
  } catch (const json::exception& e) {
    throw motion::Error(path + ": bad " + std::string(kKind) + " header: " + e.what());
  }
  std::map<std::string, torch::Tensor> own = own_tensors(m);
  load_tensors(own, file, path, checkpoint ? &checkpoint->tensors : nullptr);
  return m;
}

void check_transfer_fits(const TransferModel& model, const AeModel& source, const AeModel& target, const std::string& path) {
  const TransferSpec& s = model.spec;
  if (s.source_species != source.spec.species || s.target_species != target.spec.species)
    throw motion::Error(path + ": maps " + s.source_species + " to " + s.target_species + ", not " + source.spec.species + " to " +
                        target.spec.species);
  const TransferSpec here = transfer_spec(source, target, s.source_creature, s.target_creature);
  if (here.source_channels != s.source_channels || here.target_channels != s.target_channels)
    throw motion::Error(path + ": its latent sizes (" + std::to_string(s.source_channels) + " → " + std::to_string(s.target_channels) +
                        ") do not fit these autoencoders (" + std::to_string(here.source_channels) + " → " +
                        std::to_string(here.target_channels) + "): retrained autoencoders need the transfer retrained");
}

void TransferTrainOptions::validate() const {
  if (batch < 1 || stride_frames < 1) throw motion::Error("train-transfer: --batch and --stride must be positive");
  if (epochs < 0 || minutes < 0 || (epochs == 0 && minutes == 0)) throw motion::Error("train-transfer: give a number of epochs or minutes");
  if (!(learning_rate > 0)) throw motion::Error("train-transfer: --lr must be positive");
  for (double w : {latent_weight, motion_weight, root_weight, fk_weight, contact_weight, weight_decay})
    if (!(w >= 0)) throw motion::Error("train-transfer: loss weights and weight decay must not be negative");
  if (latent_weight + motion_weight + fk_weight + contact_weight <= 0) throw motion::Error("train-transfer: every loss is off");
  if (!(real_weight >= 0)) throw motion::Error("train-transfer: --real-weight must not be negative");
  if (!(cycle_weight >= 0)) throw motion::Error("train-transfer: --cycle-weight must not be negative");
  if (cycle_weight > 0 && !reverse) throw motion::Error("train-transfer: --cycle-weight needs the map back (the target's to the source's)");
}

namespace {

// One species' side of training: its autoencoder, what the loss needs of its skeleton.
struct Side {
  AeModel* ae = nullptr;
  std::vector<int> feet, parents;  // feet as the modelled (level-0) joints
  torch::Tensor root_channels;
  double height_m = 0;
  transfer::Body body;
};

Side side_of(AeModel& ae, const std::string& creature) {
  Side s;
  s.ae = &ae;
  s.body = transfer::load_body(creature);
  for (int foot : s.body.roles.feet()) {
    const auto it = std::find(ae.joints.begin(), ae.joints.end(), foot);
    if (it != ae.joints.end()) s.feet.push_back(static_cast<int>(it - ae.joints.begin()));
  }
  s.parents = ae.plan.levels[0].parents;
  const int nodes = static_cast<int>(ae.joints.size()) + 1;
  std::vector<int64_t> root;
  for (int node : {0, nodes - 1})
    for (int c = 0; c < kDualQuatChannels; ++c) root.push_back(static_cast<int64_t>(node) * kDualQuatChannels + c);
  s.root_channels = torch::tensor(root, torch::kLong);
  return s;
}

// One training window of one side: raw features, offsets, contacts, and (for the map) its latent.
struct SideWindow {
  torch::Tensor features, offsets, contact, latent;  // [C0, W], [(J + 1) × 3], [feet, W], [C, L]
};

struct WindowData {
  SideWindow source, target;
  torch::Tensor condition;  // [Cc, L]
  bool real = false;        // of a real clip (PairedClip::real): its target's contacts and root only
  torch::Tensor target_condition;  // a real window's, for the cycle back: its carry's phase and Froude number
};

class TransferTrainer {
 public:
  // `source` and `target` are trained too when the model is a shared latent space (method "sls").
  TransferTrainer(TransferModel& model, AeModel& source, AeModel& target, const std::vector<PairedClip>& pairs,
                  const TransferTrainOptions& o)
      : model_(model), shared_(model.spec.shared), o_(o), adam_(trainable(model, source, target)) {
    o.validate();
    if (pairs.size() < 2) throw motion::Error("train-transfer: needs at least 2 pairs (one is held out)");
    window_ = target.spec.window_frames;
    if (o.stride_frames % model.spec.frames_per_latent != 0)
      throw motion::Error("train-transfer: --stride must be a multiple of " + std::to_string(model.spec.frames_per_latent) +
                          " frames, the latent step");
    source_ = side_of(source, model.spec.source_creature), target_ = side_of(target, model.spec.target_creature);
    for (AeModel* ae : {&source, &target})
      for (auto& p : ae->net->parameters()) p.set_requires_grad(shared_);
    if (o.reverse) {
      const TransferSpec& r = o.reverse->spec;
      if (r.source_species != model.spec.target_species || r.target_species != model.spec.source_species ||
          r.source_channels != model.spec.target_channels || r.target_channels != model.spec.source_channels || r.shared)
        throw motion::Error("train-transfer: the map back is " + r.source_species + " to " + r.target_species + ", not " +
                            model.spec.target_species + " to " + model.spec.source_species + " at these latents' sizes");
      for (auto& p : o.reverse->net->parameters()) p.set_requires_grad(false);  // frozen: only the map trained moves
    }
    torch::NoGradGuard no_grad;
    // The procedural pairs: every seventh held out to choose the epoch by. Real clips are all
    // trained on (their targets are no truth to choose by); held-out real files are the caller's.
    int procedural = 0, procedural_trained = 0;
    for (const PairedClip& pair : pairs) {
      const bool held_out = !pair.real && procedural++ % 7 == 3;
      (held_out ? validation_ : train_).push_back({});
      add_windows(pair, held_out ? validation_.back() : train_.back(), held_out);
      if (held_out || pair.real) continue;
      target_.height_m += body_height_m(pair.target), source_.height_m += body_height_m(pair.source), ++procedural_trained;
    }
    if (procedural_trained == 0 || validation_.empty()) throw motion::Error("train-transfer: needs at least 2 procedural pairs (one is held out)");
    if (shared_ && procedural != static_cast<int>(pairs.size())) throw motion::Error("train-transfer: a shared latent space trains on procedural pairs only");
    for (Side* side : {&source_, &target_}) side->height_m /= procedural_trained;
    model_.record.pairs = static_cast<int>(train_.size()), model_.record.validation_pairs = static_cast<int>(validation_.size());
    model_.record.real_clips = static_cast<int>(pairs.size()) - procedural;
  }

  ~TransferTrainer() {
    for (Side* side : {&source_, &target_})
      if (side->ae)
        for (auto& p : side->ae->net->parameters()) p.set_requires_grad(true);
    if (o_.reverse)
      for (auto& p : o_.reverse->net->parameters()) p.set_requires_grad(true);
  }

  TransferSummary run(bool resume, const std::function<void(const TransferProgress&)>& progress) {
    TransferSummary summary;
    std::vector<const WindowData*> windows;
    for (const auto& clip : train_)
      for (const WindowData& w : clip) windows.push_back(&w);
    if (windows.empty()) throw motion::Error("train-transfer: the pairs are shorter than a window");
    summary.train_windows = static_cast<int>(windows.size());
    for (const WindowData* w : windows) summary.real_windows += w->real;
    if (resume) restore(); else start(windows);
    summary.resumed = resume;
    const int batch = std::min<int>(o_.batch, static_cast<int>(windows.size()));
    const int batches = static_cast<int>(windows.size()) / batch;
    const Clock::time_point began = Clock::now();
    auto elapsed = [&] { return elapsed_before_ + std::chrono::duration<double>(Clock::now() - began).count(); };
    Clock::time_point last_checkpoint = Clock::now();
    while (!finished(elapsed()) && !stopped()) {
      std::mt19937_64 order_rng = rng_for(o_.seed, epoch_, -1);
      std::vector<const WindowData*> order = windows;
      std::shuffle(order.begin(), order.end(), order_rng);
      const Clock::time_point epoch_began = Clock::now();
      for (; batch_ < batches; ++batch_) {
        if (stopped() || out_of_time(elapsed())) break;
        adam_.zero_grad();
        const torch::Tensor loss = loss_of(std::vector<const WindowData*>(order.begin() + batch_ * batch, order.begin() + (batch_ + 1) * batch));
        loss.backward();
        const double lr = cosine_rate(o_.learning_rate, o_.final_learning_rate_fraction,
                                      run_progress(o_.epochs, o_.minutes, epoch_, batch_, batches, elapsed()));
        adam_.step(lr, o_.weight_decay);
        epoch_loss_ += loss.item<double>();
        ++epoch_batches_;
        if (progress) {
          TransferProgress p{epoch_, planned_epochs_, batch_ + 1, batches, epoch_loss_ / epoch_batches_,
                             curve_.empty() ? 0 : curve_.back().validation_mpjpe_percent, elapsed(), 0};
          const double per_batch = std::chrono::duration<double>(Clock::now() - epoch_began).count() / (batch_ + 1);
          p.remaining_s = planned_epochs_ > 0 ? per_batch * ((planned_epochs_ - epoch_) * batches - batch_ - 1) : o_.minutes * 60 - elapsed();
          if (o_.minutes > 0) p.remaining_s = std::min(p.remaining_s, o_.minutes * 60 - elapsed());
          progress(p);
        }
      }
      if (batch_ < batches) break;
      TransferEpoch log{epoch_ + 1, epoch_loss_ / std::max(1, epoch_batches_), validation_mpjpe_percent(), elapsed()};
      curve_.push_back(log);
      if (best_epoch_ == 0 || log.validation_mpjpe_percent < best_validation_) {
        best_epoch_ = log.epoch, best_validation_ = log.validation_mpjpe_percent;
        for (const auto& p : params_) best_[p.key()] = p.value().detach().clone();
      }
      if (o_.minutes > 0) {
        const double epoch_s = std::chrono::duration<double>(Clock::now() - epoch_began).count();
        int planned = std::max(epoch_ + 2, epoch_ + 1 + static_cast<int>(std::max(0.0, o_.minutes * 60 - elapsed()) / std::max(epoch_s, 1e-3)));
        if (o_.epochs > 0) planned = std::min(planned, o_.epochs);
        planned_epochs_ = planned;
      }
      ++epoch_, batch_ = 0, epoch_loss_ = 0, epoch_batches_ = 0;
      if (!o_.checkpoint_path.empty() && std::chrono::duration<double>(Clock::now() - last_checkpoint).count() > 30) {
        checkpoint(elapsed());
        last_checkpoint = Clock::now();
      }
    }
    summary.interrupted = stopped() && !finished(elapsed());
    if (!o_.checkpoint_path.empty() && summary.interrupted) checkpoint(elapsed());
    {
      torch::NoGradGuard no_grad;
      for (const auto& [name, t] : best_) params_[name].copy_(t);
    }
    model_.record.steps = adam_.steps(), model_.record.epochs = epoch_, model_.record.seconds = elapsed();
    model_.record.best_epoch = best_epoch_, model_.record.best_validation_mpjpe_percent = best_validation_;
    model_.record.seed = o_.seed;
    char losses[260];
    std::snprintf(losses, sizeof losses, "latent %g, motion %g, root %g, fk %g, contact %g, real clips %g, cycle %g", o_.latent_weight,
                  o_.motion_weight, o_.root_weight, o_.fk_weight, o_.contact_weight, o_.real_weight, o_.cycle_weight);
    model_.record.losses = losses;
    summary.curve = curve_, summary.best_epoch = best_epoch_;
    return summary;
  }

 private:
  // The parameters trained: the map's, or both autoencoders' (a shared latent space).
  torch::OrderedDict<std::string, torch::Tensor> trainable(TransferModel& model, AeModel& source, AeModel& target) {
    if (!model.spec.shared) return params_ = model.net->named_parameters();
    for (const auto& [prefix, ae] : {std::pair<std::string, AeModel*>{"source.", &source}, {"target.", &target}})
      for (const auto& p : ae->net->named_parameters()) params_.insert(prefix + p.key(), p.value());
    return params_;
  }

  bool stopped() const { return o_.stop && o_.stop->load(); }
  bool out_of_time(double elapsed_s) const { return o_.minutes > 0 && elapsed_s >= o_.minutes * 60; }
  bool finished(double elapsed_s) const { return out_of_time(elapsed_s) || (planned_epochs_ > 0 && epoch_ >= planned_epochs_); }

  SideWindow side_window(const Side& side, const ClipFeatures& f, const torch::Tensor& contact, int start) const {
    SideWindow w;
    w.features = f.features.narrow(1, start, window_).clone();
    w.offsets = f.offsets;
    w.contact = contact.narrow(1, start, window_).clone();
    w.latent = encode(*side.ae, w.features.unsqueeze(0))[0];
    return w;
  }

  static torch::Tensor contact_of(const Side& side, const motion::Motion& m) {
    const motion::ContactLabels labels = motion::label_contacts(m, side.body.roles);
    torch::Tensor contact = torch::zeros({static_cast<int64_t>(side.feet.size()), m.frame_count()});
    for (size_t i = 0; i < side.feet.size(); ++i) {
      const auto it = std::find(labels.feet.begin(), labels.feet.end(), side.ae->joints[side.feet[i]]);
      if (it == labels.feet.end()) continue;
      for (int f = 0; f < labels.frames; ++f) contact[static_cast<int64_t>(i)][f] = labels.in_contact(static_cast<int>(it - labels.feet.begin()), f);
    }
    return contact;
  }

  void add_windows(const PairedClip& pair, std::vector<WindowData>& out, bool every_window) {
    const ClipFeatures s = clip_features(with_dummies(*source_.ae, pair.source), source_.ae->joints, source_.ae->spec.heading);
    const ClipFeatures t = clip_features(with_dummies(*target_.ae, pair.target), target_.ae->joints, target_.ae->spec.heading);
    const torch::Tensor cond = frame_condition(pair.source, source_.body.roles, source_.body.leg_length_m);
    const torch::Tensor sc = contact_of(source_, pair.source), tc = contact_of(target_, pair.target);
    const torch::Tensor target_cond =
        pair.real && o_.reverse ? frame_condition(pair.target, target_.body.roles, target_.body.leg_length_m) : torch::Tensor();
    const int F = std::min(s.frames(), t.frames()), n = model_.spec.frames_per_latent;
    const int stride = every_window ? window_ : o_.stride_frames;
    for (int start = 0; start + window_ <= F; start += stride) {
      WindowData w;
      w.source = side_window(source_, s, sc, start);
      w.target = side_window(target_, t, tc, start);
      w.condition = latent_condition(cond.narrow(1, start, window_), n);
      w.real = pair.real;
      if (pair.real && o_.reverse) w.target_condition = latent_condition(target_cond.narrow(1, start, window_), o_.reverse->spec.frames_per_latent);
      out.push_back(std::move(w));
    }
  }

  void start(const std::vector<const WindowData*>& windows) {
    planned_epochs_ = o_.minutes > 0 ? 0 : o_.epochs;
    if (shared_) return;
    // The target's scales from the pairs alone: a real clip's target latent is its carry's, no truth.
    std::vector<torch::Tensor> s, t;
    for (const WindowData* w : windows) {
      s.push_back(w->source.latent);
      if (!w->real) t.push_back(w->target.latent);
    }
    auto stats = [](const std::vector<torch::Tensor>& parts, torch::Tensor& mean, torch::Tensor& std) {
      const torch::Tensor all = torch::cat(parts, 1);
      mean = all.mean(1), std = all.std(1).clamp_min(1e-3);
    };
    torch::Tensor sm, ss, tm, tsd;
    stats(s, sm, ss), stats(t, tm, tsd);
    model_.net->set_normalisation(sm, ss, tm, tsd);
  }

  // The motion-space loss of `latent` decoded by `side` against the windows' truth: features (the
  // root's and travel's channels weighed extra), FK positions, and the truth's down feet.
  // `real`: the truth is a real clip's kinematic carry, no truth of its poses: only the root's and
  // travel's channels and the contacts are held to it.
  torch::Tensor decoded_loss(const Side& side, const torch::Tensor& latent, const std::vector<const SideWindow*>& truth_windows,
                             double* mpjpe_m = nullptr, bool real = false) const {
    std::vector<torch::Tensor> raw, offsets, contact;
    for (const SideWindow* w : truth_windows) raw.push_back(w->features), offsets.push_back(w->offsets), contact.push_back(w->contact);
    const AeModel& ae = *side.ae;
    const torch::Tensor truth_raw = torch::stack(raw), bones = torch::stack(offsets);
    const torch::Tensor truth = ae.net->normalise(truth_raw);
    const torch::Tensor out = ae.net->decode(latent, ae.net->normalise_offsets(bones));
    const torch::Tensor err = (out - truth).pow(2) * ae.net->varying().view({1, -1, 1});
    torch::Tensor loss = torch::zeros({});
    if (o_.motion_weight > 0)
      loss = loss + o_.motion_weight * ((real ? 0 : 1) * err.mean() + o_.root_weight * err.index_select(1, side.root_channels).mean());
    const int64_t B = truth.size(0), T = truth.size(2), J = static_cast<int64_t>(side.parents.size());
    const torch::Tensor out_raw = ae.net->denormalise(out).view({B, -1, kDualQuatChannels, T});
    const torch::Tensor truth_dq = truth_raw.view({B, -1, kDualQuatChannels, T});
    const torch::Tensor b3 = bones.view({B, -1, 3});
    const torch::Tensor p_out = fk_positions(out_raw, b3, side.parents), p_truth = fk_positions(truth_dq, b3, side.parents);
    const double h2 = side.height_m * side.height_m;
    if (o_.fk_weight > 0 && !real) loss = loss + o_.fk_weight * torch::mse_loss(p_out, p_truth) / h2;
    if (mpjpe_m) *mpjpe_m = (p_out - p_truth).norm(2, 2).mean().item<double>();
    if (o_.contact_weight > 0 && !side.feet.empty()) {
      const torch::Tensor feet = torch::tensor(std::vector<int64_t>(side.feet.begin(), side.feet.end()), torch::kLong);
      const torch::Tensor mask = torch::stack(contact);  // [B, feet, T]
      // A foot's height above the floor is the root's height plus its own below the root; its
      // step is its own within the heading frame plus the root's travel.
      auto height = [&](const torch::Tensor& p, const torch::Tensor& dq) {
        return p.index_select(1, feet).select(2, 1) + dq.select(1, J).select(1, 1).unsqueeze(1);
      };
      auto step = [&](const torch::Tensor& p, const torch::Tensor& dq) {
        const torch::Tensor f = p.index_select(1, feet);  // [B, feet, 3, T]
        const torch::Tensor travel = torch::stack({dq.select(1, J).select(1, 0), dq.select(1, J).select(1, 2)}, 1);  // [B, 2, T]
        const torch::Tensor own = torch::stack({f.select(2, 0), f.select(2, 2)}, 2);  // [B, feet, 2, T]
        return own.narrow(3, 1, T - 1) - own.narrow(3, 0, T - 1) + travel.narrow(2, 0, T - 1).unsqueeze(1);
      };
      const torch::Tensor dh = (height(p_out, out_raw) - height(p_truth, truth_dq)).pow(2);
      const torch::Tensor ds = (step(p_out, out_raw) - step(p_truth, truth_dq)).pow(2).sum(2);
      const torch::Tensor down = mask.narrow(2, 0, T - 1);
      const torch::Tensor count = mask.sum().clamp_min(1);
      // Steps are per frame: a foot sliding 1 % of the height a frame is 30 % a second at 30 fps.
      loss = loss + o_.contact_weight * ((dh * mask).sum() + 30 * (ds * down).sum()) / (count * h2);
    }
    return loss;
  }

  // A batch's loss, its procedural and real windows each by their own terms, weighed by count.
  torch::Tensor loss_of(const std::vector<const WindowData*>& batch) const {
    std::vector<const WindowData*> procedural, real;
    for (const WindowData* w : batch) (w->real ? real : procedural).push_back(w);
    if (real.empty()) return loss_of_kind(procedural);
    const torch::Tensor r = o_.real_weight * loss_of_kind(real, nullptr, true);
    if (procedural.empty()) return r;
    return (static_cast<double>(procedural.size()) * loss_of_kind(procedural) + static_cast<double>(real.size()) * r) /
           static_cast<double>(batch.size());
  }

  // The loss of windows of one kind; `mpjpe_m` (validation) receives the decoded target's MPJPE.
  // A real window has no latent term: its target's latent is the kinematic carry's, no truth.
  torch::Tensor loss_of_kind(const std::vector<const WindowData*>& batch, double* mpjpe_m = nullptr, bool real = false) const {
    std::vector<const SideWindow *> sources, targets;
    std::vector<torch::Tensor> cs;
    for (const WindowData* w : batch) sources.push_back(&w->source), targets.push_back(&w->target), cs.push_back(w->condition);
    auto stack = [](const std::vector<const SideWindow*>& ws, bool latent) {
      std::vector<torch::Tensor> t;
      for (const SideWindow* w : ws) t.push_back(latent ? w->latent : w->features);
      return torch::stack(t);
    };
    const bool decode = mpjpe_m || o_.motion_weight > 0 || o_.fk_weight > 0 || o_.contact_weight > 0;
    if (shared_) {
      // Both encoders trained: corresponding windows encode alike (the latent loss, relative to
      // the latents' spread so shrinking them buys nothing), each decoder rebuilds its own species
      // from both latents (the cross terms are the retargets, both ways).
      const torch::Tensor zs = encode(*source_.ae, stack(sources, false)), zt = encode(*target_.ae, stack(targets, false));
      const torch::Tensor spread = (0.5 * (zs.var() + zt.var())).detach().clamp_min(1e-6);
      torch::Tensor loss = o_.latent_weight * torch::mse_loss(zs, zt) / spread;
      if (!decode) return loss;
      loss = loss + decoded_loss(target_, zs, targets, mpjpe_m);
      if (mpjpe_m) return loss;
      return loss + decoded_loss(target_, zt, targets) + decoded_loss(source_, zs, sources) + decoded_loss(source_, zt, sources);
    }
    const torch::Tensor predicted = model_.net->forward(stack(sources, true), torch::stack(cs));
    torch::Tensor loss = torch::zeros({});
    if (o_.latent_weight > 0 && !real)
      loss = loss + o_.latent_weight * torch::mse_loss(model_.net->normalise_target(predicted), model_.net->normalise_target(stack(targets, true)));
    if (real && o_.cycle_weight > 0) {
      std::vector<torch::Tensor> back_conditions;
      for (const WindowData* w : batch) back_conditions.push_back(w->target_condition);
      const TransferModel& reverse = *o_.reverse;
      const torch::Tensor back = reverse.net->forward(predicted, torch::stack(back_conditions));
      loss = loss + o_.cycle_weight * torch::mse_loss(reverse.net->normalise_target(back), reverse.net->normalise_target(stack(sources, true)));
    }
    if (!decode) return loss;
    return loss + decoded_loss(target_, predicted, targets, mpjpe_m, real);
  }

  double validation_mpjpe_percent() const {
    torch::NoGradGuard no_grad;
    double sum = 0;
    int n = 0;
    for (const auto& clip : validation_)
      for (const WindowData& w : clip) {
        double m = 0;
        loss_of_kind({&w}, &m);
        sum += m, ++n;
      }
    return n ? 100 * sum / n / target_.height_m : 0;
  }

  void checkpoint(double elapsed_s) {
    CheckpointState state;
    json curve = json::array();
    for (const TransferEpoch& e : curve_) curve.push_back({e.epoch, e.train_loss, e.validation_mpjpe_percent, e.seconds});
    state.json = json{{"epoch", epoch_}, {"batch", batch_}, {"planned_epochs", planned_epochs_}, {"epoch_loss", epoch_loss_},
                      {"epoch_batches", epoch_batches_}, {"best_epoch", best_epoch_}, {"best_validation", best_validation_},
                      {"elapsed_s", elapsed_s}, {"steps", adam_.steps()}, {"curve", curve}}
                     .dump();
    adam_.save(state.tensors);
    for (const auto& [name, t] : best_) state.tensors["best." + name] = t;
    // A shared space's autoencoders ride along in the checkpoint, as tensors of their own.
    if (shared_)
      for (const auto& p : params_) state.tensors["weights." + p.key()] = p.value();
    model_.record.steps = adam_.steps(), model_.record.epochs = epoch_, model_.record.seconds = elapsed_s;
    save_transfer_model(o_.checkpoint_path, model_, &state);
  }

  void restore() {
    if (o_.checkpoint_path.empty()) throw motion::Error("train-transfer: --resume needs a checkpoint path");
    CheckpointState state;
    TransferModel saved = load_transfer_model(o_.checkpoint_path, &state);
    if (state.json.empty()) throw motion::Error(o_.checkpoint_path + ": a model, not a training checkpoint");
    if (spec_json(saved.spec) != spec_json(model_.spec))
      throw motion::Error(o_.checkpoint_path + ": the checkpoint is of another transfer (species, method or network); resume the same command");
    {
      torch::NoGradGuard no_grad;
      auto into = model_.net->named_parameters();
      for (const auto& p : saved.net->named_parameters()) into[p.key()].copy_(p.value());
      auto into_b = model_.net->named_buffers();
      for (const auto& b : saved.net->named_buffers()) into_b[b.key()].copy_(b.value());
      for (const auto& [name, t] : state.tensors)
        if (name.rfind("weights.", 0) == 0) params_[name.substr(8)].copy_(t);
    }
    const json s = json::parse(state.json);
    epoch_ = s.at("epoch"), batch_ = s.at("batch"), planned_epochs_ = s.at("planned_epochs");
    epoch_loss_ = s.at("epoch_loss"), epoch_batches_ = s.at("epoch_batches");
    best_epoch_ = s.at("best_epoch"), best_validation_ = s.at("best_validation"), elapsed_before_ = s.at("elapsed_s");
    for (const json& e : s.at("curve")) curve_.push_back({e.at(0).get<int>(), e.at(1).get<double>(), e.at(2).get<double>(), e.at(3).get<double>()});
    adam_.load(state.tensors, s.at("steps").get<long long>());
    for (const auto& [name, t] : state.tensors)
      if (name.rfind("best.", 0) == 0) best_[name.substr(5)] = t;
  }

  TransferModel& model_;
  bool shared_ = false;
  const TransferTrainOptions& o_;
  torch::OrderedDict<std::string, torch::Tensor> params_;
  AdamW adam_;
  int window_ = 64;
  Side source_, target_;
  std::vector<std::vector<WindowData>> train_, validation_;
  int epoch_ = 0, batch_ = 0, planned_epochs_ = 0, epoch_batches_ = 0, best_epoch_ = 0;
  double epoch_loss_ = 0, best_validation_ = 0, elapsed_before_ = 0;
  std::vector<TransferEpoch> curve_;
  std::map<std::string, torch::Tensor> best_;
};

}  // namespace

TransferSummary train_transfer(TransferModel& model, AeModel& source, AeModel& target, const std::vector<PairedClip>& pairs,
                               const TransferTrainOptions& options, bool resume,
                               const std::function<void(const TransferProgress&)>& progress) {
  TransferTrainer trainer(model, source, target, pairs, options);
  return trainer.run(resume, progress);
}

}  // namespace puppetry::retarget
