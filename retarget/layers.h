// Skeleton-aware layers over tensors laid out [batch, joints × channels, frames], joint-major:
// a joint's channels are contiguous. A joint only ever mixes with its neighbours.
#pragma once
#include <torch/torch.h>

#include <vector>

namespace puppetry::retarget {

// Joints of one convolution that run as one dense (masked) convolution: a contiguous run of
// output joints and the union of their neighbours as inputs.
struct ConvBlock {
  int first = 0, count = 0;  // output joints [first, first + count)
  std::vector<int> inputs;   // ascending
};

// Cuts the joints into contiguous blocks minimising Σ (count × inputs + overhead_pairs): each
// block costs its joint pairs plus a fixed charge per convolution call, in joint pairs.
std::vector<ConvBlock> conv_blocks(const std::vector<std::vector<int>>& neighbours, int overhead_pairs = 4);

// Temporal convolution (zero padding kernel / 2, `stride`) in which output joint j sees only the
// input joints in neighbours[j]. It runs one dense convolution per block of conv_blocks(), so
// it multiplies by zero only inside a block, not across the whole skeleton as a masked dense
// convolution does (SAN, SparsePoser): about 2–4× less work on a 25-joint skeleton. Its backward
// pass is forward convolutions too (oneDNN's own backward ran 1.5–3× slower than its forward).
//
// With `upsample`, the layer convolves its input ×2 linearly upsampled (the decoder's step), as
// the exact polyphase equivalent: two (kernel + 3) / 2-tap convolutions on the input, 0.6× the
// work at kernel 15. Beyond the clip's ends the upsampled signal continues its end frames instead
// of being zero-padded (masked_dense_upsampled_conv is the reference).
class SkeletalConvImpl : public torch::nn::Module {
 public:
  SkeletalConvImpl(std::vector<std::vector<int>> neighbours, int in_channels, int out_channels, int kernel, int stride,
                   bool upsample = false);
  // x [B, J × in, T] → [B, J × out, T / stride] (2T with upsample); `joint_bias` [B, J × out] is
  // added (may be undefined).
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& joint_bias = {}) const;

  // The same layer as one dense weight [J × out, J × in, K] (zeros outside the neighbourhoods),
  // built differentiably from the block weights, and its 0/1 mask: the reference formulation.
  torch::Tensor dense_weight() const;
  torch::Tensor dense_mask() const;
  const torch::Tensor& bias() const { return bias_; }
  int joints() const { return static_cast<int>(neighbours_.size()); }
  int stride() const { return stride_; }
  int kernel() const { return kernel_; }
  bool upsample() const { return upsample_; }
  const std::vector<ConvBlock>& blocks() const { return blocks_; }
  // Multiply-accumulates per output frame and batch item: executed, and useful (the masked dense
  // formulation's non-zero ones: neighbours only, the full kernel on the upsampled signal).
  long long executed_macs_per_frame() const;
  long long useful_macs_per_frame() const;

 private:
  std::vector<std::vector<int>> neighbours_;
  int in_, out_, kernel_, stride_;
  bool upsample_;
  std::vector<ConvBlock> blocks_;
  std::vector<torch::Tensor> weights_, masks_, input_channels_;
  std::vector<bool> full_;  // the block's mask is all ones: every input joint neighbours every output joint
  torch::Tensor bias_;
  void make_fold();
  std::vector<torch::Tensor> block_weights() const;  // masked, and folded when upsampling
  int fold_left_ = 0, fold_taps_ = 0;  // upsample: see make_fold()
  torch::Tensor fold_coefficients_;    // [2 × fold_taps_, kernel]: the polyphase taps from the kernel's
  // block_weights() as of these parameter versions, prepacked for oneDNN, for forward passes
  // without a graph (not thread-safe: one forward at a time per layer).
  mutable std::vector<torch::Tensor> cached_weights_;
  mutable std::vector<int64_t> cached_versions_;
};
TORCH_MODULE(SkeletalConv);

// The masked dense convolution SkeletalConv replaces, for tests and benchmarks.
torch::Tensor masked_dense_conv(const torch::Tensor& x, const torch::Tensor& weight, const torch::Tensor& mask,
                                const torch::Tensor& bias, int stride);
// Its upsampling form: the input ×2 upsampled (upsample2), continued by its end frames beyond the
// clip, then convolved without padding.
torch::Tensor masked_dense_upsampled_conv(const torch::Tensor& x, const torch::Tensor& weight, const torch::Tensor& mask,
                                          const torch::Tensor& bias);

// Per-joint linear map in which joint j sees only neighbours[j]: x [B, J × in] → [B, J × out].
// Small (the static encoder's), so a masked dense matrix.
class SkeletalLinearImpl : public torch::nn::Module {
 public:
  SkeletalLinearImpl(const std::vector<std::vector<int>>& neighbours, int in_channels, int out_channels);
  torch::Tensor forward(const torch::Tensor& x) const;

 private:
  torch::Tensor weight_, mask_, bias_;
};
TORCH_MODULE(SkeletalLinear);

// Pooling and unpooling between levels as a [to joints, from joints] averaging matrix applied
// per channel: x [B, from × C, T] (or [B, from × C]) → [B, to × C, …].
torch::Tensor joint_average(const torch::Tensor& x, const torch::Tensor& matrix, int channels);
// Row j averages the joints sources[j] of a level with `from_joints` joints.
torch::Tensor averaging_matrix(const std::vector<std::vector<int>>& sources, int from_joints);

// ×2 linear upsampling in time (half-pixel centres, edges clamped).
torch::Tensor upsample2(const torch::Tensor& x);

}  // namespace puppetry::retarget
