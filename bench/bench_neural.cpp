// Neural retargeting cost (issue 17: retarget ≤ 1 s per 10 s clip; a live loop ≤ 2 ms a frame, one
// core): lst on the longest shared clips, and one 64-frame window through encoder, transfer and
// decoder, the unit a live loop pays per hop. Needs trained models: $PUPPETRY_MODELS (else
// out/models beside the repository, the demo's). Run: taskset -c 0 build/bench/bench_neural.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

#include "bench_data.h"
#include "models/creature.h"
#include "models/gait.h"
#include "motion/bvh.h"
#include "motion/normalise.h"
#include "retarget/cpu.h"
#include "motion/edit.h"
#include "retarget/neural_retarget.h"
#include "retarget/stream.h"
#include "transfer/source.h"

using namespace puppetry;

namespace {

using puppetry::bench::source_of;

std::string models_dir() {
  const char* env = std::getenv("PUPPETRY_MODELS");
  return env && *env ? env : std::string(PUPPETRY_SOURCE_DIR) + "/out/models";
}

// The lst models between two creatures, or false with the benchmark skipped.
bool load(benchmark::State& state, retarget::NeuralModels& m, const std::string& from, const std::string& to) {
  retarget::set_cpu_threads(1);
  try {
    m = retarget::load_neural_models(models_dir(), "lst", from, to);
    return true;
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return false;
  }
}

void lst(benchmark::State& state, const std::string& rel, const std::string& from, const std::string& to, const std::string& contacts) {
  retarget::NeuralModels m;
  if (!load(state, m, from, to)) return;
  const transfer::Source s = source_of(rel, from);
  transfer::RetargetOptions o;
  o.method = "lst", o.threads = 1, o.contacts = contacts;
  for (auto _ : state) benchmark::DoNotOptimize(retarget::retarget_neural(s.motion, s.body, m, o).motion.rotations.data());
  state.counters["s_per_10s_source"] = benchmark::Counter(static_cast<double>(state.iterations()) * s.motion.duration_s() / 10,
                                                          benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["source_s"] = s.motion.duration_s();
}

// One window of the source autoencoder's length through encoder, transfer and decoder.
void window(benchmark::State& state, const std::string& from, const std::string& to) {
  retarget::NeuralModels m;
  if (!load(state, m, from, to)) return;
  torch::InferenceMode inference;
  const int64_t W = m.target.spec.window_frames, n = m.map.spec.frames_per_latent;
  const int64_t channels = (static_cast<int64_t>(m.source.joints.size()) + 1) * retarget::kDualQuatChannels;
  const torch::Tensor x = torch::zeros({1, channels, W});
  const torch::Tensor condition = torch::zeros({1, retarget::condition_channels(static_cast<int>(n)), W / n});
  const torch::Tensor bones = torch::zeros({1, (static_cast<int64_t>(m.target.joints.size()) + 1) * retarget::kOffsetChannels});
  for (auto _ : state) {
    const torch::Tensor latent = m.source.net->encode(m.source.net->primal_of(m.source.net->normalise(x)));
    benchmark::DoNotOptimize(m.target.net->decode(m.map.net->forward(latent, condition), m.target.net->normalise_offsets(bones)).data_ptr());
  }
  state.counters["frames"] = static_cast<double>(W);
}

// The live loop: a 60 fps built-in human walk pushed frame by frame, time per source frame.
void stream(benchmark::State& state) {
  retarget::NeuralModels m;
  if (!load(state, m, "human", "dog")) return;
  models::GaitOptions g;
  g.seconds = 20, g.fps = 60;
  const motion::Motion walk = models::generate_gait(models::load_creature("human"), g).motion;
  std::vector<motion::Motion> frames;
  for (int f = 0; f < walk.frame_count(); ++f) frames.push_back(motion::crop(walk, f, f + 1));
  transfer::RetargetOptions o;
  o.method = "lst";
  size_t next = 0;
  std::unique_ptr<retarget::StreamRetargeter> live;
  for (auto _ : state) {
    if (!live || next == frames.size()) live = std::make_unique<retarget::StreamRetargeter>(m, walk.skeleton, walk.frame_time_s, o), next = 0;
    benchmark::DoNotOptimize(live->push(frames[next++]).size());
  }
  state.counters["latency_frames"] = live ? live->latency_frames() : 0;
}

}  // namespace

BENCHMARK(stream)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(lst, cmu_09_12_to_dog, "cmu-cgspeed-mb/09_12.bvh", "human", "dog", "source")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(lst, cmu_09_12_to_dog_own_contacts, "cmu-cgspeed-mb/09_12.bvh", "human", "dog", "own")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(lst, mann_d1_001_to_human, "mann-dog/bvh/D1_001_KAN01_001.bvh", "dog", "human", "source")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(window, human_to_dog, "human", "dog")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(window, dog_to_human, "dog", "human")->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
