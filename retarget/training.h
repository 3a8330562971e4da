// Training a species' autoencoder on its clips: split by file, windows with mirror
// augmentation, AdamW, validation each epoch (the epoch of least validation MPJPE is kept), the
// test set reported.
#pragma once
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "motion/motion.h"
#include "retarget/evaluate.h"
#include "retarget/model.h"

namespace puppetry::retarget {

struct TrainClip {
  std::string name;       // shown in the record and errors (the file's name)
  motion::Motion motion;  // prepared (prepare_clip)
  // Made from training files (train-ae --synthesize): always trained on, never drawn for
  // validation or test, and not counted in the body height the errors are scaled by.
  bool synthesised = false;
};

struct TrainOptions {
  int epochs = 0;          // 0: until `minutes`
  double minutes = 0;      // 0: until `epochs`; with both, whichever ends first
  int batch = 64;
  int stride_frames = 16;  // window starts on this grid, jittered within it each epoch
  double learning_rate = 1e-3, final_learning_rate_fraction = 0.05, weight_decay = 1e-4;
  double root_weight = 10;      // extra MSE on the root's and the global node's channels
  double fk_weight = 100;       // MSE of the joints' positions by FK from the decoded rotations, in heights; 0: off
  bool mirror = true;  // a turn about the up axis needs no augmentation: the features do not see it
  unsigned long long seed = 1;
  double validation_fraction = 0.15, test_fraction = 0.15;  // of the files, at least one each
  // Files (by name) held out for validation or test instead of a random draw: a random split of a
  // dozen files can hold out the only clips of a gait, which tests extrapolation, not encoding.
  std::vector<std::string> validation_files, test_files;
  // Time-warp augmentation: each training clip is also played at these speed factors (1 = as is).
  std::vector<double> speeds = {1.0};
  // Denoising: Gaussian noise of this many deviations on the encoder's input (the target stays
  // clean), so a dozen clips are not simply memorised; 0: off.
  double input_noise = 0;
  // Pose augmentation: each training window has every joint below the root turned by its own
  // fixed rotation of N(0, this) degrees, so postures between and beside the clips' are seen; 0: off.
  double pose_jitter_deg = 0;
  std::string checkpoint_path;  // written atomically after every epoch and on a stop; "" for none
  const std::atomic<bool>* stop = nullptr;  // set (by a signal handler) to stop after the current step
};

struct EpochLog {
  int epoch = 0;
  long long steps = 0;
  double train_loss = 0, validation_loss = 0, seconds = 0, learning_rate = 0;
  double validation_mpjpe_percent = 0;  // the validation clips reconstructed whole; it chooses the epoch
};

struct TrainProgress {
  int epoch = 0, planned_epochs = 0;  // planned is an estimate when training by minutes
  int batch = 0, batches = 0;
  double loss = 0, validation_loss = 0;  // running mean of this epoch; last validation (0: none yet)
  double elapsed_s = 0, remaining_s = 0;
  double validation_mpjpe_percent = 0;   // last validation's
};

struct TrainSummary {
  std::vector<EpochLog> curve;
  bool interrupted = false;   // stopped by `stop`: the checkpoint holds the state to resume from
  bool resumed = false;
  int best_epoch = 0;  // lowest validation MPJPE
  int train_windows = 0;
  ClipErrors test;   // over the test files, with the best epoch's weights
  std::vector<std::pair<std::string, ClipErrors>> test_files;
};

// The names among `names` (the clips' files, in order) that `options` leaves for training: the
// split train_autoencoder makes, so that augmentation can be made from the training files alone.
std::vector<std::string> training_files(const std::vector<std::string>& names, const TrainOptions& options);

// Trains `model` (as made by make_model) on `clips`, or resumes from `options.checkpoint_path`
// when `resume` is set (same clips and options). On return the model holds the best epoch's
// weights and its record. Throws motion::Error on impossible options or too little data.
TrainSummary train_autoencoder(AeModel& model, const std::vector<TrainClip>& clips, const TrainOptions& options,
                               bool resume = false, const std::function<void(const TrainProgress&)>& progress = {});

// The primal end effectors and a mirror map's worth of checks for a new model's spec.
ModelSpec spec_for(const motion::Motion& reference, const std::string& species);

}  // namespace puppetry::retarget
