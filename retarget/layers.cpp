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

using torch::autograd::AutogradContext;
using torch::autograd::variable_list;

// An unpadded conv1d by oneDNN whatever the batch: libtorch sends a batch of one to its slow
// im2col path, 3–10× slower here. The weight is [out, in, K], or prepacked().
torch::Tensor onednn_conv1d(const torch::Tensor& x, const torch::Tensor& weight, int64_t stride = 1, int64_t dilation = 1) {
  const torch::Tensor w = weight.is_mkldnn() ? weight : weight.unsqueeze(2);
  return at::mkldnn_convolution(x.unsqueeze(2), w, c10::nullopt, {0, 0}, {1, stride}, {1, dilation}, 1).squeeze(2);
}

// A weight [out, in, K] in oneDNN's own layout for a convolution at `stride`. A plain weight is
// reordered on every call: at batch 1 that took 3/4 of each convolution (0.74 against 0.19 ms).
torch::Tensor prepacked(const torch::Tensor& weight, int64_t stride) {
  return at::mkldnn_reorder_conv2d_weight(weight.unsqueeze(2).contiguous().to_mkldnn(), {0, 0}, {1, stride}, {1, 1}, 1);
}

torch::Tensor gathered(const torch::Tensor& x, const torch::Tensor& channels) {
  return channels.numel() == 0 ? x : x.index_select(1, channels);
}

// How a convolution's input is padded in time: zeros, or its end frames repeated.
struct Padding {
  int64_t left = 0, right = 0;
  bool replicate = false;
};

torch::Tensor padded(const torch::Tensor& x, const Padding& pad) {
  return pad.replicate ? torch::replication_pad1d(x, {pad.left, pad.right}) : torch::constant_pad_nd(x, {pad.left, pad.right});
}

// w [O, I, K] → [I, O, K] with the taps reversed, in one pass (transpose + flip + contiguous in
// libtorch took three; the flips alone were 32 ms of a batch-16 CMU step).
torch::Tensor transposed_flipped(const torch::Tensor& weight) {
  const torch::Tensor w = weight.contiguous();
  const int64_t O = w.size(0), I = w.size(1), K = w.size(2);
  torch::Tensor out = torch::empty({I, O, K}, w.options());
  const float* src = w.data_ptr<float>();
  float* dst = out.data_ptr<float>();
  at::parallel_for(0, I, 16, [&](int64_t begin, int64_t end) {
    for (int64_t i = begin; i < end; ++i)
      for (int64_t o = 0; o < O; ++o) {
        const float* a = src + (o * I + i) * K;
        float* b = dst + (i * O + o) * K;
        for (int64_t k = 0; k < K; ++k) b[k] = a[K - 1 - k];
      }
  });
  return out;
}

// The polyphase weights of an upsampling layer as a linear map of its taps, in one pass each way:
// w [O, I, K] → [O × 2, I, taps], entry (o, r, i, t) = Σ_k C[r × taps + t][k] · w[o, i, k], with C
// (make_fold's) a few non-zeros per row. As libtorch ops (pad, filter, strided slices, stack) its
// backward allocated and zero-filled full-size tensors per slice: 40 % of a batch-16 step.
class FoldTaps : public torch::autograd::Function<FoldTaps> {
 public:
  static torch::Tensor forward(AutogradContext* ctx, const torch::Tensor& weight, const torch::Tensor& coefficients) {
    ctx->saved_data["coefficients"] = coefficients;
    ctx->saved_data["shape"] = weight.sizes().vec();
    const torch::Tensor w = weight.contiguous();
    const int64_t O = w.size(0), I = w.size(1), K = w.size(2), taps = coefficients.size(0) / 2;
    const std::vector<Terms> rows = terms_by_row(coefficients);
    torch::Tensor out = torch::empty({O, 2, I, taps}, w.options());
    const float* src = w.data_ptr<float>();
    float* dst = out.data_ptr<float>();
    at::parallel_for(0, O * I, 256, [&](int64_t begin, int64_t end) {
      for (int64_t oi = begin; oi < end; ++oi) {
        const int64_t o = oi / I, i = oi % I;
        const float* a = src + oi * K;
        for (int64_t r = 0; r < 2; ++r) {
          float* b = dst + ((o * 2 + r) * I + i) * taps;
          for (int64_t t = 0; t < taps; ++t) {
            float sum = 0;
            for (const auto& [k, c] : rows[r * taps + t]) sum += c * a[k];
            b[t] = sum;
          }
        }
      }
    });
    return out.view({2 * O, I, taps});
  }

  static variable_list backward(AutogradContext* ctx, variable_list grads) {
    const torch::Tensor coefficients = ctx->saved_data["coefficients"].toTensor();
    const std::vector<int64_t> shape = ctx->saved_data["shape"].toIntVector();
    const int64_t O = shape[0], I = shape[1], K = shape[2], taps = coefficients.size(0) / 2;
    const std::vector<Terms> columns = terms_by_row(coefficients.t());  // per tap k: (r × taps + t, C)
    const torch::Tensor g = grads[0].contiguous();
    torch::Tensor gw = torch::empty({O, I, K}, g.options());
    const float* src = g.data_ptr<float>();
    float* dst = gw.data_ptr<float>();
    // Each term as an offset from phase 0's taps of (o, i): phase r's are r × I × taps further.
    std::vector<Terms> offsets(K);
    for (int64_t k = 0; k < K; ++k)
      for (const auto& [rt, c] : columns[k]) offsets[k].emplace_back((rt / taps) * I * taps + rt % taps, c);
    at::parallel_for(0, O * I, 256, [&](int64_t begin, int64_t end) {
      for (int64_t oi = begin; oi < end; ++oi) {
        const int64_t o = oi / I, i = oi % I;
        const float* base = src + ((o * 2) * I + i) * taps;
        for (int64_t k = 0; k < K; ++k) {
          float sum = 0;
          for (const auto& [offset, c] : offsets[k]) sum += c * base[offset];
          dst[oi * K + k] = sum;
        }
      }
    });
    return {gw, torch::Tensor()};
  }

 private:
  using Terms = std::vector<std::pair<int64_t, float>>;  // (column, coefficient), non-zero only
  static std::vector<Terms> terms_by_row(const torch::Tensor& matrix) {
    const torch::Tensor m = matrix.contiguous();
    std::vector<Terms> rows(m.size(0));
    const auto a = m.accessor<float, 2>();
    for (int64_t r = 0; r < m.size(0); ++r)
      for (int64_t c = 0; c < m.size(1); ++c)
        if (a[r][c] != 0) rows[r].emplace_back(c, a[r][c]);
    return rows;
  }
};

// Gradient of a padded conv1d's input x (of `frames`), from the padded input xp. At stride 1, a
// forward convolution of the output gradient with the flipped, transposed weights (made
// contiguous: 1.7× faster) over x's own frames only; with replicated ends, the padding's share
// comes back to the end frames through prefix and suffix sums of the taps, by a convolution of
// just the first and last output frames. Strided, oneDNN's own backward, which needs no zeros.
torch::Tensor input_gradient(const torch::Tensor& gy, const torch::Tensor& xp, const torch::Tensor& weight, int64_t stride,
                             const Padding& pad, int64_t frames) {
  if (stride > 1) {
    if (pad.replicate) throw motion::Error("skeletal convolution: replicated padding needs stride 1");
    return std::get<0>(torch::convolution_backward(gy, xp, weight, c10::nullopt, {stride}, {0}, {1}, false, {0}, 1,
                                                   {true, false, false}))
        .narrow(2, pad.left, frames);
  }
  const int64_t k = weight.size(2), outputs = gy.size(2);
  torch::Tensor gx = onednn_conv1d(torch::constant_pad_nd(gy, {k - 1 - pad.left, k - 1 - pad.right}), transposed_flipped(weight));
  if (!pad.replicate) return gx;
  // (A clip of fewer frames than the padding has fewer output frames to sum over.)
  if (const int64_t n = std::min(pad.left, outputs); n > 0) {  // Σ over t < left of (taps d < left − t)ᵀ gy[t]
    const torch::Tensor prefix = weight.narrow(2, 0, pad.left).cumsum(2).flip({2}).narrow(2, 0, n);
    gx.narrow(2, 0, 1).add_(onednn_conv1d(gy.narrow(2, 0, n), prefix.transpose(0, 1).contiguous()));
  }
  if (const int64_t n = std::min(pad.right, outputs); n > 0) {  // Σ over the last `right` t of (taps d ≥ K − 1 − u)ᵀ gy[t]
    const torch::Tensor suffix = weight.narrow(2, k - pad.right, pad.right).flip({2}).cumsum(2);
    gx.narrow(2, frames - 1, 1)
        .add_(onednn_conv1d(gy.narrow(2, outputs - n, n), suffix.narrow(2, pad.right - n, n).transpose(0, 1).contiguous()));
  }
  return gx;
}

// Gradient of an unpadded conv1d's weights, x being the padded input xp at the block's gathered
// channels. Up to 32 output frames (or strided) it is fastest as a forward convolution with batch
// and channels swapped (the output gradient as the kernel, dilated by the stride), x gathered
// straight into that layout (one copy, not a gather and a transpose); longer, oneDNN's own backward is.
torch::Tensor weight_gradient(const torch::Tensor& gy, const torch::Tensor& xp, const torch::Tensor& gather,
                              const torch::Tensor& weight, int64_t stride) {
  if (gy.size(2) > 32 && stride == 1)
    return std::get<1>(torch::convolution_backward(gy, gathered(xp, gather), weight, c10::nullopt, {stride}, {0}, {1}, false,
                                                   {0}, 1, {false, true, false}));
  const torch::Tensor xt = gather.numel() == 0 ? xp.transpose(0, 1).contiguous() : xp.transpose(0, 1).index_select(0, gather);
  const torch::Tensor g = onednn_conv1d(xt, gy.transpose(0, 1), 1, stride);  // [in, out, ≥ K]
  return g.narrow(2, 0, weight.size(2)).transpose(0, 1).contiguous();
}

// The padded input through one convolution per block over its gathered input channels (an empty
// index: all of them), concatenated along the channels.
torch::Tensor convolve_blocks(const torch::Tensor& xp, torch::TensorList weights, const std::vector<torch::Tensor>& gathers,
                              int64_t stride) {
  std::vector<torch::Tensor> parts;
  for (size_t b = 0; b < weights.size(); ++b) parts.push_back(onednn_conv1d(gathered(xp, gathers[b]), weights[b], stride));
  return parts.size() == 1 ? parts[0] : torch::cat(parts, 1);
}

// convolve_blocks of the padded input, with its backward pass as forward convolutions.
class BlockConv : public torch::autograd::Function<BlockConv> {
 public:
  static torch::Tensor forward(AutogradContext* ctx, const torch::Tensor& x, torch::TensorList weights,
                               const std::vector<torch::Tensor>& gathers, int64_t stride, Padding pad) {
    const torch::Tensor xp = padded(x, pad);
    variable_list saved{xp};
    saved.insert(saved.end(), weights.begin(), weights.end());
    ctx->save_for_backward(saved);
    ctx->saved_data["gathers"] = gathers;
    ctx->saved_data["stride"] = stride;
    ctx->saved_data["pad"] = std::vector<int64_t>{pad.left, pad.right, pad.replicate ? 1 : 0, x.size(1), x.size(2)};
    return convolve_blocks(xp, weights, gathers, stride);
  }

  static variable_list backward(AutogradContext* ctx, variable_list grads) {
    const variable_list saved = ctx->get_saved_variables();
    const torch::Tensor& xp = saved[0];
    const std::vector<torch::Tensor> gathers = ctx->saved_data["gathers"].toTensorVector();
    const int64_t stride = ctx->saved_data["stride"].toInt();
    const std::vector<int64_t> p = ctx->saved_data["pad"].toIntVector();
    const Padding pad{p[0], p[1], p[2] != 0};
    const int64_t channels = p[3], frames = p[4];
    const torch::Tensor gy = grads[0].contiguous();
    const size_t blocks = saved.size() - 1;
    variable_list out(blocks + 4);
    const bool need_x = ctx->needs_input_grad(0);
    int64_t row = 0;
    for (size_t b = 0; b < blocks; ++b) {
      const torch::Tensor& w = saved[b + 1];
      const torch::Tensor gyb = gy.narrow(1, row, w.size(0));
      row += w.size(0);
      out[b + 1] = weight_gradient(gyb, xp, gathers[b], w, stride);
      if (!need_x) continue;
      // Only the strided path reads the block's input (oneDNN's backward wants its shape).
      const torch::Tensor gxb = input_gradient(gyb, stride > 1 ? gathered(xp, gathers[b]) : xp, w, stride, pad, frames);
      if (gathers[b].numel() == 0 && blocks == 1) out[0] = gxb;
      else {
        if (!out[0].defined()) out[0] = torch::zeros({xp.size(0), channels, frames}, xp.options());
        if (gathers[b].numel() == 0) out[0].add_(gxb);
        else out[0].index_add_(1, gathers[b], gxb);
      }
    }
    return out;
  }
};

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
                                   int kernel, int stride, bool upsample)
    : neighbours_(std::move(neighbours)), in_(in_channels), out_(out_channels), kernel_(kernel), stride_(stride),
      upsample_(upsample) {
  if (in_ < 1 || out_ < 1 || kernel_ < 1 || kernel_ % 2 == 0 || stride_ < 1)
    throw motion::Error("skeletal convolution: channels, an odd kernel and the stride must be positive");
  if (upsample_ && stride_ != 1) throw motion::Error("skeletal convolution: an upsampling layer has stride 1");
  if (upsample_) make_fold();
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
    full_.push_back(mask.min().item<float>() > 0);
    input_channels_.push_back(inputs == joints ? torch::empty({0}, torch::kLong) : channel_indices(block.inputs, in_));
  }
  bias_ = register_parameter("bias", init_uniform({joints * out_}, 1.0 / std::sqrt(static_cast<double>(in_ * kernel_))));
}

// Output frame 2t + r of the upsampled convolution is Σ_k W[k] up[2t + r + k − p], and each
// up[m] is 3/4 of its nearer input frame plus 1/4 of the next. So phase r's tap on input frame
// t + d is the filter [¼ ¾ ¾ ¼] run along the kernel's taps at stride 2: fold_taps_ taps, the
// first at d = −fold_left_: a row of fold_coefficients_ per phase and tap.
void SkeletalConvImpl::make_fold() {
  const int p = kernel_ / 2;
  int low = 0, high = 0;
  for (int r = 0; r < 2; ++r)
    for (int k = 0; k < kernel_; ++k) {
      const int m = r + k - p, s = m >= 0 ? m / 2 : -((1 - m) / 2);  // floor(m / 2)
      const int far = m - 2 * s == 0 ? s - 1 : s + 1;                  // the input frame with the ¼ share
      low = std::min({low, s, far}), high = std::max({high, s, far});
    }
  fold_left_ = -low, fold_taps_ = high - low + 1;
  // Phase r's tap t is the filter [¼ ¾ ¾ ¼] over the kernel's taps from k = 2t − 2 fold_left_ + p − 1 − r.
  static constexpr float kFilter[4] = {0.25f, 0.75f, 0.75f, 0.25f};
  fold_coefficients_ = torch::zeros({2 * fold_taps_, kernel_});
  auto c = fold_coefficients_.accessor<float, 2>();
  for (int r = 0; r < 2; ++r)
    for (int t = 0; t < fold_taps_; ++t)
      for (int j = 0; j < 4; ++j)
        if (const int k = 2 * t - 2 * fold_left_ + p - 1 - r + j; k >= 0 && k < kernel_) c[r * fold_taps_ + t][k] += kFilter[j];
}

std::vector<torch::Tensor> SkeletalConvImpl::block_weights() const {
  std::vector<torch::Tensor> weights;
  weights.reserve(blocks_.size());
  for (size_t b = 0; b < blocks_.size(); ++b) {
    const torch::Tensor w = full_[b] ? weights_[b] : weights_[b] * masks_[b];
    if (!upsample_) {
      weights.push_back(w);
      continue;
    }
    // [out, in, K] → [out × 2 phases, in, taps], phases interleaved per output channel.
    weights.push_back(FoldTaps::apply(w, fold_coefficients_));
  }
  return weights;
}

torch::Tensor SkeletalConvImpl::forward(const torch::Tensor& x, const torch::Tensor& joint_bias) const {
  const int64_t conv_stride = upsample_ ? 1 : stride_, p = kernel_ / 2;
  const Padding pad = upsample_ ? Padding{fold_left_, fold_taps_ - 1 - fold_left_, true} : Padding{p, p, false};
  torch::Tensor y;
  if (torch::GradMode::is_enabled()) {
    y = BlockConv::apply(x, torch::TensorList(block_weights()), input_channels_, conv_stride, pad);
  } else {
    // Without a graph, the masked (and folded) weights are kept prepacked until a parameter
    // changes: at batch 1 making and reordering them cost more than the convolutions.
    std::vector<int64_t> versions;
    for (size_t b = 0; b < blocks_.size(); ++b) versions.push_back(weights_[b]._version()), versions.push_back(masks_[b]._version());
    if (versions != cached_versions_ || cached_weights_.empty()) {
      cached_weights_.clear();
      for (const torch::Tensor& w : block_weights()) cached_weights_.push_back(prepacked(w, conv_stride));
      cached_versions_ = versions;
    }
    y = convolve_blocks(padded(x, pad), cached_weights_, input_channels_, conv_stride);
  }
  if (upsample_) {
    const int64_t batch = x.size(0), frames = x.size(2);
    y = y.view({batch, -1, 2, frames}).transpose(2, 3).reshape({batch, -1, 2 * frames});
  }
  const torch::Tensor shift = joint_bias.defined() ? (joint_bias + bias_).unsqueeze(-1) : bias_.view({1, -1, 1});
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
  return pairs * in_ * out_ * (upsample_ ? fold_taps_ : kernel_);  // upsampling: two phases of `taps` per two frames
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

torch::Tensor masked_dense_upsampled_conv(const torch::Tensor& x, const torch::Tensor& weight, const torch::Tensor& mask,
                                          const torch::Tensor& bias) {
  const int64_t p = weight.size(2) / 2, margin = (p + 1) / 2, frames = x.size(2);
  const torch::Tensor up = upsample2(torch::replication_pad1d(x, {margin, margin}));
  return torch::conv1d(up.narrow(2, 2 * margin - p, 2 * frames + 2 * p), weight * mask, bias);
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
