// Physics: inverse dynamics (frames/s) and forward PD tracking (steps/s) against bare mj_step on
// the same model, for the built-in dog and human.
#include <benchmark/benchmark.h>

#include "models/creature.h"
#include "models/gait.h"
#include "sim/dynamics.h"
#include "sim/tracking.h"

namespace {

using namespace puppetry;

struct Setup {
  models::Creature creature;
  sim::Creature model;
  motion::Motion motion;
  motion::ContactLabels labels;
};

Setup setup(const std::string& creature) {
  Setup s{models::load_creature(creature), {}, {}, {}};
  models::MjcfOptions mo;
  mo.self_collision = false;
  s.model = sim::Creature::build(models::body_spec(s.creature), mo);
  models::GaitOptions o;
  o.seconds = 10;
  s.motion = models::generate_gait(s.creature, o).motion;
  s.labels = motion::label_contacts(s.motion, s.creature.roles());
  return s;
}

void inverse_dynamics(benchmark::State& state, const std::string& creature) {
  const Setup s = setup(creature);
  for (auto _ : state) benchmark::DoNotOptimize(sim::inverse_dynamics(s.model, s.motion, s.labels));
  state.counters["frames/s"] = benchmark::Counter(600.0 * state.iterations(), benchmark::Counter::kIsRate);
}

void tracking(benchmark::State& state, const std::string& creature) {
  const Setup s = setup(creature);
  const std::vector<double> torques = sim::inverse_dynamics(s.model, s.motion, s.labels).hinge_torque_nm;
  sim::TrackingOptions o;
  o.assist = true;
  for (auto _ : state) benchmark::DoNotOptimize(sim::track(s.model, s.motion, o, &torques, &s.labels));
  // Simulated seconds per wall-clock second: the real-time factor (the 10 s clip, whatever the substeps).
  state.counters["x_realtime"] = benchmark::Counter(10.0 * state.iterations(), benchmark::Counter::kIsRate);
}

// The floor under everything: mj_step alone, actuators holding the first frame's pose.
void bare_step(benchmark::State& state, const std::string& creature) {
  const Setup s = setup(creature);
  const mjModel* m = s.model.model.get();
  sim::DataPtr d(mj_makeData(m));
  const std::vector<double> qpos = models::motion_qpos(s.motion, s.model.mjcf);
  std::copy_n(qpos.data(), m->nq, d->qpos);
  for (int i = 0; i < m->nu; ++i) d->ctrl[i] = qpos[7 + i];
  for (auto _ : state) mj_step(m, d.get());
  state.counters["steps/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["x_realtime"] = benchmark::Counter(m->opt.timestep * state.iterations(), benchmark::Counter::kIsRate);
}

BENCHMARK_CAPTURE(inverse_dynamics, dog_walk, "dog")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(inverse_dynamics, human_walk, "human")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(tracking, dog_walk, "dog")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(tracking, human_walk, "human")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bare_step, dog, "dog");
BENCHMARK_CAPTURE(bare_step, human, "human");

}  // namespace

BENCHMARK_MAIN();
