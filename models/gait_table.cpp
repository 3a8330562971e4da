// The gait catalogue per body kind. Phases are touchdown times in cycles, leg order as in the body
// plan; phase 0 is the touchdown of the left hind leg (a biped's left foot), so pairs line up.
#include "models/gait.h"
#include "motion/error.h"

namespace puppetry::models {

const char* gait_class_name(GaitClass c) {
  switch (c) {
    case GaitClass::Idle: return "idle";
    case GaitClass::Walk: return "walk";
    case GaitClass::Trot: return "trot";
    case GaitClass::Run: return "run";
    case GaitClass::Sit: return "sit";
  }
  return "?";
}

namespace {

GaitSpec named(const std::string& name, GaitClass c, const std::string& description) {
  GaitSpec s;
  s.name = name;
  s.gait_class = c;
  s.description = description;
  return s;
}

GaitSpec still(const std::string& name, GaitClass c, const std::string& description) {
  GaitSpec s = named(name, c, description);
  s.stepping = false;
  s.froude = 0;
  s.duty_factor = 1;
  s.bob = 0;
  return s;
}

std::vector<GaitSpec> biped_gaits() {
  GaitSpec walk = named("walk", GaitClass::Walk, "walk: double support, vaulting over the stance leg");
  walk.froude = 0.25, walk.duty_factor = 0.62, walk.touchdown = {0, 0.5}, walk.step_height = 0.10;
  walk.bob = 0.022, walk.lean_rad = 0.03, walk.arm_swing_rad = 0.30, walk.elbow_rad = 0.30;
  GaitSpec jog = named("jog", GaitClass::Trot, "jog: a slow run with short flight phases");
  jog.froude = 0.6, jog.duty_factor = 0.42, jog.touchdown = {0, 0.5}, jog.step_height = 0.14;
  jog.bob = 0.03, jog.bouncing = true, jog.crouch = 0.04, jog.lean_rad = 0.08, jog.arm_swing_rad = 0.45, jog.elbow_rad = 1.2;
  GaitSpec run = named("run", GaitClass::Run, "run: long flight phases, the body lowest at mid-stance");
  run.froude = 1.3, run.duty_factor = 0.33, run.touchdown = {0, 0.5}, run.step_height = 0.2;
  run.bob = 0.035, run.bouncing = true, run.crouch = 0.06, run.lean_rad = 0.14, run.arm_swing_rad = 0.6, run.elbow_rad = 1.4;
  return {walk, jog, run, still("idle", GaitClass::Idle, "idle: standing, shifting weight and breathing"),
          still("sit", GaitClass::Sit, "sit: squat down and sit on the floor")};
}

std::vector<GaitSpec> quadruped_gaits() {
  GaitSpec walk = named("walk", GaitClass::Walk, "lateral-sequence walk: LH, LF, RH, RF");
  walk.froude = 0.15, walk.duty_factor = 0.68, walk.touchdown = {0.25, 0.75, 0, 0.5}, walk.step_height = 0.12;
  walk.bob = 0.01;
  GaitSpec trot = named("trot", GaitClass::Trot, "trot: diagonal pairs together");
  trot.froude = 0.5, trot.duty_factor = 0.42, trot.touchdown = {0.5, 0, 0, 0.5}, trot.step_height = 0.15;
  trot.bouncing = true, trot.crouch = 0.03;
  GaitSpec canter = named("canter", GaitClass::Run, "canter, right lead: LH, then RH with LF, then RF");
  canter.froude = 1.2, canter.duty_factor = 0.4, canter.touchdown = {0.3, 0.6, 0, 0.3}, canter.step_height = 0.18;
  canter.bob = 0.03, canter.bob_beats = 1, canter.vaulting = false, canter.crouch = 0.04, canter.spine_flex_rad = 0.08;
  GaitSpec gallop = named("gallop", GaitClass::Run, "rotary gallop: LH, RH, RF, LF, with spine flexion");
  gallop.froude = 2.5, gallop.duty_factor = 0.3, gallop.touchdown = {0.6, 0.5, 0, 0.1}, gallop.step_height = 0.2;
  gallop.bob = 0.03, gallop.bob_beats = 1, gallop.vaulting = false, gallop.crouch = 0.05, gallop.spine_flex_rad = 0.15;
  return {walk, trot, canter, gallop, still("idle", GaitClass::Idle, "idle: standing, shifting weight, tail and head moving"),
          still("sit", GaitClass::Sit, "sit: fold the hind legs and sit on the haunches")};
}

std::vector<GaitSpec> hexapod_gaits() {
  GaitSpec wave = named("wave", GaitClass::Walk, "wave (metachronal) gait: one leg at a time, back to front");
  wave.froude = 0.05, wave.duty_factor = 0.85, wave.touchdown = {2.0 / 6, 5.0 / 6, 1.0 / 6, 4.0 / 6, 0, 3.0 / 6};
  wave.step_height = 0.3, wave.bob = 0;
  GaitSpec tripod = named("tripod", GaitClass::Trot, "alternating tripod: L1, R2, L3 then R1, L2, R3");
  tripod.froude = 0.3, tripod.duty_factor = 0.52, tripod.touchdown = {0, 0.5, 0.5, 0, 0, 0.5};
  tripod.step_height = 0.3, tripod.bob = 0.01;
  return {wave, tripod, still("idle", GaitClass::Idle, "idle: standing, the body swaying a little")};
}

}  // namespace

const std::vector<GaitSpec>& gaits_for(BodyKind kind) {
  static const std::vector<GaitSpec> biped = biped_gaits(), quadruped = quadruped_gaits(), hexapod = hexapod_gaits();
  return kind == BodyKind::Biped ? biped : kind == BodyKind::Quadruped ? quadruped : hexapod;
}

const GaitSpec& find_gait(BodyKind kind, const std::string& name) {
  const std::vector<GaitSpec>& gaits = gaits_for(kind);
  for (const GaitSpec& g : gaits) {
    if (g.name == name) return g;
  }
  for (const GaitSpec& g : gaits) {
    if (gait_class_name(g.gait_class) == name) return g;
  }
  std::string list;
  for (const GaitSpec& g : gaits) list += (list.empty() ? "" : ", ") + g.name;
  throw motion::Error(std::string("gait '") + name + "' is not known for a " + body_kind_name(kind) + " (" + list + ")");
}

}  // namespace puppetry::models
