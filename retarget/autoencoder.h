// The per-species skeleton-aware autoencoder (SparsePoser's generator): a static encoder on the
// bone offsets, a dynamic encoder on the primal joints, a decoder that unpools back to every joint.
//
// Tensors are [batch, nodes × channels, frames]. Every level has its joints plus one "global"
// node last, which carries the root's travel: at the input [dx, y, dz, 0…] (metres per frame
// horizontally, metres of height) and is a neighbour of the root's neighbourhood.
#pragma once
#include <torch/torch.h>

#include <vector>

#include "retarget/layers.h"
#include "retarget/topology.h"

namespace puppetry::retarget {

constexpr int kDualQuatChannels = 8;  // [real wxyz | dual wxyz] per joint, and the global node's width
constexpr int kOffsetChannels = 3;

struct NetworkConfig {
  std::vector<int> channels;  // per level, channels[0] = 8; empty: min(8 · 2^level, 64)
  // 7, not SparsePoser's 15: on both MANN and CMU, 7 generalised better in 15 minutes
  // (dog validation loss 2.2 against 5.7), with under half the taps.
  int kernel = 7;
  int downsample_levels = 3;  // levels that halve the frames (the first ones); the rest keep them
};

// One level of the network's graph: the plan's level and the global node.
struct LevelGraph {
  int joints = 0;                             // without the global node (index `joints`)
  std::vector<std::vector<int>> neighbours;   // joints + 1 entries
};
LevelGraph level_graph(const PoolLevel& level);

class AutoencoderImpl : public torch::nn::Module {
 public:
  AutoencoderImpl(const PoolingPlan& plan, NetworkConfig config);

  // Raw features [B, (J0 + 1) × 8, T] ↔ the normalised ones the network sees (denormalising
  // gives constant channels their constant).
  torch::Tensor normalise(const torch::Tensor& features) const;
  torch::Tensor denormalise(const torch::Tensor& normalised) const;
  // Raw offsets [B, (J0 + 1) × 3] → normalised.
  torch::Tensor normalise_offsets(const torch::Tensor& offsets) const;
  void set_normalisation(const torch::Tensor& feature_mean, const torch::Tensor& feature_std,
                         const torch::Tensor& offset_mean, const torch::Tensor& offset_std, const torch::Tensor& varying);
  // 1 for the feature channels that vary in the training data, 0 for constant ones (left out of the loss).
  const torch::Tensor& varying() const { return varying_; }

  // Normalised features of every level-0 joint → those of the primal joints and the global node,
  // softly limited to ±4 deviations.
  torch::Tensor primal_of(const torch::Tensor& normalised) const;
  // Normalised primal features [B, (P + 1) × 8, T] → latent [B, (P + 1) × C_L, T / 2^downsamples].
  torch::Tensor encode(const torch::Tensor& primal) const;
  // Latent and normalised offsets → normalised features of every level-0 joint.
  torch::Tensor decode(const torch::Tensor& latent, const torch::Tensor& offsets) const;
  // Normalised features → their reconstruction (normalised): decode(encode(primal_of(x))).
  torch::Tensor forward(const torch::Tensor& normalised, const torch::Tensor& offsets) const;

  const NetworkConfig& config() const { return config_; }
  int levels() const { return static_cast<int>(graphs_.size()) - 1; }
  int frame_multiple() const { return 1 << downsamples_; }  // windows must be a multiple of this
  int latent_channels() const { return config_.channels.back(); }
  const std::vector<LevelGraph>& graphs() const { return graphs_; }
  // Level-0 indices of the primal joints, root first.
  const std::vector<int>& primal_joints() const { return primal_; }
  // Every skeletal convolution, encoder then decoder (for benchmarks and cost reports).
  std::vector<SkeletalConv> convolutions() const;

 private:
  NetworkConfig config_;
  int downsamples_ = 0;
  std::vector<LevelGraph> graphs_;
  std::vector<int> primal_;
  torch::Tensor primal_channels_;
  std::vector<torch::Tensor> pool_, unpool_;  // pool_[l]: level l → l + 1; unpool_[l]: level l + 1 → l
  std::vector<SkeletalLinear> static_layers_;  // static_layers_[l] at level l
  std::vector<SkeletalConv> encoder_;
  std::vector<SkeletalConv> decoder_;          // decoder_[l] convolves at level l
  std::vector<SkeletalLinear> offset_bias_;    // static features of level l → decoder_[l]'s bias
  torch::Tensor feature_mean_, feature_std_, offset_mean_, offset_std_, varying_;
};
TORCH_MODULE(Autoencoder);

// Default channels for a plan: min(8 · 2^level, 64).
std::vector<int> default_channels(int levels);

}  // namespace puppetry::retarget
