// The scene of a view at one moment, built like mjv_updateScene (model and data in, geoms out):
// the simulated body, its kinematic target as a translucent ghost, the source on its own body
// beside them, and the overlays. The window and the offscreen renderer draw the same scene.
#pragma once
#include <mujoco/mujoco.h>

#include "view/stage.h"

namespace puppetry::view {

struct Overlays {
  bool simulated = true;       // the simulated body (off: the target alone, opaque)
  bool ghost = true;           // the kinematic target, translucent, over the simulated body
  bool source = true;          // the source clip on its body, beside
  bool contact_labels = true;  // a disc under each of the clip's soles its labels put on the floor
  bool contact_forces = false; // the simulated contact forces, arrows
  bool com = false;            // the centre of mass and its ground projection
  bool support = false;        // the target's support polygon and zero-moment point
  bool trails = false;         // each simulated sole's path over the last second
  bool limits = true;          // parts the clip bends past their joint's range, red
};

enum class CameraMode { Follow, Side, Top, Free };
const char* camera_mode_name(CameraMode mode);  // "follow", "side", "top", "free"
CameraMode camera_mode_of(const std::string& name);  // throws motion::Error naming the bad value

// Colours a test can look for (RGB, 0–1).
constexpr float kGhostRgba[4] = {0.25f, 0.55f, 1.0f, 0.4f};
constexpr float kSourceRgba[4] = {0.45f, 0.7f, 0.4f, 1.0f};
constexpr float kLimitRgba[4] = {0.95f, 0.1f, 0.1f, 1.0f};

// What one moment needs: the frame, the simulated state (null: none) and what to draw.
struct Moment {
  int frame = 0;
  mjData* simulated = nullptr;        // a data of the target's model (mjv_ reads it non-const)
  const Rollout* rollout = nullptr;   // for the trails (may be null)
};

// Owns the scene and the data it poses the figures with. One per window or renderer.
class SceneBuilder {
 public:
  explicit SceneBuilder(const Stage& stage, int max_geoms = 4000);
  ~SceneBuilder();
  SceneBuilder(const SceneBuilder&) = delete;
  SceneBuilder& operator=(const SceneBuilder&) = delete;
  // Fills scene() for `moment` as seen from camera() (aim() it first).
  void build(const Moment& moment, const Overlays& overlays);
  // Aims the camera for `mode` at the clip's frame (Free keeps it): it follows the clip, not the
  // simulated body, which may fall behind.
  void aim(CameraMode mode, int frame);
  double size_m() const { return size_m_; }  // the scale the overlays and the camera take: the larger leg
  mjvScene& scene() { return scene_; }
  mjvCamera& camera() { return camera_; }
  mjvOption& option() { return option_; }
  const Stage& stage() const { return stage_; }

 private:
  // `d` holds `fig`'s pose; `past` marks its bodies past a joint limit (drawn red).
  void add_figure(const Figure& fig, mjData* d, const float rgba[4], double offset_y_m, const std::vector<char>& past);
  void add_overlays(const Moment& moment, const Overlays& overlays);
  mjvGeom* new_geom();

  const Stage& stage_;
  mjvScene scene_;
  mjvCamera camera_;
  mjvOption option_;
  sim::DataPtr target_pose_, source_pose_;
  double size_m_ = 1;
  double path_centre_m_[3] = {0, 0, 0}, path_extent_m_ = 0;  // of the target's root over the clip
};

}  // namespace puppetry::view
