#include "sim/model.h"

#include <cstring>

#include "motion/fk.h"

namespace puppetry::sim {

void install_mujoco_error_handler() {
  static const bool installed = [] {
    mju_user_error = [](const char* message) { throw Error(std::string("MuJoCo: ") + message); };
    // Warnings are counted in mjData::warning (the rollouts read them); printing them would only
    // interleave with the reports.
    mju_user_warning = [](const char*) {};
    return true;
  }();
  (void)installed;
}

bool in_subtree(const mjModel* m, int body, int ancestor) {
  for (int b = body; b > 0; b = m->body_parentid[b]) {
    if (b == ancestor) return true;
  }
  return ancestor == 0;  // the world holds everything
}

ModelPtr load_mjcf(const std::string& xml, const std::string& name) {
  install_mujoco_error_handler();
  auto vfs = std::make_unique<mjVFS>();  // about 2 MB: never on the stack
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), name.c_str(), static_cast<int>(xml.size())) != 0) {
    throw Error(name + ": cannot add the model to MuJoCo's virtual file system");
  }
  const int id = mj_findFileVFS(vfs.get(), name.c_str());
  std::memcpy(vfs->filedata[id], xml.data(), xml.size());
  char err[1000] = "";
  mjModel* m = mj_loadXML(name.c_str(), vfs.get(), err, sizeof err);
  mj_deleteVFS(vfs.get());
  if (!m) throw Error(name + ": MuJoCo could not compile the model: " + err);
  return ModelPtr(m);
}

Creature Creature::build(const models::BodySpec& spec, const models::MjcfOptions& options) {
  Creature c;
  c.mjcf = models::make_mjcf(spec, options);
  c.model = load_mjcf(c.mjcf.xml, spec.name + ".xml");
  const mjModel* m = c.model.get();
  if (m->nq != c.mjcf.nq()) {
    throw Error(spec.name + ": the compiled model has " + std::to_string(m->nq) + " position coordinates, the layout " +
                std::to_string(c.mjcf.nq()));
  }
  for (const std::string& body : c.mjcf.bodies) c.body_of_joint.push_back(mj_name2id(m, mjOBJ_BODY, body.c_str()));
  for (const std::string& site : c.mjcf.sole_sites) {
    c.sole_site.push_back(mj_name2id(m, mjOBJ_SITE, site.c_str()));
    c.sole_geom.push_back(mj_name2id(m, mjOBJ_GEOM, (site + "_geom").c_str()));
  }
  c.floor_geom = mj_name2id(m, mjOBJ_GEOM, "floor");
  c.foot_of_geom.assign(m->ngeom, -1);
  for (size_t k = 0; k < c.sole_geom.size(); ++k) c.foot_of_geom[c.sole_geom[k]] = static_cast<int>(k);
  return c;
}

void check_model_matches_motion(const Creature& c, const motion::Motion& motion, int frame, double tolerance_m) {
  const mjModel* m = c.model.get();
  if (motion.joint_count() != static_cast<int>(c.body_of_joint.size())) {
    throw Error("model/motion mismatch: the model has " + std::to_string(c.body_of_joint.size()) + " joints, the motion " +
                std::to_string(motion.joint_count()));
  }
  DataPtr d(mj_makeData(m));
  const std::vector<double> qpos = models::motion_qpos(motion, c.mjcf);
  std::copy(qpos.begin() + static_cast<size_t>(frame) * m->nq, qpos.begin() + static_cast<size_t>(frame + 1) * m->nq, d->qpos);
  mj_kinematics(m, d.get());
  const motion::Poses poses = motion::forward_kinematics(motion);
  double worst = 0;
  int worst_joint = 0;
  for (size_t j = 0; j < c.body_of_joint.size(); ++j) {
    const int b = c.body_of_joint[j];
    const motion::Vec3 body(d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2]);
    const double error = (models::from_mujoco(body) - poses.position(frame, static_cast<int>(j))).norm();
    if (error > worst) worst = error, worst_joint = static_cast<int>(j);
  }
  if (worst > tolerance_m) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.4f", worst);
    throw Error("model/motion mismatch: joint " + motion.skeleton.joints[worst_joint].name + " is " + buf +
                " m from where the motion puts it in frame " + std::to_string(frame));
  }
}

}  // namespace puppetry::sim
