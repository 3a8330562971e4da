// The autoencoder's speed: a training step (forward + loss + backward + AdamW), inference
// frames/s, one window's latency, and the skeletal convolution against the masked dense one.
// Run: build/bench/bench_retarget [--benchmark_filter=…]; threads from PUPPETRY_THREADS (default 2).
// The reference configuration is SparsePoser's on the CMU human without fingers (25 joints,
// channels 8/16/32/64, kernel 15, distance 2, 3 levels); the dog is MANN's (21 joints).
#include <benchmark/benchmark.h>

#include <cstdlib>

#include "bench_data.h"
#include "motion/bvh.h"
#include "motion/normalise.h"
#include "retarget/adamw.h"
#include "retarget/cpu.h"
#include "retarget/model.h"
#include "retarget/training.h"

namespace {

using namespace puppetry;

using bench::data_file;
using bench::data_root;

retarget::AeModel model_for(const std::string& which) {
  const bool human = which == "cmu";
  const std::string file = data_root() + (human ? "/cmu-cgspeed-mb/02_01.bvh" : "/mann-dog/bvh/D1_001_KAN01_001.bvh");
  const motion::Motion m = motion::normalise(motion::read_bvh(file));
  retarget::ModelSpec spec = retarget::spec_for(m, which);
  spec.network.channels = {8, 16, 32, 64};
  spec.network.kernel = 15;  // SparsePoser's, so the figures compare with its implementation's
  torch::manual_seed(1);
  return retarget::make_model(spec);
}

void set_threads() {
  const char* env = std::getenv("PUPPETRY_THREADS");
  retarget::set_cpu_threads(env && *env ? std::atoi(env) : 2);
}

torch::Tensor random_features(const retarget::AeModel& m, int batch, int frames) {
  return torch::randn({batch, static_cast<int64_t>(m.joints.size() + 1) * 8, frames});
}

torch::Tensor zero_offsets(const retarget::AeModel& m, int batch) {
  return torch::zeros({batch, static_cast<int64_t>(m.joints.size() + 1) * 3});
}

// One step as train-ae takes it: forward, MSE + root term, backward, its AdamW update.
void BM_TrainStep(benchmark::State& state, const std::string& which) {
  set_threads();
  retarget::AeModel m = model_for(which);
  const int batch = static_cast<int>(state.range(0));
  const torch::Tensor x = random_features(m, batch, 64), offsets = zero_offsets(m, batch);
  retarget::AdamW adam(m.net->named_parameters());
  for (auto _ : state) {
    adam.zero_grad();
    const torch::Tensor y = m.net->forward(x, offsets);
    const torch::Tensor loss = torch::mse_loss(y, x) + 10 * torch::mse_loss(y.narrow(1, 0, 8), x.narrow(1, 0, 8));
    loss.backward();
    adam.step(1e-3, 1e-4);
  }
  state.counters["windows/s"] = benchmark::Counter(static_cast<double>(batch) * state.iterations(), benchmark::Counter::kIsRate);
}

void BM_Inference(benchmark::State& state, const std::string& which) {
  set_threads();
  const retarget::AeModel m = model_for(which);
  const int batch = static_cast<int>(state.range(0));
  const torch::Tensor x = random_features(m, batch, 64), offsets = zero_offsets(m, batch);
  torch::InferenceMode inference;
  for (auto _ : state) benchmark::DoNotOptimize(m.net->forward(x, offsets));
  state.counters["frames/s"] = benchmark::Counter(64.0 * batch * state.iterations(), benchmark::Counter::kIsRate);
}

// The decoder's finest convolution (the widest skeleton), forward + backward, both ways.
void BM_Convolution(benchmark::State& state, const std::string& which, bool masked_dense) {
  set_threads();
  const retarget::AeModel m = model_for(which);
  const std::vector<retarget::SkeletalConv> convs = m.net->convolutions();
  const int level = static_cast<int>(state.range(1));
  const retarget::SkeletalConv conv = convs[convs.size() / 2 + level];  // encoder convolutions come first
  const int batch = static_cast<int>(state.range(0));
  const int64_t in = conv->dense_mask().size(1), frames = 64 >> level;
  // A decoder convolution upsamples: its input has half the frames, and the reference is upsample + masked dense.
  const torch::Tensor x = torch::randn({batch, in, conv->upsample() ? frames / 2 : frames}, torch::requires_grad());
  const torch::Tensor weight = conv->dense_weight().detach().requires_grad_(), mask = conv->dense_mask();
  for (auto _ : state) {
    torch::Tensor y;
    if (!masked_dense) y = conv->forward(x);
    else if (conv->upsample()) y = retarget::masked_dense_upsampled_conv(x, weight, mask, conv->bias());
    else y = retarget::masked_dense_conv(x, weight, mask, conv->bias(), 1);
    y.sum().backward();
  }
  state.counters["useful GMAC/s"] = benchmark::Counter(
      3.0 * conv->useful_macs_per_frame() * frames * batch * state.iterations() / 1e9, benchmark::Counter::kIsRate);
  const double useful = static_cast<double>(conv->useful_macs_per_frame());
  state.counters["executed/useful"] =
      (masked_dense ? mask.numel() / mask.sum().item<double>() : conv->executed_macs_per_frame() / useful);
}

}  // namespace

BENCHMARK_CAPTURE(BM_TrainStep, cmu, std::string("cmu"))->Arg(64)->Arg(256)->Unit(benchmark::kMillisecond)->MinTime(5);
BENCHMARK_CAPTURE(BM_TrainStep, dog, std::string("dog"))->Arg(64)->Arg(256)->Unit(benchmark::kMillisecond)->MinTime(5);
BENCHMARK_CAPTURE(BM_Inference, cmu, std::string("cmu"))->Arg(256)->Arg(1)->Unit(benchmark::kMillisecond)->MinTime(3);
BENCHMARK_CAPTURE(BM_Inference, dog, std::string("dog"))->Arg(256)->Arg(1)->Unit(benchmark::kMillisecond)->MinTime(3);
BENCHMARK_CAPTURE(BM_Convolution, cmu_sparse, std::string("cmu"), false)
    ->Args({256, 0})->Args({256, 1})->Args({256, 2})->Unit(benchmark::kMillisecond)->MinTime(3);
BENCHMARK_CAPTURE(BM_Convolution, cmu_masked_dense, std::string("cmu"), true)
    ->Args({256, 0})->Args({256, 1})->Args({256, 2})->Unit(benchmark::kMillisecond)->MinTime(3);
BENCHMARK_MAIN();
