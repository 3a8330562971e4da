#include "view/render.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "motion/error.h"
#include "view/gl_context.h"

namespace puppetry::view {

Renderer::Renderer(const Stage& stage, int width, int height, const RenderQuality& quality)
    : width_(width), height_(height), quality_(quality) {
  sim::install_mujoco_error_handler();
  model_.reset(mj_copyModel(nullptr, stage.target->creature.model.get()));
  model_->vis.global.offwidth = width;
  model_->vis.global.offheight = height;
  model_->vis.quality.shadowsize = quality.shadow_size;
  model_->vis.quality.offsamples = quality.samples;
  // Contact force arrows a body weight long per leg length.
  model_->vis.map.force = static_cast<float>(stage.target->subject.leg_m / std::max(1.0, stage.target->dynamics.weight_n));
  mjr_defaultContext(&context_);
  mjr_makeContext(model_.get(), &context_, mjFONTSCALE_100);
  if (context_.offWidth < width || context_.offHeight < height) {
    mjr_freeContext(&context_);
    throw Unavailable("OpenGL gave an offscreen buffer smaller than " + std::to_string(width) + "×" + std::to_string(height));
  }
}

Renderer::~Renderer() { mjr_freeContext(&context_); }

Image Renderer::draw(mjvScene& scene, const std::string& label) {
  scene.flags[mjRND_SHADOW] = quality_.shadows;
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  const mjrRect viewport{0, 0, width_, height_};
  mjr_render(viewport, &scene, &context_);
  if (!label.empty()) mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, label.c_str(), nullptr, &context_);
  Image image{width_, height_, std::vector<uint8_t>(static_cast<size_t>(width_) * height_ * 3)};
  std::vector<uint8_t> bottom_up(image.rgb.size());
  mjr_readPixels(bottom_up.data(), nullptr, viewport, &context_);
  for (int y = 0; y < height_; ++y) {  // OpenGL's first row is the bottom one
    std::copy_n(&bottom_up[static_cast<size_t>(height_ - 1 - y) * width_ * 3], static_cast<size_t>(width_) * 3,
                &image.rgb[static_cast<size_t>(y) * width_ * 3]);
  }
  return image;
}

std::vector<int> Renderer::draw_segments(mjvScene& scene) {
  scene.flags[mjRND_SEGMENT] = 1;
  scene.flags[mjRND_IDCOLOR] = 1;
  const Image image = draw(scene);
  scene.flags[mjRND_SEGMENT] = 0;
  scene.flags[mjRND_IDCOLOR] = 0;
  std::vector<int> segments(static_cast<size_t>(width_) * height_);
  for (size_t i = 0; i < segments.size(); ++i) {  // colour = segid + 1, little-endian in r, g, b
    const uint8_t* p = &image.rgb[3 * i];
    segments[i] = (p[0] | p[1] << 8 | p[2] << 16) - 1;
  }
  return segments;
}

void Renderer::draw_to_window(mjvScene& scene, const mjrRect& viewport) {
  scene.flags[mjRND_SHADOW] = quality_.shadows;
  mjr_setBuffer(mjFB_WINDOW, &context_);
  mjr_render(viewport, &scene, &context_);
}

bool project_to_pixel(const mjvScene& scene, int width, int height, const double world_m[3], double* column, double* row) {
  const mjvGLCamera& c = scene.camera[0];
  const double forward[3] = {c.forward[0], c.forward[1], c.forward[2]}, up[3] = {c.up[0], c.up[1], c.up[2]};
  const double right[3] = {forward[1] * up[2] - forward[2] * up[1], forward[2] * up[0] - forward[0] * up[2],
                           forward[0] * up[1] - forward[1] * up[0]};
  double v[3], z = 0, x = 0, y = 0;
  for (int i = 0; i < 3; ++i) v[i] = world_m[i] - c.pos[i];
  for (int i = 0; i < 3; ++i) z += v[i] * forward[i], x += v[i] * right[i], y += v[i] * up[i];
  if (z <= 0) return false;
  // mjr_render's frustum: its near-plane window is `aspect` times as wide as it is tall, about frustum_center.
  const double half_w = 0.5 * (c.frustum_top - c.frustum_bottom) * width / height;
  const double xn = x * c.frustum_near / z, yn = y * c.frustum_near / z;
  *column = (xn - (c.frustum_center - half_w)) / (2 * half_w) * width;
  *row = (c.frustum_top - yn) / (c.frustum_top - c.frustum_bottom) * height;
  return true;
}

bool RenderOptions::Validate(std::string* why) const {
  auto bad = [why](const std::string& w) { return (why ? *why = w : w), false; };
  if (width < 16 || height < 16 || width > 8192 || height > 8192) return bad("--size: each side from 16 to 8192 pixels");
  if (!(fps >= 0) || fps > 1000) return bad("--fps: from 0 (the clip's own) to 1000");
  if (!(begin_s >= 0)) return bad("--begin: not below 0 s");
  if (end_s >= 0 && end_s <= begin_s) return bad("--end: after --begin");
  return true;
}

namespace {

std::string frame_label(const Figure& fig, const Rollout* rollout, int f) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.2f s", f * fig.frame_time_s());
  std::string label = buf;
  if (rollout && rollout->fall_frame() >= 0 && f >= rollout->fall_frame()) {
    std::snprintf(buf, sizeof buf, "   fell at %.2f s", rollout->fall_frame() * fig.frame_time_s());
    label += buf;
  }
  return label;
}

// One offscreen job's state: the rollout (only when the simulated body is shown), the scene, the renderer.
struct Frames {
  const Stage& stage;
  const RenderOptions& o;
  std::unique_ptr<Rollout> rollout;
  SceneBuilder builder;
  Renderer renderer;
  sim::DataPtr d;
  Frames(const Stage& s, const RenderOptions& options)
      : stage(s), o(options), builder(s), renderer(s, options.width, options.height, options.quality),
        d(mj_makeData(s.target->creature.model.get())) {
    if (o.overlays.simulated) rollout = std::make_unique<Rollout>(*s.target, o.rollout);
  }
  Image draw(int f) {
    if (rollout) rollout->state_at(f, d.get());
    builder.aim(o.camera, f);
    builder.build({f, rollout ? d.get() : nullptr, rollout.get()}, o.overlays);
    return renderer.draw(builder.scene(), o.label ? frame_label(*stage.target, rollout.get(), f) : "");
  }
};

void check(const RenderOptions& o) {
  std::string why;
  if (!o.Validate(&why)) throw motion::Error(why);
}

}  // namespace

int render_frames(const Stage& stage, const RenderOptions& o, const FrameSink& sink) {
  check(o);
  const Figure& t = *stage.target;
  const double clip_s = t.frames() * t.frame_time_s();
  const double end_s = o.end_s < 0 ? clip_s : std::min(o.end_s, clip_s);
  const double step_s = o.fps > 0 ? 1.0 / o.fps : t.frame_time_s();
  Frames frames(stage, o);
  int drawn = 0;
  for (double s = o.begin_s; s < end_s - 1e-9; s = o.begin_s + drawn * step_s) {
    if (!sink(drawn, frames.draw(t.frame_at(s)))) return drawn + 1;
    ++drawn;
  }
  return drawn;
}

Image render_sheet(const Stage& stage, const RenderOptions& o, int tiles, int columns) {
  check(o);
  if (tiles < 1 || tiles > 100) throw motion::Error("--sheet: from 1 to 100 frames");
  const Figure& t = *stage.target;
  Frames frames(stage, o);
  std::vector<Image> images;
  for (int i = 0; i < tiles; ++i) {
    images.push_back(frames.draw(tiles == 1 ? 0 : static_cast<int>(std::lround(static_cast<double>(i) * (t.frames() - 1) / (tiles - 1)))));
  }
  return contact_sheet(images, columns);
}

Mp4Writer::Mp4Writer(const std::string& path, int width, int height, double fps) : path_(path) {
  if (std::system("command -v ffmpeg >/dev/null 2>&1") != 0) {
    throw Unavailable("ffmpeg is not installed (apt-get install ffmpeg), so no mp4: render to a folder (-o DIR/) instead");
  }
  temp_ = path + ".partial.mp4";
  char cmd[1024];
  std::snprintf(cmd, sizeof cmd,
                "ffmpeg -loglevel error -y -f rawvideo -pix_fmt rgb24 -s %dx%d -r %.6g -i - -an -c:v libx264 -pix_fmt yuv420p "
                "-preset veryfast -crf 20 '%s'",
                width, height, fps, temp_.c_str());
  if (path.find('\'') != std::string::npos) throw motion::Error(path + ": a path with a quote cannot go to ffmpeg");
  pipe_ = popen(cmd, "w");
  if (!pipe_) throw Unavailable("could not start ffmpeg");
}

void Mp4Writer::add(const Image& image) {
  if (!pipe_ || std::fwrite(image.rgb.data(), 1, image.rgb.size(), pipe_) != image.rgb.size()) {
    throw std::runtime_error(path_ + ": ffmpeg stopped taking frames");
  }
}

void Mp4Writer::finish() {
  const int status = pclose(pipe_);
  pipe_ = nullptr;
  if (status != 0) {
    std::filesystem::remove(temp_);
    throw std::runtime_error(path_ + ": ffmpeg failed (status " + std::to_string(status) + ")");
  }
  std::filesystem::rename(temp_, path_);
}

Mp4Writer::~Mp4Writer() {
  if (pipe_) {
    pclose(pipe_);
    std::error_code ignored;
    std::filesystem::remove(temp_, ignored);
  }
}

}  // namespace puppetry::view
