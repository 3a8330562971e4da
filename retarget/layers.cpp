#include "retarget/layers.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "motion/error.h"

namespace puppetry::retarget {

namespace {

std::vector<int> merged(const std::vector<int>& a, const std::vector<int>& b) {
  std::vector<int> out;
  std::set_union(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
  return out;
}

// Channel indices of `joints` in a joint-major layout of `channels` per joint.
torch::Tensor channel_indices(const std::vector<int>& joints, int channels) {
  std::vector<int64_t> idx;
  for (int j : joints)
    for (int c = 0; c < channels; ++c) idx.push_back(static_cast<int64_t>(j) * channels + c);
  return torch::tensor(idx, torch::kLong);
}

// He (Kaiming) uniform bound for LeakyReLU 0.2 over a fan-in that counts only the neighbours:
// PyTorch's default bound is 2.4× smaller, which shrinks the signal through six layers.
double he_bound(double fan_in) { return std::sqrt(6.0 / (1.04 * fan_in)); }

torch::Tensor init_uniform(std::vector<int64_t> shape, double bound) {
  return (torch::rand(shape, torch::kFloat) * 2 - 1) * bound;
}

}  // namespace

std::vector<ConvBlock> conv_blocks(const std::vector<std::vector<int>>& neighbours, int overhead_pairs) {
  const int n = static_cast<int>(neighbours.size());
  // best[b]: cheapest cut of joints [0, b); start[b]: where its last block begins.
  std::vector<long long> best(n + 1, std::numeric_limits<long long>::max());
  std::vector<int> start(n + 1, 0);
  best[0] = 0;
  for (int b = 1; b <= n; ++b) {
    std::vector<int> inputs;
    for (int a = b - 1; a >= 0; --a) {
      inputs = merged(inputs, neighbours[a]);
      const long long cost = best[a] + static_cast<long long>(b - a) * static_cast<long long>(inputs.size()) + overhead_pairs;
      if (cost < best[b]) best[b] = cost, start[b] = a;
    }
  }
  std::vector<ConvBlock> blocks;
  for (int b = n; b > 0; b = start[b]) {
    ConvBlock block{start[b], b - start[b], {}};
    for (int j = block.first; j < b; ++j) block.inputs = merged(block.inputs, neighbours[j]);
    blocks.push_back(std::move(block));
  }
  std::reverse(blocks.begin(), blocks.end());
  return blocks;
}

SkeletalConvImpl::SkeletalConvImpl(std::vector<std::vector<int>> neighbours, int in_channels, int out_channels,
                                   int kernel, int stride)
    : neighbours_(std::move(neighbours)), in_(in_channels), out_(out_channels), kernel_(kernel), stride_(stride) {
  if (in_ < 1 || out_ < 1 || kernel_ < 1 || kernel_ % 2 == 0 || stride_ < 1)
    throw motion::Error("skeletal convolution: channels, an odd kernel and the stride must be positive");
  blocks_ = conv_blocks(neighbours_);
  const int joints = static_cast<int>(neighbours_.size());
  for (size_t b = 0; b < blocks_.size(); ++b) {
    const ConvBlock& block = blocks_[b];
    const int inputs = static_cast<int>(block.inputs.size());
    torch::Tensor mask = torch::zeros({block.count * out_, inputs * in_, kernel_});
    torch::Tensor weight = init_uniform({block.count * out_, inputs * in_, kernel_}, 1.0);
    for (int o = 0; o < block.count; ++o) {
      const std::vector<int>& nb = neighbours_[block.first + o];
      for (int i = 0; i < inputs; ++i) {
        if (std::binary_search(nb.begin(), nb.end(), block.inputs[i]))
          mask.slice(0, o * out_, (o + 1) * out_).slice(1, i * in_, (i + 1) * in_).fill_(1);
      }
      const double bound = he_bound(static_cast<double>(nb.size() * in_ * kernel_));
      weight.slice(0, o * out_, (o + 1) * out_).mul_(bound);
    }
    weights_.push_back(register_parameter("w" + std::to_string(b), weight));
    masks_.push_back(register_buffer("m" + std::to_string(b), mask));
    input_channels_.push_back(inputs == joints ? torch::Tensor() : channel_indices(block.inputs, in_));
  }
  bias_ = register_parameter("bias", init_uniform({joints * out_}, 1.0 / std::sqrt(static_cast<double>(in_ * kernel_))));
}

torch::Tensor SkeletalConvImpl::forward(const torch::Tensor& x, const torch::Tensor& joint_bias) const {
  std::vector<torch::Tensor> parts;
  parts.reserve(blocks_.size());
  for (size_t b = 0; b < blocks_.size(); ++b) {
    const torch::Tensor xb = input_channels_[b].defined() ? x.index_select(1, input_channels_[b]) : x;
    parts.push_back(torch::conv1d(xb, weights_[b] * masks_[b], {}, stride_, kernel_ / 2));
  }
  torch::Tensor y = parts.size() == 1 ? parts[0] : torch::cat(parts, 1);
  torch::Tensor shift = joint_bias.defined() ? (joint_bias + bias_).unsqueeze(-1) : bias_.view({1, -1, 1});
  return y + shift;
}

torch::Tensor SkeletalConvImpl::dense_weight() const {
  const int joints = static_cast<int>(neighbours_.size());
  std::vector<torch::Tensor> rows;
  for (size_t b = 0; b < blocks_.size(); ++b) {
    const ConvBlock& block = blocks_[b];
    const torch::Tensor w = weights_[b] * masks_[b];
    std::vector<torch::Tensor> columns(joints);
    for (int j = 0; j < joints; ++j) columns[j] = torch::zeros({block.count * out_, in_, kernel_});
    for (size_t i = 0; i < block.inputs.size(); ++i)
      columns[block.inputs[i]] = w.slice(1, static_cast<int64_t>(i) * in_, static_cast<int64_t>(i + 1) * in_);
    rows.push_back(torch::cat(columns, 1));
  }
  return torch::cat(rows, 0);
}

torch::Tensor SkeletalConvImpl::dense_mask() const {
  const int joints = static_cast<int>(neighbours_.size());
  torch::Tensor mask = torch::zeros({joints * out_, joints * in_, kernel_});
  for (int j = 0; j < joints; ++j)
    for (int k : neighbours_[j]) mask.slice(0, j * out_, (j + 1) * out_).slice(1, k * in_, (k + 1) * in_).fill_(1);
  return mask;
}

long long SkeletalConvImpl::executed_macs_per_frame() const {
  long long pairs = 0;
  for (const ConvBlock& b : blocks_) pairs += static_cast<long long>(b.count) * static_cast<long long>(b.inputs.size());
  return pairs * in_ * out_ * kernel_;
}

long long SkeletalConvImpl::useful_macs_per_frame() const {
  long long pairs = 0;
  for (const auto& nb : neighbours_) pairs += static_cast<long long>(nb.size());
  return pairs * in_ * out_ * kernel_;
}

torch::Tensor masked_dense_conv(const torch::Tensor& x, const torch::Tensor& weight, const torch::Tensor& mask,
                                const torch::Tensor& bias, int stride) {
  return torch::conv1d(x, weight * mask, bias, stride, weight.size(2) / 2);
}

SkeletalLinearImpl::SkeletalLinearImpl(const std::vector<std::vector<int>>& neighbours, int in_channels,
                                       int out_channels) {
  const int joints = static_cast<int>(neighbours.size());
  torch::Tensor mask = torch::zeros({joints * out_channels, joints * in_channels});
  torch::Tensor weight = init_uniform({joints * out_channels, joints * in_channels}, 1.0);
  for (int j = 0; j < joints; ++j) {
    for (int k : neighbours[j])
      mask.slice(0, j * out_channels, (j + 1) * out_channels).slice(1, k * in_channels, (k + 1) * in_channels).fill_(1);
    weight.slice(0, j * out_channels, (j + 1) * out_channels)
        .mul_(he_bound(static_cast<double>(neighbours[j].size() * in_channels)));
  }
  weight_ = register_parameter("weight", weight);
  mask_ = register_buffer("mask", mask);
  bias_ = register_parameter("bias", init_uniform({joints * out_channels}, 1.0 / std::sqrt(static_cast<double>(in_channels))));
}

torch::Tensor SkeletalLinearImpl::forward(const torch::Tensor& x) const { return torch::linear(x, weight_ * mask_, bias_); }

torch::Tensor averaging_matrix(const std::vector<std::vector<int>>& sources, int from_joints) {
  torch::Tensor m = torch::zeros({static_cast<int64_t>(sources.size()), from_joints});
  for (size_t j = 0; j < sources.size(); ++j)
    for (int s : sources[j]) m[static_cast<int64_t>(j)][s] = 1.0 / static_cast<double>(sources[j].size());
  return m;
}

torch::Tensor joint_average(const torch::Tensor& x, const torch::Tensor& matrix, int channels) {
  const int64_t batch = x.size(0), from = matrix.size(1), to = matrix.size(0);
  std::vector<int64_t> rest(x.sizes().begin() + 2, x.sizes().end());
  std::vector<int64_t> grouped{batch, from, -1};
  torch::Tensor y = torch::matmul(matrix, x.reshape(grouped));  // [B, to, C × …]
  std::vector<int64_t> shape{batch, to * channels};
  shape.insert(shape.end(), rest.begin(), rest.end());
  return y.reshape(shape);
}

torch::Tensor upsample2(const torch::Tensor& x) {
  const int64_t t = x.size(-1);
  const torch::Tensor prev = torch::cat({x.narrow(-1, 0, 1), x.narrow(-1, 0, t - 1)}, -1);
  const torch::Tensor next = torch::cat({x.narrow(-1, 1, t - 1), x.narrow(-1, t - 1, 1)}, -1);
  const torch::Tensor even = 0.75 * x + 0.25 * prev, odd = 0.75 * x + 0.25 * next;
  std::vector<int64_t> shape(x.sizes().begin(), x.sizes().end());
  shape.back() = 2 * t;
  return torch::stack({even, odd}, -1).reshape(shape);
}

}  // namespace puppetry::retarget
