// The network that carries one species' latent motion into another's (Latent Space Transfer):
// over the latent sequence [B, C_source, L] with the source's gait phase and Froude number
// beside it, temporal convolutions with residual steps, out to [B, C_target, L].
#pragma once
#include <torch/torch.h>

#include <string>

namespace puppetry::retarget {

struct LatentMapConfig {
  int hidden = 256;     // channels of every hidden layer
  int layers = 3;       // hidden layers
  int kernel = 5;       // latent frames each layer sees; 1: no temporal context (the thesis's FNN)
  bool conditioned = true;  // phase and Froude number as inputs
};

// Conditioning channels per latent frame: the source's phase as (sin, cos) at each of the frames
// the latent frame covers, whether it steps, and its log Froude number.
int condition_channels(int frames_per_latent);

class LatentMapImpl : public torch::nn::Module {
 public:
  // `time_ratio`: target latent frames per source latent frame (2 when the target's autoencoder
  // halves its frames once less often, as the hexapod's two pooling levels do against the human's three).
  LatentMapImpl(int source_channels, int target_channels, int frames_per_latent, LatentMapConfig config, int time_ratio = 1);
  // Raw source latent and conditioning → raw target latent; the statistics below set the scales.
  torch::Tensor forward(const torch::Tensor& source_latent, const torch::Tensor& condition) const;
  void set_normalisation(const torch::Tensor& source_mean, const torch::Tensor& source_std, const torch::Tensor& target_mean,
                         const torch::Tensor& target_std);
  // A raw target latent in the units the map predicts (for the latent loss).
  torch::Tensor normalise_target(const torch::Tensor& latent) const;
  const LatentMapConfig& config() const { return config_; }
  int source_channels() const { return source_channels_; }
  int target_channels() const { return target_channels_; }

 private:
  LatentMapConfig config_;
  int source_channels_ = 0, target_channels_ = 0, condition_channels_ = 0, time_ratio_ = 1;
  mutable torch::nn::Conv1d in_{nullptr}, out_{nullptr};  // mutable: torch's forward is not const
  mutable std::vector<torch::nn::Conv1d> hidden_;
  torch::Tensor source_mean_, source_std_, target_mean_, target_std_;
};
TORCH_MODULE(LatentMap);

}  // namespace puppetry::retarget
