// Latent Space Transfer between two species' autoencoders: a LatentMap from the source's latent to
// the target's, trained on procedural pairs in step with the latent loss, a motion-space loss
// through the frozen target decoder (features, FK positions, the root's travel) and foot-contact
// losses; kept in a versioned, checksummed file that names both species.
#pragma once
#include <atomic>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "retarget/latent_map.h"
#include "retarget/model.h"
#include "retarget/transfer_data.h"

namespace puppetry::retarget {

struct TransferSpec {
  std::string method = "lst";  // the name retarget --method takes: "lst", "fnn" or an ablation's
  std::string source_species, target_species;    // the autoencoders' species names
  std::string source_creature, target_creature;  // the built-in creatures (bodies) they model
  LatentMapConfig network;
  bool aligned = true;  // trained on pairs in step (false: the thesis's independent clips)
  // A shared latent space (method "sls"): no map; both autoencoders trained together so that
  // corresponding motions encode alike, and decoding one's latent with the other's decoder is the
  // retarget. Their latents must be of one size (joint removal: the dog's tail is not primal).
  bool shared = false;
  int source_channels = 0, target_channels = 0, frames_per_latent = 8;  // frames_per_latent: the source's latent step
  int time_ratio = 1;  // target latent frames per source latent frame
};

struct TransferRecord {
  long long steps = 0;
  int epochs = 0, best_epoch = 0, pairs = 0, validation_pairs = 0;
  int real_clips = 0;  // real clips trained on beside the procedural pairs
  double seconds = 0, best_validation_mpjpe_percent = 0;
  unsigned long long seed = 0;
  std::string losses;  // the loss weights, for the record
};

struct TransferModel {
  TransferSpec spec;
  LatentMap net{nullptr};
  TransferRecord record;
};

// The spec for mapping `source`'s latent onto `target`'s.
TransferSpec transfer_spec(const AeModel& source, const AeModel& target, const std::string& source_creature,
                           const std::string& target_creature);
TransferModel make_transfer_model(const TransferSpec& spec);

constexpr int kTransferFileVersion = 1;
void save_transfer_model(const std::string& path, const TransferModel& model, const CheckpointState* checkpoint = nullptr);
// Throws motion::Error naming the file: another kind of file, another version, corrupted, truncated.
TransferModel load_transfer_model(const std::string& path, CheckpointState* checkpoint = nullptr);
// Throws motion::Error unless `model` maps `source`'s latent onto `target`'s (species and sizes).
void check_transfer_fits(const TransferModel& model, const AeModel& source, const AeModel& target, const std::string& path);

struct TransferTrainOptions {
  int epochs = 0;      // 0: until `minutes`
  double minutes = 0;  // 0: until `epochs`; with both, whichever ends first
  int batch = 32;
  int stride_frames = 16;
  double learning_rate = 1e-3, final_learning_rate_fraction = 0.05, weight_decay = 1e-4;
  bool learning_rate_given = false;  // set by a caller that chose the rate (a method's default yields to it)
  // 0 turns a term off; the thesis's FNN has the latent term alone.
  double latent_weight = 1;     // MSE of the normalised latent against the pair's own
  double motion_weight = 1;     // MSE of the decoded normalised features against the pair's
  double root_weight = 10;      // extra on the root's and the travel's channels (root velocity)
  double fk_weight = 100;       // joint positions by FK, in heights
  double contact_weight = 100;  // the truth's down feet: height and velocity as the truth's, in heights
  double real_weight = 1;       // on a real clip's windows (PairedClip::real: root, travel and contacts only)
  // The cycle on real clips: source → target through the map trained, back through `reverse` (the
  // target → source map, frozen), MSE against the source's own latent in `reverse`'s normalised units.
  double cycle_weight = 0;
  const TransferModel* reverse = nullptr;
  unsigned long long seed = 1;
  std::string checkpoint_path;             // written atomically after epochs (every 30 s) and on a stop
  const std::atomic<bool>* stop = nullptr;  // set by a signal handler to stop after the current step
  void validate() const;                    // throws motion::Error naming the field
};

struct TransferEpoch {
  int epoch = 0;
  double train_loss = 0, validation_mpjpe_percent = 0, seconds = 0;
};

struct TransferProgress {
  int epoch = 0, planned_epochs = 0, batch = 0, batches = 0;
  double loss = 0, validation_mpjpe_percent = 0, elapsed_s = 0, remaining_s = 0;
};

struct TransferSummary {
  std::vector<TransferEpoch> curve;
  bool interrupted = false, resumed = false;
  int best_epoch = 0, train_windows = 0;
  int real_windows = 0;  // of the real clips
};

// Trains `model` (make_transfer_model) on `pairs` through the frozen autoencoders (a shared space:
// the autoencoders themselves), or resumes from the checkpoint. Every seventh pair is held out to
// choose the epoch (decoded MPJPE, % of the target's height). On return the model (and the
// autoencoders of a shared space) hold the best epoch's weights.
TransferSummary train_transfer(TransferModel& model, AeModel& source, AeModel& target,
                               const std::vector<PairedClip>& pairs, const TransferTrainOptions& options, bool resume = false,
                               const std::function<void(const TransferProgress&)>& progress = {});

}  // namespace puppetry::retarget
