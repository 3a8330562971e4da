#include "retarget/latent_map.h"

#include "motion/error.h"

namespace puppetry::retarget {

namespace {

torch::nn::Conv1d conv(int in, int out, int kernel) {
  return torch::nn::Conv1d(torch::nn::Conv1dOptions(in, out, kernel).padding(kernel / 2).padding_mode(torch::kReplicate));
}

}  // namespace

int condition_channels(int frames_per_latent) { return 2 * frames_per_latent + 2; }

LatentMapImpl::LatentMapImpl(int source_channels, int target_channels, int frames_per_latent, LatentMapConfig config, int time_ratio)
    : config_(config), source_channels_(source_channels), target_channels_(target_channels), time_ratio_(time_ratio) {
  if (time_ratio < 1) throw motion::Error("latent map: the target's latent must step at least as often as the source's");
  if (config.hidden < 1 || config.layers < 1 || config.kernel < 1 || config.kernel % 2 == 0)
    throw motion::Error("latent map: hidden channels and layers must be positive, the kernel odd");
  condition_channels_ = config.conditioned ? condition_channels(frames_per_latent) : 0;
  in_ = register_module("in", conv(source_channels + condition_channels_, config.hidden, 1));
  for (int l = 0; l < config.layers; ++l)
    hidden_.push_back(register_module("hidden" + std::to_string(l), conv(config.hidden, config.hidden, config.kernel)));
  out_ = register_module("out", conv(config.hidden, target_channels, 1));
  source_mean_ = register_buffer("source_mean", torch::zeros({source_channels}));
  source_std_ = register_buffer("source_std", torch::ones({source_channels}));
  target_mean_ = register_buffer("target_mean", torch::zeros({target_channels}));
  target_std_ = register_buffer("target_std", torch::ones({target_channels}));
}

void LatentMapImpl::set_normalisation(const torch::Tensor& source_mean, const torch::Tensor& source_std,
                                      const torch::Tensor& target_mean, const torch::Tensor& target_std) {
  torch::NoGradGuard no_grad;
  source_mean_.copy_(source_mean), source_std_.copy_(source_std), target_mean_.copy_(target_mean), target_std_.copy_(target_std);
}

torch::Tensor LatentMapImpl::normalise_target(const torch::Tensor& latent) const {
  return (latent - target_mean_.view({1, -1, 1})) / target_std_.view({1, -1, 1});
}

torch::Tensor LatentMapImpl::forward(const torch::Tensor& source_latent, const torch::Tensor& condition) const {
  torch::Tensor x = (source_latent - source_mean_.view({1, -1, 1})) / source_std_.view({1, -1, 1});
  if (condition_channels_ > 0) x = torch::cat({x, condition}, 1);
  // The first layer is as the thesis's FNN has it (a dense layer per frame); each one after it a
  // residual step, so the kernel-1 map is its two hidden layers plus skips.
  torch::Tensor h = torch::elu(in_->forward(x));
  for (size_t l = 0; l < hidden_.size(); ++l) h = l == 0 ? torch::elu(hidden_[l]->forward(h)) : h + torch::elu(hidden_[l]->forward(h));
  if (time_ratio_ > 1)
    h = torch::nn::functional::interpolate(h, torch::nn::functional::InterpolateFuncOptions()
                                                  .scale_factor(std::vector<double>{static_cast<double>(time_ratio_)})
                                                  .mode(torch::kLinear)
                                                  .align_corners(false));
  return out_->forward(h) * target_std_.view({1, -1, 1}) + target_mean_.view({1, -1, 1});
}

}  // namespace puppetry::retarget
