// A trained autoencoder with everything needed to use it: the species' skeleton, its pooling
// plan, the network configuration, normalisation and weights, in one versioned, checksummed file.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "motion/motion.h"
#include "retarget/autoencoder.h"
#include "retarget/features.h"
#include "retarget/topology.h"

namespace puppetry::retarget {

// What defines a model before training.
struct ModelSpec {
  std::string species;                  // a name for people ("dog", "cmu-human")
  motion::Skeleton skeleton;            // names, parents and channels define the species; offsets are the reference's
  std::vector<std::string> primal;      // the end effectors kept to the last level
  std::vector<std::string> dropped;     // joints dropped before pooling (with their subtrees)
  std::vector<std::string> dummies;     // leaf joints under the root the species' clips lack, added to
                                        // every input (unturned) and removed from every output
  int neighbour_distance = 2;
  HeadingFrame heading;                 // how the root's heading is read (heading_frame_of the reference)
  NetworkConfig network;
  double fps = 30;                      // every input is resampled to it
  int window_frames = 64;
};

// How the model was trained, for the record (the file says where its numbers came from).
struct TrainingRecord {
  long long steps = 0;
  int epochs = 0;
  double seconds = 0;
  unsigned long long seed = 0;
  double best_validation_loss = 0, best_validation_mpjpe_percent = 0;  // at the best epoch
  std::vector<std::string> train_files, validation_files, test_files;
};

struct AeModel {
  ModelSpec spec;
  PoolingPlan plan;
  std::vector<int> joints;  // the modelled (level-0) joints, as skeleton joints
  Autoencoder net{nullptr};
  TrainingRecord record;
};

// Builds the plan and a freshly initialised network (from torch's generator). Throws motion::Error.
AeModel make_model(const ModelSpec& spec);

// Extra state a training checkpoint carries beside the model.
struct CheckpointState {
  std::string json;                            // the trainer's own state, opaque here
  std::map<std::string, torch::Tensor> tensors;
};

// 4: the record keeps the best epoch's validation MPJPE (the epoch is chosen by it);
// 3: every joint's sign from its own reference rotation (2: from its parent's rotation);
// 2: the decoder's upsampled signal continues its end frames (1 zero-padded it).
constexpr int kModelFileVersion = 4;

// Writes atomically. The checkpoint state is optional.
void save_model(const std::string& path, const AeModel& model, const CheckpointState* checkpoint = nullptr);
// Throws motion::Error naming the file: not a model file, another version, a bad checksum
// (corrupted or truncated), or contents that do not fit the network they describe.
AeModel load_model(const std::string& path, CheckpointState* checkpoint = nullptr);

// Throws motion::Error unless `motion` has the model's skeleton (joint names and parents), with or
// without its dummy joints, naming `source` and the first difference.
void check_fits(const AeModel& model, const motion::Motion& motion, const std::string& source);

// `motion` (one check_fits takes) with the model's dummy joints added, where it lacks them; and a
// decoded motion without them. Both hand the motion back as it is for a model without dummies.
motion::Motion with_dummies(const AeModel& model, motion::Motion motion);
motion::Motion without_dummies(const AeModel& model, motion::Motion motion);

}  // namespace puppetry::retarget
