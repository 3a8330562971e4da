// BVH parse throughput (MB/s) and FK throughput (joint-frames/s) on the largest shared files, one core.
// Run: build/bench/bench_motion [--benchmark_filter=…]. Without ../shared/data it uses the built-in walk.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

#include "motion/bvh.h"
#include "motion/file_io.h"
#include "motion/fk.h"
#include "models/creature.h"
#include "models/gait.h"

using namespace puppetry::motion;

namespace {

std::string data_file(const std::string& rel) {
  const char* env = std::getenv("PUPPETRY_DATA");
  const std::string root = env && *env ? env : std::string(PUPPETRY_SOURCE_DIR) + "/../shared/data";
  const std::string path = root + "/" + rel;
  return std::filesystem::exists(path) ? path : "";
}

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

}  // namespace

BENCHMARK_CAPTURE(parse, cmu_09_12, std::string("cmu-cgspeed-mb/09_12.bvh"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(parse, mann_D1_001, std::string("mann-dog/bvh/D1_001_KAN01_001.bvh"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(parse, cc0_horse_Turn_Left, std::string("mesh2motion-cc0/bvh/horse_Turn_Left.bvh"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(fk, cmu_09_12, std::string("cmu-cgspeed-mb/09_12.bvh"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(fk, mann_D1_001, std::string("mann-dog/bvh/D1_001_KAN01_001.bvh"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(format, cmu_09_12, std::string("cmu-cgspeed-mb/09_12.bvh"))->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
