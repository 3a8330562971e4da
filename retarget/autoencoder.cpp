#include "retarget/autoencoder.h"

#include <algorithm>
#include <string>

#include "motion/error.h"

namespace puppetry::retarget {

namespace {

constexpr double kLeakySlope = 0.2;

torch::Tensor leaky(const torch::Tensor& x) { return torch::leaky_relu(x, kLeakySlope); }

int static_channels(int level) { return std::min(6 << level, 48); }

// Adds the global node to a list of per-joint source lists.
std::vector<std::vector<int>> with_global(std::vector<std::vector<int>> sources, int global_from) {
  sources.push_back({global_from});
  return sources;
}

}  // namespace

std::vector<int> default_channels(int levels) {
  std::vector<int> channels;
  for (int l = 0; l <= levels; ++l) channels.push_back(std::min(kDualQuatChannels << l, 64));
  return channels;
}

LevelGraph level_graph(const PoolLevel& level) {
  LevelGraph g;
  g.joints = level.joint_count();
  g.neighbours = level.neighbours;
  const int global = g.joints;
  std::vector<int> near_root = level.neighbours[0];
  for (int j : near_root) g.neighbours[j].push_back(global);
  near_root.push_back(global);
  g.neighbours.push_back(near_root);
  return g;
}

AutoencoderImpl::AutoencoderImpl(const PoolingPlan& plan, NetworkConfig config) : config_(std::move(config)) {
  const int levels = plan.pooling_levels();
  if (levels < 1) throw motion::Error("autoencoder: the pooling plan has no level to pool to");
  if (config_.channels.empty()) config_.channels = default_channels(levels);
  if (static_cast<int>(config_.channels.size()) != levels + 1 || config_.channels[0] != kDualQuatChannels)
    throw motion::Error("autoencoder: channels must list " + std::to_string(levels + 1) +
                        " levels starting with 8 (this skeleton pools " + std::to_string(levels) + " times)");
  for (int c : config_.channels)
    if (c < 1) throw motion::Error("autoencoder: channels must be positive");
  if (config_.kernel < 1 || config_.kernel % 2 == 0) throw motion::Error("autoencoder: the kernel must be odd and positive");
  if (config_.downsample_levels < 0) throw motion::Error("autoencoder: downsample levels must not be negative");
  downsamples_ = std::min(config_.downsample_levels, levels);

  for (const PoolLevel& level : plan.levels) graphs_.push_back(level_graph(level));
  for (int l = 0; l < levels; ++l) {
    const PoolLevel& coarse = plan.levels[l + 1];
    const int fine_joints = graphs_[l].joints, coarse_joints = graphs_[l + 1].joints;
    pool_.push_back(register_buffer("pool" + std::to_string(l),
                                    averaging_matrix(with_global(coarse.pooled_from, fine_joints), fine_joints + 1)));
    unpool_.push_back(register_buffer(
        "unpool" + std::to_string(l), averaging_matrix(with_global(coarse.unpooled_from, coarse_joints), coarse_joints + 1)));
  }

  // The primal joints as level-0 indices.
  const std::vector<int>& level0 = plan.levels[0].joint;
  for (int input_joint : plan.levels.back().joint) {
    const auto it = std::find(level0.begin(), level0.end(), input_joint);
    primal_.push_back(static_cast<int>(it - level0.begin()));
  }
  std::vector<int> primal_nodes = primal_;
  primal_nodes.push_back(graphs_[0].joints);
  std::vector<int64_t> idx;
  for (int j : primal_nodes)
    for (int c = 0; c < kDualQuatChannels; ++c) idx.push_back(static_cast<int64_t>(j) * kDualQuatChannels + c);
  primal_channels_ = register_buffer("primal_channels", torch::tensor(idx, torch::kLong));

  const std::vector<int>& ch = config_.channels;
  for (int l = 0; l < levels; ++l) {
    const int in = l == 0 ? kOffsetChannels : static_channels(l - 1);
    static_layers_.push_back(register_module("static" + std::to_string(l),
                                             SkeletalLinear(graphs_[l].neighbours, in, static_channels(l))));
    offset_bias_.push_back(register_module("offset_bias" + std::to_string(l),
                                           SkeletalLinear(graphs_[l].neighbours, static_channels(l), ch[l])));
  }
  for (int i = 0; i < levels; ++i) {
    encoder_.push_back(register_module("encoder" + std::to_string(i),
                                       SkeletalConv(graphs_[levels].neighbours, ch[i], ch[i + 1], config_.kernel,
                                                    i < downsamples_ ? 2 : 1)));
  }
  for (int l = 0; l < levels; ++l) {
    decoder_.push_back(register_module("decoder" + std::to_string(l),
                                       SkeletalConv(graphs_[l].neighbours, ch[l + 1], ch[l], config_.kernel, 1, l < downsamples_)));
  }
  const int64_t features = static_cast<int64_t>(graphs_[0].joints + 1) * kDualQuatChannels;
  const int64_t offsets = static_cast<int64_t>(graphs_[0].joints + 1) * kOffsetChannels;
  feature_mean_ = register_buffer("feature_mean", torch::zeros({features}));
  feature_std_ = register_buffer("feature_std", torch::ones({features}));
  offset_mean_ = register_buffer("offset_mean", torch::zeros({offsets}));
  offset_std_ = register_buffer("offset_std", torch::ones({offsets}));
  varying_ = register_buffer("varying", torch::ones({features}));
}

void AutoencoderImpl::set_normalisation(const torch::Tensor& feature_mean, const torch::Tensor& feature_std,
                                        const torch::Tensor& offset_mean, const torch::Tensor& offset_std,
                                        const torch::Tensor& varying) {
  torch::NoGradGuard no_grad;
  feature_mean_.copy_(feature_mean);
  feature_std_.copy_(feature_std);
  offset_mean_.copy_(offset_mean);
  offset_std_.copy_(offset_std);
  varying_.copy_(varying);
}

torch::Tensor AutoencoderImpl::normalise(const torch::Tensor& f) const {
  return (f - feature_mean_.view({1, -1, 1})) / feature_std_.view({1, -1, 1});
}

torch::Tensor AutoencoderImpl::denormalise(const torch::Tensor& n) const {
  // A channel constant in the training data is that constant: the network is not asked for it.
  return (n * varying_.view({1, -1, 1})) * feature_std_.view({1, -1, 1}) + feature_mean_.view({1, -1, 1});
}

torch::Tensor AutoencoderImpl::normalise_offsets(const torch::Tensor& o) const { return (o - offset_mean_) / offset_std_; }

torch::Tensor AutoencoderImpl::primal_of(const torch::Tensor& normalised) const {
  // Softly limited to ±4 deviations: a clip beyond the training data's range is met, not extrapolated.
  const torch::Tensor x = normalised.index_select(1, primal_channels_);
  return 4 * torch::tanh(x / 4);
}

torch::Tensor AutoencoderImpl::encode(const torch::Tensor& primal) const {
  if (primal.dim() != 3 || primal.size(2) % frame_multiple() != 0)
    throw motion::Error("autoencoder: the frames must be a multiple of " + std::to_string(frame_multiple()));
  torch::Tensor x = primal;
  for (size_t i = 0; i < encoder_.size(); ++i) {
    x = encoder_[i]->forward(x);
    if (i + 1 < encoder_.size()) x = leaky(x);
  }
  return x;
}

torch::Tensor AutoencoderImpl::decode(const torch::Tensor& latent, const torch::Tensor& offsets) const {
  const int levels = this->levels();
  std::vector<torch::Tensor> statics;
  torch::Tensor s = offsets;
  for (int l = 0; l < levels; ++l) {
    if (l > 0) s = joint_average(s, pool_[l - 1], static_channels(l - 1));
    s = leaky(static_layers_[l]->forward(s));
    statics.push_back(s);
  }
  torch::Tensor x = latent;
  for (int l = levels - 1; l >= 0; --l) {
    // Unpooled before the upsampling (which the convolution does): the two commute, and fewer frames are cheaper.
    x = joint_average(x, unpool_[l], config_.channels[l + 1]);
    x = decoder_[l]->forward(x, offset_bias_[l]->forward(statics[l]));
    if (l > 0) x = leaky(x);
  }
  return x;
}

torch::Tensor AutoencoderImpl::forward(const torch::Tensor& normalised, const torch::Tensor& offsets) const {
  return decode(encode(primal_of(normalised)), offsets);
}

std::vector<SkeletalConv> AutoencoderImpl::convolutions() const {
  std::vector<SkeletalConv> all = encoder_;
  all.insert(all.end(), decoder_.begin(), decoder_.end());
  return all;
}

}  // namespace puppetry::retarget
