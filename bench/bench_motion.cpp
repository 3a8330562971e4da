// BVH parse throughput (MB/s), FK throughput (joint-frames/s) and whole-skeleton IK (frames/s) on the
// largest shared files, one core.
// Run: build/bench/bench_motion [--benchmark_filter=…]. Without ../shared/data it uses the built-in walk.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "bench_data.h"
#include "motion/bvh.h"
#include "motion/file_io.h"
#include "motion/fk.h"
#include "motion/ik.h"
#include "motion/normalise.h"
#include "motion/roles.h"
#include "models/creature.h"
#include "models/gait.h"

using namespace puppetry::motion;

namespace {

using puppetry::bench::data_file;

// The file's text, or a 60 s built-in walk written as BVH when the shared data is absent.
std::string bvh_text(const std::string& rel) {
  const std::string path = data_file(rel);
  if (!path.empty()) return read_file(path);
  puppetry::models::GaitOptions o;
  o.seconds = 60;
  return format_bvh(puppetry::models::generate_gait(puppetry::models::load_creature("human"), o).motion);
}

void parse(benchmark::State& state, const std::string& rel) {
  const std::string text = bvh_text(rel);
  for (auto _ : state) benchmark::DoNotOptimize(parse_bvh(text, rel));
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(text.size()));
}

void fk(benchmark::State& state, const std::string& rel) {
  const Motion m = parse_bvh(bvh_text(rel), rel);
  Poses out;
  for (auto _ : state) {
    forward_kinematics(m, Space::World, out);
    benchmark::DoNotOptimize(out.positions.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * m.frame_count() * m.joint_count());
}

void format(benchmark::State& state, const std::string& rel) {
  const Motion m = parse_bvh(bvh_text(rel), rel);
  size_t bytes = 0;
  for (auto _ : state) {
    const std::string s = format_bvh(m);
    bytes = s.size();
    benchmark::DoNotOptimize(s.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * bytes));
}

// The case reconstruct pins: every joint a few degrees off (as a decoder leaves them), the detected
// end effectors' true places as targets. Each iteration solves every frame from the same start.
void ik(benchmark::State& state, const std::string& rel) {
  const Motion truth = normalise(parse_bvh(bvh_text(rel), rel));
  Motion off = truth;
  for (int f = 0; f < truth.frame_count(); ++f)
    for (int j = 1; j < truth.joint_count(); ++j)
      off.rotation(f, j) = normalize(mul(truth.rotation(f, j), from_angle_axis(0.1, Vec3(1, j % 3, 2).normalized())));
  IkTargets targets;
  for (const Effector& e : detect_roles(truth).effectors) targets.joints.push_back(e.joint);
  const Poses poses = forward_kinematics(truth);
  double low_m = 1e9, high_m = -1e9;
  for (int f = 0; f < truth.frame_count(); ++f)
    for (int j : targets.joints) {
      targets.positions_m.push_back(poses.position(f, j));
      low_m = std::min(low_m, poses.position(f, j).y()), high_m = std::max(high_m, poses.position(f, j).y());
    }
  IkOptions options;
  // As reconstruct weighs it, 5 per body height; the height here is the effectors' vertical extent.
  options.position_weight_per_m = 5 / (high_m - low_m);
  options.threads = static_cast<int>(state.range(0));
  IkSummary summary;
  for (auto _ : state) {
    Motion m = off;
    summary = solve_ik(m, targets, options);
    benchmark::DoNotOptimize(m.rotations.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * truth.frame_count());
  state.counters["targets"] = static_cast<double>(targets.joints.size());
  state.counters["iterations_per_frame"] = static_cast<double>(summary.iterations) / summary.frames;
  state.counters["max_miss_mm"] = summary.max_miss_m * 1e3;
}

}  // namespace

BENCHMARK_CAPTURE(parse, cmu_09_12, std::string("cmu-cgspeed-mb/09_12.bvh"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(parse, mann_D1_001, std::string("mann-dog/bvh/D1_001_KAN01_001.bvh"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(parse, cc0_horse_Turn_Left, std::string("mesh2motion-cc0/bvh/horse_Turn_Left.bvh"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(fk, cmu_09_12, std::string("cmu-cgspeed-mb/09_12.bvh"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(fk, mann_D1_001, std::string("mann-dog/bvh/D1_001_KAN01_001.bvh"))->Unit(benchmark::kMillisecond);
// Argument: threads (run 2 without taskset).
BENCHMARK_CAPTURE(ik, cmu_09_12, std::string("cmu-cgspeed-mb/09_12.bvh"))->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(ik, mann_D1_001, std::string("mann-dog/bvh/D1_001_KAN01_001.bvh"))->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(format, cmu_09_12, std::string("cmu-cgspeed-mb/09_12.bvh"))->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
