// A MuJoCo model and data made from generated MJCF, loaded from memory, with the mapping back
// to the skeleton it came from.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "models/mjcf.h"
#include "motion/error.h"
#include "motion/motion.h"

namespace puppetry::sim {

// Bad models and mismatched motions are bad input, like the rest of the motion family.
using Error = motion::Error;

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// MuJoCo's default error handler exits the process; this one throws Error instead. Installed by
// everything in sim/ before it calls MuJoCo (idempotent).
void install_mujoco_error_handler();

// Whether `body` is `ancestor` or hangs below it in the model's body tree.
bool in_subtree(const mjModel* model, int body, int ancestor);

// Compiles MJCF text held in memory (through MuJoCo's virtual file system). Throws Error with
// MuJoCo's message, naming `name`.
ModelPtr load_mjcf(const std::string& xml, const std::string& name = "model.xml");

struct Creature {
  models::MjcfModel mjcf;
  ModelPtr model;
  std::vector<int> body_of_joint;   // skeleton joint → MuJoCo body id
  std::vector<int> sole_site;       // per foot of the spec → MuJoCo site id
  std::vector<int> sole_geom;       // per foot of the spec → MuJoCo geom id
  int floor_geom = -1;
  std::vector<int> foot_of_geom;    // MuJoCo geom id → the foot whose sole it is, or -1
  // The geom a contact presses against the floor, or -1 when the floor is not in it.
  int on_floor(const mjContact& contact) const {
    return contact.geom1 == floor_geom ? contact.geom2 : contact.geom2 == floor_geom ? contact.geom1 : -1;
  }
  // Builds and loads the model; checks that the model's layout matches the spec.
  static Creature build(const models::BodySpec& spec, const models::MjcfOptions& options = {});
};

// The "model/motion mismatch" self-test: with frame `frame`'s qpos, every body sits where the
// motion's FK puts its joint, within `tolerance_m`. Throws Error naming the worst joint otherwise.
void check_model_matches_motion(const Creature& creature, const motion::Motion& motion, int frame = 0,
                                double tolerance_m = 0.001);

}  // namespace puppetry::sim
