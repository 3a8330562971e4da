// Motions made by code for tests that need no data: built-in creatures' procedural gaits.
#pragma once
#include "models/creature.h"
#include "models/gait.h"

namespace puppetry::test {

// The built-in human (22 joints, meters, Y-up, facing +Z) walking at 60 fps.
inline motion::Motion human_walk(double seconds = 4) {
  models::GaitOptions o;
  o.gait = "walk";
  o.seconds = seconds;
  return models::generate_gait(models::load_creature("human"), o).motion;
}

}  // namespace puppetry::test
