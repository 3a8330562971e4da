// Retargeting cost (issue 16: ≤ 0.5 s per 10 s of source on one core, validation apart): the
// kinematic and gait methods on the longest shared clips, human → dog, dog → human, human → hexapod.
// Run: taskset -c 0 build/bench/bench_transfer. Without ../shared/data it uses a 20 s built-in walk.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

#include "bench_data.h"
#include "models/creature.h"
#include "models/gait.h"
#include "motion/bvh.h"
#include "motion/normalise.h"
#include "transfer/retarget.h"
#include "transfer/source.h"

using namespace puppetry;

namespace {

using puppetry::bench::source_of;

void retarget(benchmark::State& state, const std::string& rel, const std::string& from, const std::string& to,
              const std::string& method) {
  const transfer::Source s = source_of(rel, from);
  const transfer::Body target = transfer::load_body(to);
  const transfer::Correspondence c = transfer::correspond(s.body, target);
  transfer::RetargetOptions o;
  o.method = method;
  o.threads = 1;
  for (auto _ : state) benchmark::DoNotOptimize(transfer::retarget(s.motion, s.body, target, c, o).motion.rotations.data());
  // Seconds per 10 s of source: the rate of 10-s units of source retargeted, inverted.
  state.counters["s_per_10s_source"] = benchmark::Counter(static_cast<double>(state.iterations()) * s.motion.duration_s() / 10,
                                                          benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["source_s"] = s.motion.duration_s();
}

}  // namespace

BENCHMARK_CAPTURE(retarget, cmu_09_12_to_dog_kinematic, "cmu-cgspeed-mb/09_12.bvh", "human", "dog", "kinematic")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(retarget, cmu_09_12_to_dog_gait, "cmu-cgspeed-mb/09_12.bvh", "human", "dog", "gait")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(retarget, cmu_09_12_to_hexapod_kinematic, "cmu-cgspeed-mb/09_12.bvh", "human", "hexapod", "kinematic")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(retarget, mann_d1_001_to_human_kinematic, "mann-dog/bvh/D1_001_KAN01_001.bvh", "dog", "human", "kinematic")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(retarget, mann_d1_001_to_human_gait, "mann-dog/bvh/D1_001_KAN01_001.bvh", "dog", "human", "gait")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(retarget, mann_d1_047z_to_human_kinematic, "mann-dog/bvh/D1_047z_KAN01_004.bvh", "dog", "human", "kinematic")->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
