// Built by scripts/test.sh against an installed Puppetry: proves find_package(puppetry) works.
#include <metrics/gait_timing.h>
#include <models/creature.h>
#include <models/gait.h>
#include <motion/bvh.h>
#include <transfer/retarget.h>
#include <transfer/source.h>
#include <validate/plausibility.h>
#include <validate/subject.h>
#include <view/gl_context.h>
#include <view/render.h>

#include <cstdio>

int main() {
  puppetry::models::GaitOptions o;
  o.gait = "trot";
  o.seconds = 2;
  const puppetry::motion::Motion m = puppetry::models::generate_gait(puppetry::models::load_creature("dog"), o).motion;
  const puppetry::motion::Motion back = puppetry::motion::parse_bvh(puppetry::motion::format_bvh(m));
  std::printf("installed puppetry: a %d-frame dog trot round-tripped\n", back.frame_count());
  // The installed transfer library: the trot onto the human.
  const puppetry::transfer::Source source = puppetry::transfer::prepare_source(m, "trot", "", "dog");
  const puppetry::transfer::Body human = puppetry::transfer::load_body("human");
  const puppetry::transfer::RetargetResult r =
      puppetry::transfer::retarget(source.motion, source.body, human, puppetry::transfer::correspond(source.body, human), {});
  std::printf("installed puppetry: the trot retargeted onto the human, %d frames\n", r.motion.frame_count());
  // The installed validation library, without the rollouts.
  puppetry::validate::AnalysisOptions no_sim;
  no_sim.simulate = false;
  const puppetry::models::Creature dog = puppetry::models::load_creature("dog");
  const puppetry::validate::ClipAnalysis a = puppetry::validate::analyse_clip(m, puppetry::models::body_spec(dog), dog.roles(), no_sim);
  std::printf("installed puppetry: the trot validated, %s\n", puppetry::validate::verdict_name(a.verdict));
  // The installed view library: a frame of the trot offscreen, where there is OpenGL.
  int drawn = 0;
  try {
    puppetry::view::OffscreenGl gl;
    const puppetry::view::Stage stage = puppetry::view::make_stage(puppetry::validate::subject_of(m, "dog", "trot"), nullptr, "trot");
    puppetry::view::RenderOptions ro;
    ro.width = 64, ro.height = 48;
    drawn = puppetry::view::render_frames(stage, ro, [](int, const puppetry::view::Image& i) { return i.width != 64; });
    std::printf("installed puppetry: the trot drawn offscreen with %s\n", gl.description().c_str());
  } catch (const puppetry::view::Unavailable& e) {
    std::printf("installed puppetry: no rendering here (%s)\n", e.what());
    drawn = 1;
  }
  return back.frame_count() == m.frame_count() && r.motion.frame_count() > 0 && !a.metrics.empty() && drawn == 1 ? 0 : 1;
}
