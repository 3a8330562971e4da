// MuJoCo's renderer (mjr_) drawing a view's scene into an offscreen buffer, and the offscreen jobs
// built on it: single frames, every frame of a clip (PNG files or an mp4 through ffmpeg), and
// contact sheets.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "view/image.h"
#include "view/scene.h"

namespace puppetry::view {

// What costs the software rasteriser most (bench/README.md, "Rendering").
struct RenderQuality {
  int samples = 0;           // multisampling of the offscreen buffer: 4 halves the frame rate under llvmpipe
  int shadow_size = 2048;    // pixels of the shadow map
  bool shadows = true;
};

// An mjrContext for the stage's models in the GL context current on this thread.
class Renderer {
 public:
  Renderer(const Stage& stage, int width, int height, const RenderQuality& quality = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;
  // Draws `scene` into the offscreen buffer, `label` in its top-left corner, and reads it back.
  Image draw(mjvScene& scene, const std::string& label = "");
  // Which scene geom each pixel shows ([row * width + column], the top row first; -1: none): the
  // scene drawn flat, one colour per geom.
  std::vector<int> draw_segments(mjvScene& scene);
  // Draws into the window's framebuffer instead (the viewer), in `viewport`.
  void draw_to_window(mjvScene& scene, const mjrRect& viewport);
  mjrContext& context() { return context_; }

 private:
  int width_, height_;
  RenderQuality quality_;
  sim::ModelPtr model_;  // the target's model with this offscreen size
  mjrContext context_;
};

// Where a world point (meters) falls in a frame of `scene` drawn at width × height: column and row in
// pixels, the top row 0. False when it lies behind the camera. (Read after the scene is built.)
bool project_to_pixel(const mjvScene& scene, int width, int height, const double world_m[3], double* column, double* row);

struct RenderOptions {
  int width = 640, height = 480;  // of each frame (of each tile, for a sheet)
  double fps = 30;                // frames per second of the output; 0: the clip's own
  double begin_s = 0, end_s = -1; // the part of the clip; end < 0: to its end
  CameraMode camera = CameraMode::Follow;
  RolloutMode rollout = RolloutMode::Plain;
  Overlays overlays;
  RenderQuality quality;
  bool label = true;              // the time (and the fall) in each frame's corner
  bool Validate(std::string* why) const;
};

// Every output frame, in order: `sink` gets each (return false to stop). Needs a current GL
// context (OffscreenGl). Returns how many frames it drew.
using FrameSink = std::function<bool(int index, const Image& image)>;
int render_frames(const Stage& stage, const RenderOptions& options, const FrameSink& sink);

// `tiles` moments spread evenly over the clip (its first and last frames among them), in rows of
// `columns`.
Image render_sheet(const Stage& stage, const RenderOptions& options, int tiles, int columns);

// Writes frames to an mp4 through ffmpeg (throws Unavailable when ffmpeg is not installed).
class Mp4Writer {
 public:
  Mp4Writer(const std::string& path, int width, int height, double fps);
  ~Mp4Writer();  // without finish(): the partial file is removed
  void add(const Image& image);
  void finish();  // closes ffmpeg, checks it succeeded, renames the temp file into place

 private:
  std::string path_, temp_;
  FILE* pipe_ = nullptr;
};

}  // namespace puppetry::view
