// Offscreen rendering (EGL, no display): a frame of the dog's view (simulated body, ghost, labels)
// drawn and read back, by size and by what costs the software rasteriser most (multisampling,
// shadows); the scene building alone; PNG encoding. The window's rate comes from `puppetry view
// --frames N --quit` under Xvfb (bench/README.md).
#include <benchmark/benchmark.h>

#include "models/creature.h"
#include "models/gait.h"
#include "validate/subject.h"
#include "view/gl_context.h"
#include "view/render.h"

namespace {

using namespace puppetry;

view::Stage dog_stage() {
  const models::Creature dog = models::load_creature("dog");
  models::GaitOptions o;
  o.seconds = 4;
  return view::make_stage(validate::subject_of(models::generate_gait(dog, o).motion, "dog", "dog-walk"), nullptr, "dog walk");
}

struct Fixture {
  view::OffscreenGl gl;
  view::Stage stage = dog_stage();
  view::Rollout rollout{*stage.target, view::RolloutMode::Plain};
  view::SceneBuilder builder{stage};
  sim::DataPtr d{mj_makeData(stage.target->creature.model.get())};
  int frame = 0;
  void next() {
    frame = (frame + 1) % stage.target->frames();
    rollout.state_at(frame, d.get());
    builder.aim(view::CameraMode::Follow, frame);
    builder.build({frame, d.get(), &rollout}, {});
  }
};

Fixture& fixture() {
  static Fixture f;
  f.rollout.simulate_to(f.stage.target->frames() - 1);  // the physics out of the timing
  return f;
}

void draw(benchmark::State& state) {
  Fixture& f = fixture();
  view::RenderQuality q;
  q.samples = static_cast<int>(state.range(2));
  q.shadows = state.range(3) != 0;
  if (q.shadows) q.shadow_size = static_cast<int>(state.range(3));
  view::Renderer renderer(f.stage, static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), q);
  for (auto _ : state) {
    f.next();
    benchmark::DoNotOptimize(renderer.draw(f.builder.scene(), "1.00 s"));
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void build_scene(benchmark::State& state) {
  Fixture& f = fixture();
  for (auto _ : state) f.next();
  state.counters["scenes/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void encode_png(benchmark::State& state) {
  Fixture& f = fixture();
  view::Renderer renderer(f.stage, 640, 480);
  f.next();
  const view::Image image = renderer.draw(f.builder.scene());
  for (auto _ : state) benchmark::DoNotOptimize(view::png_bytes(image));
  state.counters["images/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

}  // namespace

// width, height, multisamples, shadow map pixels (0: no shadows)
BENCHMARK(draw)->ArgNames({"w", "h", "msaa", "shadow"})
    ->Args({640, 480, 4, 2048})->Args({640, 480, 0, 2048})->Args({640, 480, 0, 1024})->Args({640, 480, 0, 0})
    ->Args({1280, 720, 4, 2048})->Args({1280, 720, 0, 2048})->Args({1280, 720, 0, 1024})->Args({1280, 720, 0, 0})
    ->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK(build_scene)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(encode_png)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
