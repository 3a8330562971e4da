// The interactive viewer: a GLFW window drawing the view's scene with MuJoCo's renderer, Dear ImGui
// panels (playback, overlays, the findings at the current frame) and a timeline of the findings.
#pragma once
#include <functional>
#include <memory>
#include <string>

#include "view/findings.h"
#include "view/scene.h"

namespace puppetry::view {

// What the window shows: the stage and what was found about it.
struct Show {
  Stage stage;
  Findings findings;
};
// Opens a dropped file as a new show (throws motion::Error on bad input: the viewer shows it and
// keeps the old one).
using Opener = std::function<std::unique_ptr<Show>(const std::string& path)>;

struct ViewerOptions {
  int width = 1280, height = 720;
  int quit_after_frames = 0;     // > 0: draw this many frames, then close (tests, scripts, benchmarks)
  double speed = 1;              // × real time
  bool loop = true;
  CameraMode camera = CameraMode::Follow;
  RolloutMode rollout = RolloutMode::Plain;
  Overlays overlays;
  bool panels = true;
  int samples = 0;               // multisampling of the window (4 halves the frame rate under llvmpipe)
  std::string screenshot;        // a PNG of the window's last frame, written on closing ("": none)
  Opener open;                   // for drag and drop (empty: dropping does nothing)
};

struct ViewerSummary {
  int frames_drawn = 0;
  double seconds = 0;            // wall clock from the first frame to the last
  double frames_per_second = 0;  // drawn
  int clip_frames_simulated = 0;
  double simulation_steps_per_second = 0;
  bool kept_real_time = true;    // the rollout never fell behind the clip's clock
  std::string gl;                // the OpenGL renderer and version
};

// Runs until the window closes (or quit_after_frames). Throws Unavailable without a display or
// OpenGL.
ViewerSummary run_viewer(std::unique_ptr<Show> show, const ViewerOptions& options);

// The keys, as `?` shows them.
const char* viewer_help();

}  // namespace puppetry::view
