#include "view/scene.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "motion/error.h"

namespace puppetry::view {

const char* camera_mode_name(CameraMode mode) {
  switch (mode) {
    case CameraMode::Follow: return "follow";
    case CameraMode::Side: return "side";
    case CameraMode::Top: return "top";
    case CameraMode::Free: return "free";
  }
  return "follow";
}

CameraMode camera_mode_of(const std::string& name) {
  for (CameraMode m : {CameraMode::Follow, CameraMode::Side, CameraMode::Top, CameraMode::Free}) {
    if (name == camera_mode_name(m)) return m;
  }
  throw motion::Error("--camera: \"" + name + "\" is not one of follow, side, top, free");
}

namespace {

constexpr float kLabelRgba[4] = {1.0f, 0.55f, 0.0f, 0.9f};
constexpr float kComRgba[4] = {0.9f, 0.1f, 0.8f, 1.0f};
constexpr float kSupportRgba[4] = {0.1f, 0.6f, 0.2f, 1.0f};
constexpr float kZmpInsideRgba[4] = {0.1f, 0.7f, 0.2f, 1.0f};
constexpr float kZmpOutsideRgba[4] = {0.9f, 0.2f, 0.1f, 1.0f};
constexpr float kTrailRgba[4] = {0.2f, 0.2f, 0.2f, 0.8f};

void pose(const Figure& fig, int frame, mjData* d) {
  const mjModel* m = fig.creature.model.get();
  frame = std::clamp(frame, 0, fig.frames() - 1);
  std::copy_n(&fig.qpos[static_cast<size_t>(frame) * m->nq], m->nq, d->qpos);
  mj_kinematics(m, d);
  mj_comPos(m, d);
}

// Bodies whose hinge the pose `d` bends past its range.
std::vector<char> bodies_past_limits(const mjModel* m, const mjData* d) {
  std::vector<char> past(m->nbody, 0);
  for (int j = 0; j < m->njnt; ++j) {
    if (m->jnt_type[j] != mjJNT_HINGE || !m->jnt_limited[j]) continue;
    const double q = d->qpos[m->jnt_qposadr[j]];
    if (q < m->jnt_range[2 * j] - 1e-3 || q > m->jnt_range[2 * j + 1] + 1e-3) past[m->jnt_bodyid[j]] = 1;
  }
  return past;
}

void set_rgba(mjvGeom& g, const float rgba[4]) { std::copy_n(rgba, 4, g.rgba); }

}  // namespace

SceneBuilder::SceneBuilder(const Stage& stage, int max_geoms) : stage_(stage) {
  const mjModel* m = stage.target->creature.model.get();
  mjv_defaultScene(&scene_);
  mjv_makeScene(m, &scene_, max_geoms);
  mjv_defaultCamera(&camera_);
  mjv_defaultOption(&option_);
  target_pose_.reset(mj_makeData(m));
  if (stage.source) source_pose_.reset(mj_makeData(stage.source->creature.model.get()));
  size_m_ = std::max(0.1, stage.target->subject.leg_m);
  if (stage.source) size_m_ = std::max(size_m_, stage.source->subject.leg_m);
  // The target's root path: its middle and its extent frame the side camera.
  const Figure& t = *stage.target;
  double lo[3] = {1e9, 1e9, 1e9}, hi[3] = {-1e9, -1e9, -1e9};
  for (int f = 0; f < t.frames(); ++f) {
    for (int i = 0; i < 3; ++i) {
      lo[i] = std::min(lo[i], t.qpos[static_cast<size_t>(f) * t.nq() + i]);
      hi[i] = std::max(hi[i], t.qpos[static_cast<size_t>(f) * t.nq() + i]);
    }
  }
  for (int i = 0; i < 3; ++i) path_centre_m_[i] = (lo[i] + hi[i]) / 2;
  path_extent_m_ = std::hypot(hi[0] - lo[0], hi[1] - lo[1]);
  aim(CameraMode::Follow, 0);
}

SceneBuilder::~SceneBuilder() { mjv_freeScene(&scene_); }

mjvGeom* SceneBuilder::new_geom() {
  if (scene_.ngeom >= scene_.maxgeom) return nullptr;
  mjvGeom* g = &scene_.geoms[scene_.ngeom++];
  mjv_initGeom(g, mjGEOM_SPHERE, nullptr, nullptr, nullptr, nullptr);
  g->category = mjCAT_DECOR;
  g->objtype = mjOBJ_UNKNOWN;
  g->objid = -1;
  g->segid = scene_.ngeom - 1;
  return g;
}

void SceneBuilder::add_figure(const Figure& fig, mjData* d, const float rgba[4], double offset_y_m, const std::vector<char>& past) {
  const mjModel* m = fig.creature.model.get();
  const int first = scene_.ngeom;
  mjvOption plain = option_;
  plain.flags[mjVIS_CONTACTFORCE] = 0;
  plain.flags[mjVIS_COM] = 0;
  mjv_addGeoms(m, d, &plain, nullptr, mjCAT_DYNAMIC, &scene_);
  for (int i = first; i < scene_.ngeom; ++i) {
    mjvGeom& g = scene_.geoms[i];
    g.pos[1] += static_cast<float>(offset_y_m);
    g.texid = -1;  // another model's textures are not in the renderer's context
    // A hair larger than the body it overlays, so the two surfaces do not fight over the same depths.
    if (rgba[3] < 1) for (float& size : g.size) size *= 1.02f;
    const bool over = g.objtype == mjOBJ_GEOM && past[m->geom_bodyid[g.objid]];
    set_rgba(g, over ? kLimitRgba : rgba);
    g.rgba[3] = rgba[3];
    g.transparent = rgba[3] < 1;
  }
}

void SceneBuilder::build(const Moment& moment, const Overlays& overlays) {
  const Figure& t = *stage_.target;
  const mjModel* m = t.creature.model.get();
  option_.flags[mjVIS_CONTACTFORCE] = overlays.contact_forces;
  option_.flags[mjVIS_COM] = 0;
  const bool simulated = overlays.simulated && moment.simulated;
  pose(t, moment.frame, target_pose_.get());
  mjData* body = simulated ? moment.simulated : target_pose_.get();
  mjv_updateScene(m, body, &option_, nullptr, &camera_, mjCAT_ALL, &scene_);
  // The clip's pose decides what is past a limit: the simulated joints stop at their ranges.
  const std::vector<char> past = overlays.limits ? bodies_past_limits(m, target_pose_.get()) : std::vector<char>(m->nbody, 0);
  for (int i = 0; i < scene_.ngeom; ++i) {
    mjvGeom& g = scene_.geoms[i];
    if (g.objtype == mjOBJ_GEOM && g.category == mjCAT_DYNAMIC && past[m->geom_bodyid[g.objid]]) set_rgba(g, kLimitRgba);
  }
  if (simulated && overlays.ghost) add_figure(t, target_pose_.get(), kGhostRgba, 0, past);
  if (stage_.source && overlays.source) {
    const Figure& s = *stage_.source;
    const mjModel* sm = s.creature.model.get();
    pose(s, s.frame_at(moment.frame * t.frame_time_s()), source_pose_.get());
    add_figure(s, source_pose_.get(), kSourceRgba, stage_.source_offset_m,
               overlays.limits ? bodies_past_limits(sm, source_pose_.get()) : std::vector<char>(sm->nbody, 0));
  }
  add_overlays(moment, overlays);
}

void SceneBuilder::add_overlays(const Moment& moment, const Overlays& o) {
  const Figure& t = *stage_.target;
  const int f = std::clamp(moment.frame, 0, t.frames() - 1);
  const mjData* body = o.simulated && moment.simulated ? moment.simulated : target_pose_.get();
  const double s = size_m_;
  if (o.contact_labels) {
    for (size_t k = 0; k < t.creature.sole_site.size(); ++k) {
      if (!t.labels.in_contact(static_cast<int>(k), f)) continue;
      const double* p = target_pose_->site_xpos + 3 * t.creature.sole_site[k];  // the labels are the clip's
      const mjtNum size[3] = {0.07 * s, 0.07 * s, 0.002};
      const mjtNum pos[3] = {p[0], p[1], 0.003};
      if (mjvGeom* g = new_geom()) mjv_initGeom(g, mjGEOM_CYLINDER, size, pos, nullptr, kLabelRgba);
    }
  }
  if (o.com) {
    const double* c = body->subtree_com;  // body 0's subtree: the whole creature
    const mjtNum ball[3] = {0.04 * s, 0, 0}, disc[3] = {0.05 * s, 0.05 * s, 0.002};
    const mjtNum ground[3] = {c[0], c[1], 0.004};
    if (mjvGeom* g = new_geom()) mjv_initGeom(g, mjGEOM_SPHERE, ball, c, nullptr, kComRgba);
    if (mjvGeom* g = new_geom()) mjv_initGeom(g, mjGEOM_CYLINDER, disc, ground, nullptr, kComRgba);
    if (mjvGeom* g = new_geom()) {
      mjv_initGeom(g, mjGEOM_CAPSULE, nullptr, nullptr, nullptr, kComRgba);
      mjv_makeConnector(g, mjGEOM_CAPSULE, 0.005 * s, c[0], c[1], c[2], c[0], c[1], 0.004);
    }
  }
  if (o.support) {
    const std::vector<sim::FloorPoint>& hull = t.dynamics.support_polygon_m[f];
    for (size_t i = 0; i < hull.size() && hull.size() > 1; ++i) {
      const sim::FloorPoint& a = hull[i];
      const sim::FloorPoint& b = hull[(i + 1) % hull.size()];
      if (mjvGeom* g = new_geom()) {
        mjv_initGeom(g, mjGEOM_CAPSULE, nullptr, nullptr, nullptr, kSupportRgba);
        mjv_makeConnector(g, mjGEOM_CAPSULE, 0.008 * s, a[0], a[1], 0.005, b[0], b[1], 0.005);
      }
    }
    const double zx = t.dynamics.zmp_m[2 * f], zy = t.dynamics.zmp_m[2 * f + 1];
    if (std::isfinite(zx)) {
      const bool outside = t.dynamics.zmp_outside_m[f] > 0.01 * s;
      const mjtNum ball[3] = {0.035 * s, 0, 0}, pos[3] = {zx, zy, 0.035 * s};
      if (mjvGeom* g = new_geom()) mjv_initGeom(g, mjGEOM_SPHERE, ball, pos, nullptr, outside ? kZmpOutsideRgba : kZmpInsideRgba);
    }
  }
  if (o.trails && moment.rollout) {
    const Rollout& r = *moment.rollout;
    const int last = std::min(f, r.simulated_frames() - 1);
    const int first = std::max(0, last - static_cast<int>(std::lround(1.0 / t.frame_time_s())));
    const int stride = std::max(1, static_cast<int>(std::lround(1.0 / 30 / t.frame_time_s())));
    for (size_t k = 0; k < t.creature.sole_site.size(); ++k) {
      for (int g0 = first; g0 + stride <= last; g0 += stride) {
        const double *a = r.sole_position_m(g0, static_cast<int>(k)), *b = r.sole_position_m(g0 + stride, static_cast<int>(k));
        if (mjvGeom* g = new_geom()) {
          mjv_initGeom(g, mjGEOM_CAPSULE, nullptr, nullptr, nullptr, kTrailRgba);
          mjv_makeConnector(g, mjGEOM_CAPSULE, 0.004 * s, a[0], a[1], a[2], b[0], b[1], b[2] + 1e-6);
        }
      }
    }
  }
}

void SceneBuilder::aim(CameraMode mode, int frame) {
  if (mode == CameraMode::Free) return;
  const Figure& t = *stage_.target;
  frame = std::clamp(frame, 0, t.frames() - 1);
  const double* root = &t.qpos[static_cast<size_t>(frame) * t.nq()];
  const double s = size_m_, beside = stage_.source ? stage_.source_offset_m : 0;
  camera_.type = mjCAMERA_FREE;
  camera_.lookat[0] = root[0];
  camera_.lookat[1] = root[1] + beside / 2;
  camera_.lookat[2] = 0.6 * s;
  camera_.azimuth = 90;  // from the creature's right (it faces +X): +X runs to the right of the frame
  camera_.elevation = -12;
  camera_.distance = 4.0 * s + 1.2 * beside;
  if (mode == CameraMode::Side) {
    camera_.lookat[0] = path_centre_m_[0];
    camera_.lookat[1] = path_centre_m_[1] + beside / 2;
    // The whole path in a 45° field of view, with a body's length to spare.
    camera_.distance = std::max(camera_.distance, 1.3 * (path_extent_m_ + 2 * s) / (2 * std::tan(M_PI / 8)));
  } else if (mode == CameraMode::Top) {
    camera_.elevation = -89;
    camera_.distance = 5.0 * s + 1.2 * beside;
  }
}

}  // namespace puppetry::view
