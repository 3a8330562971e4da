// Procedural gaits: 10 s at 60 fps for each built-in creature (target: under 20 ms on one core),
// and the contact labelling the tests and reports run on every clip.
#include <benchmark/benchmark.h>

#include "models/creature.h"
#include "models/gait.h"
#include "motion/contacts.h"

namespace {

using namespace puppetry;

void gait(benchmark::State& state, const std::string& creature, const std::string& name) {
  const models::Creature c = models::load_creature(creature);
  models::GaitOptions o;
  o.gait = name;
  o.seconds = 10;
  o.fps = 60;
  for (auto _ : state) benchmark::DoNotOptimize(models::generate_gait(c, o));
  state.counters["frames/s"] = benchmark::Counter(600.0 * state.iterations(), benchmark::Counter::kIsRate);
}

void contacts(benchmark::State& state, const std::string& creature, const std::string& name) {
  const models::Creature c = models::load_creature(creature);
  models::GaitOptions o;
  o.gait = name;
  const motion::Motion m = models::generate_gait(c, o).motion;
  const motion::Roles roles = c.roles();
  for (auto _ : state) benchmark::DoNotOptimize(motion::label_contacts(m, roles));
}

BENCHMARK_CAPTURE(gait, human_walk, "human", "walk")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(gait, human_sit, "human", "sit")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(gait, dog_trot, "dog", "trot")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(gait, dog_gallop, "dog", "gallop")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(gait, hexapod_tripod, "hexapod", "tripod")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(contacts, dog_trot, "dog", "trot")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
