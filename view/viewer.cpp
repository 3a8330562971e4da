#include "view/viewer.h"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl2.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "motion/error.h"
#include "view/gl_context.h"
#include "view/render.h"

namespace puppetry::view {

const char* viewer_help() {
  return "space      play / pause\n"
         "← →        one frame back / on (pauses)\n"
         "home       back to the start (the rollout is kept)\n"
         "+ -        faster / slower\n"
         "L          loop on / off\n"
         "C          camera: follow, side, top, free (dragging frees it)\n"
         "R          rollout: plain, assisted, the report's search (restarts it)\n"
         "B G S      simulated body, ghost (the target), source\n"
         "K F        contact labels, contact force arrows\n"
         "M P T J    centre of mass, support polygon + ZMP, foot trails, joint limits\n"
         "H          panels on / off\n"
         "?          this help\n"
         "mouse      left drag: turn · right drag: move · wheel: zoom · timeline: click to jump\n"
         "drop       a .bvh file onto the window opens it\n"
         "esc        close";
}

namespace {

struct Viewer {
  ViewerOptions o;
  std::unique_ptr<Show> show;
  std::unique_ptr<Rollout> rollout;
  std::unique_ptr<SceneBuilder> builder;
  std::unique_ptr<Renderer> renderer;
  sim::DataPtr data;
  GLFWwindow* window = nullptr;
  double clip_s = 0;
  bool playing = true, help = false;
  std::string message;  // an error from a dropped file, shown until the next one
  std::vector<std::string> dropped;
  bool dragging_left = false, dragging_right = false;
  double last_x = 0, last_y = 0;

  const Figure& target() const { return *show->stage.target; }
  int frame() const { return target().frame_at(clip_s); }
  double length_s() const { return target().frames() * target().frame_time_s(); }

  void load(std::unique_ptr<Show> next) {
    show = std::move(next);
    if (o.rollout == RolloutMode::Search && !show->stage.target->has_search()) o.rollout = RolloutMode::Plain;
    rollout = std::make_unique<Rollout>(*show->stage.target, o.rollout);
    builder = std::make_unique<SceneBuilder>(show->stage);
    int w = 0, h = 0;
    glfwGetFramebufferSize(window, &w, &h);
    renderer = std::make_unique<Renderer>(show->stage, std::max(w, 16), std::max(h, 16));
    data.reset(mj_makeData(show->stage.target->creature.model.get()));
    clip_s = 0;
    glfwSetWindowTitle(window, ("Puppetry: " + show->stage.title).c_str());
  }

  void restart_rollout(RolloutMode mode) {
    o.rollout = mode;
    rollout = std::make_unique<Rollout>(target(), mode);
  }

  RolloutMode next_mode() const {
    const int modes = target().has_search() ? 3 : 2;
    return static_cast<RolloutMode>((static_cast<int>(o.rollout) + 1) % modes);
  }

  void step_frames(int n) {
    playing = false;
    const int f = std::clamp(frame() + n, 0, target().frames() - 1);
    clip_s = (f + 0.5) * target().frame_time_s();
  }

  void key(int k) {  // '?' comes as a character (its key differs by layout): the char callback
    Overlays& v = o.overlays;
    switch (k) {
      case GLFW_KEY_SPACE: playing = !playing; break;
      case GLFW_KEY_RIGHT: step_frames(1); break;
      case GLFW_KEY_LEFT: step_frames(-1); break;
      case GLFW_KEY_HOME: clip_s = 0; break;
      case GLFW_KEY_EQUAL: case GLFW_KEY_KP_ADD: o.speed = std::min(8.0, o.speed * 2); break;
      case GLFW_KEY_MINUS: case GLFW_KEY_KP_SUBTRACT: o.speed = std::max(1.0 / 16, o.speed / 2); break;
      case GLFW_KEY_L: o.loop = !o.loop; break;
      case GLFW_KEY_C: o.camera = static_cast<CameraMode>((static_cast<int>(o.camera) + 1) % 4); break;
      case GLFW_KEY_R: restart_rollout(next_mode()); break;
      case GLFW_KEY_B: v.simulated = !v.simulated; break;
      case GLFW_KEY_G: v.ghost = !v.ghost; break;
      case GLFW_KEY_S: v.source = !v.source; break;
      case GLFW_KEY_K: v.contact_labels = !v.contact_labels; break;
      case GLFW_KEY_F: v.contact_forces = !v.contact_forces; break;
      case GLFW_KEY_M: v.com = !v.com; break;
      case GLFW_KEY_P: v.support = !v.support; break;
      case GLFW_KEY_T: v.trails = !v.trails; break;
      case GLFW_KEY_J: v.limits = !v.limits; break;
      case GLFW_KEY_H: o.panels = !o.panels; break;
      case GLFW_KEY_ESCAPE: glfwSetWindowShouldClose(window, GLFW_TRUE); break;
      default: break;
    }
  }

  void mouse_move(double x, double y) {
    const double dx = x - last_x, dy = y - last_y;
    last_x = x, last_y = y;
    if (!dragging_left && !dragging_right) return;
    int w = 1, h = 1;
    glfwGetWindowSize(window, &w, &h);
    o.camera = CameraMode::Free;
    mjv_moveCamera(target().creature.model.get(), dragging_left ? mjMOUSE_ROTATE_V : mjMOUSE_MOVE_V, dx / h, dy / h,
                   &builder->scene(), &builder->camera());
  }

  void scroll(double dy) {
    mjv_moveCamera(target().creature.model.get(), mjMOUSE_ZOOM, 0, -0.05 * dy, &builder->scene(), &builder->camera());
  }

  void open_dropped() {
    if (dropped.empty() || !o.open) return dropped.clear();
    const std::string path = dropped.back();
    dropped.clear();
    try {
      load(o.open(path));
      message.clear();
    } catch (const std::exception& e) {
      message = e.what();
    }
  }

  void panels();
  void timeline();
};

ImVec4 verdict_colour(const std::string& v) {
  if (v == "fail") return {0.95f, 0.3f, 0.25f, 1};
  if (v == "warn") return {0.95f, 0.75f, 0.2f, 1};
  if (v == "pass") return {0.45f, 0.85f, 0.45f, 1};
  return {0.6f, 0.6f, 0.6f, 1};
}

void Viewer::panels() {
  const Figure& t = target();
  const int f = frame();
  const ImGuiIO& io = ImGui::GetIO();
  ImGui::SetNextWindowPos({10, 10}, ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize({380, io.DisplaySize.y - 100}, ImGuiCond_FirstUseEver);
  ImGui::Begin("Puppetry");
  ImGui::TextWrapped("%s", show->stage.title.c_str());
  ImGui::Text("frame %d / %d   %.2f / %.2f s", f, t.frames() - 1, f * t.frame_time_s(), length_s());
  if (ImGui::Button(playing ? "pause" : "play")) playing = !playing;
  ImGui::SameLine();
  if (ImGui::Button("<")) step_frames(-1);
  ImGui::SameLine();
  if (ImGui::Button(">")) step_frames(1);
  ImGui::SameLine();
  if (ImGui::Button("reset")) clip_s = 0, restart_rollout(o.rollout);
  ImGui::SameLine();
  ImGui::Checkbox("loop", &o.loop);
  float speed = static_cast<float>(o.speed);
  if (ImGui::SliderFloat("speed", &speed, 0.0625f, 4.0f, "%.2fx", ImGuiSliderFlags_Logarithmic)) o.speed = speed;
  int camera = static_cast<int>(o.camera);
  ImGui::Combo("camera", &camera, "follow\0side\0top\0free\0");
  o.camera = static_cast<CameraMode>(camera);
  int mode = static_cast<int>(o.rollout);
  if (ImGui::Combo("rollout", &mode, t.has_search() ? "plain\0assisted\0search (the report's)\0" : "plain\0assisted\0") &&
      mode != static_cast<int>(o.rollout)) {
    restart_rollout(static_cast<RolloutMode>(mode));
  }
  Overlays& v = o.overlays;
  ImGui::Checkbox("body", &v.simulated), ImGui::SameLine(), ImGui::Checkbox("ghost", &v.ghost), ImGui::SameLine();
  ImGui::Checkbox("source", &v.source);
  ImGui::Checkbox("labels", &v.contact_labels), ImGui::SameLine(), ImGui::Checkbox("forces", &v.contact_forces), ImGui::SameLine();
  ImGui::Checkbox("CoM", &v.com);
  ImGui::Checkbox("support+ZMP", &v.support), ImGui::SameLine(), ImGui::Checkbox("trails", &v.trails), ImGui::SameLine();
  ImGui::Checkbox("limits", &v.limits);
  ImGui::Separator();
  // The rollout at this frame.
  const int shown = std::min(f, rollout->simulated_frames() - 1);
  const sim::FrameCheck& c = rollout->check(shown);
  if (rollout->fall_frame() >= 0) {
    ImGui::Text("%s rollout: fell at %.2f s", rollout_mode_name(rollout->mode()), rollout->fall_frame() * t.frame_time_s());
  } else {
    ImGui::Text("%s rollout: up so far", rollout_mode_name(rollout->mode()));
  }
  if (!rollout->failure().empty()) ImGui::TextWrapped("  %s", rollout->failure().c_str());
  ImGui::Text("tracking %.3f m   root %.3f m   tilt %.2f rad", c.tracking_error_m, c.root_error_m, c.tilt_rad);
  int labelled = 0;
  for (size_t k = 0; k < t.creature.sole_site.size(); ++k) labelled += t.labels.in_contact(static_cast<int>(k), f);
  ImGui::Text("feet down (labels) %d / %zu   residual %.2f m·g", labelled, t.creature.sole_site.size(),
              t.dynamics.residual_force_n[f] / std::max(1.0, t.dynamics.weight_n));
  if (std::isfinite(t.dynamics.zmp_outside_m[f])) ImGui::Text("ZMP %.3f m outside the support", t.dynamics.zmp_outside_m[f]);
  ImGui::Separator();
  const Findings& fi = show->findings;
  if (!fi.verdict.empty()) {
    ImGui::TextColored(verdict_colour(fi.verdict), "verdict: %s", fi.verdict.c_str());
    ImGui::TextWrapped("(%s)", fi.origin.c_str());
    ImGui::TextDisabled("> this frame is in the metric's worst window");
    if (ImGui::BeginTable("metrics", 3, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingStretchProp | ImGuiTableFlags_ScrollY,
                          {0, std::max(80.0f, ImGui::GetContentRegionAvail().y - 2 * ImGui::GetTextLineHeightWithSpacing())})) {
      for (const Finding& m : fi.metrics) {
        const bool here = m.begin >= 0 && f >= m.begin && f <= m.end;
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::Text("%s%s", here ? "> " : "  ", m.id.c_str());
        if (ImGui::IsItemHovered() && !m.description.empty()) ImGui::SetTooltip("%s", m.description.c_str());
        ImGui::TableNextColumn();
        if (std::isfinite(m.value)) ImGui::Text("%.3g %s", m.value, m.unit.c_str());
        ImGui::TableNextColumn();
        ImGui::TextColored(verdict_colour(m.verdict), "%s", m.verdict.c_str());
      }
      ImGui::EndTable();
    }
  }
  if (!message.empty()) ImGui::TextColored({1, 0.4f, 0.3f, 1}, "%s", message.c_str());
  ImGui::TextDisabled("? for the keys · drop a .bvh to open it");
  ImGui::End();
  if (help) {
    ImGui::SetNextWindowPos({360, 10}, ImGuiCond_FirstUseEver);
    ImGui::Begin("Keys", &help, ImGuiWindowFlags_AlwaysAutoResize);
    // Each line of the help is "KEYS   what they do": two columns (the font is proportional).
    if (ImGui::BeginTable("keys", 2)) {
      const std::string text = viewer_help();
      for (size_t at = 0; at < text.size();) {
        const size_t end = std::min(text.find('\n', at), text.size());
        const std::string line = text.substr(at, end - at);
        const size_t gap = line.find("  ");
        const size_t what = gap == std::string::npos ? gap : line.find_first_not_of(' ', gap);
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(line.substr(0, gap).c_str());
        ImGui::TableNextColumn();
        if (what != std::string::npos) ImGui::TextUnformatted(line.substr(what).c_str());
        at = end + 1;
      }
      ImGui::EndTable();
    }
    ImGui::End();
  }
}

// The clip's length as a bar: the findings' worst windows (yellow warn, red fail), the fall (black),
// the simulated part (grey), the playhead; a click or a drag jumps there.
void Viewer::timeline() {
  const ImGuiIO& io = ImGui::GetIO();
  const float w = io.DisplaySize.x - 20, h = 56;
  ImGui::SetNextWindowPos({10, io.DisplaySize.y - h - 14});
  ImGui::SetNextWindowSize({w, h + 4});
  ImGui::Begin("timeline", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings);
  const Figure& t = target();
  const ImVec2 p = ImGui::GetCursorScreenPos();
  const float bw = ImGui::GetContentRegionAvail().x, bh = h - 16;
  ImGui::InvisibleButton("bar", {bw, bh});
  const bool clicked = ImGui::IsItemClicked(), dragged = ImGui::IsItemActive() && !clicked;
  if (dragged) clip_s = std::clamp((io.MousePos.x - p.x) / bw, 0.0f, 1.0f) * length_s();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const float frames = static_cast<float>(std::max(1, t.frames() - 1));
  auto x = [&](int f) { return p.x + bw * std::clamp(f / frames, 0.0f, 1.0f); };
  dl->AddRectFilled(p, {p.x + bw, p.y + bh}, IM_COL32(40, 40, 40, 255));
  dl->AddRectFilled(p, {x(rollout->simulated_frames() - 1), p.y + 6}, IM_COL32(120, 120, 120, 255));
  const std::vector<Finding>& ms = show->findings.metrics;
  int row = 0, jump = -1;  // a click on a mark jumps to its start, elsewhere to where it is
  for (const Finding& m : ms) {
    if (m.begin < 0 || (m.verdict != "warn" && m.verdict != "fail")) continue;
    const float y0 = p.y + 8 + (row++ % 4) * (bh - 10) / 4;
    const ImU32 colour = m.verdict == "fail" ? IM_COL32(235, 70, 60, 255) : IM_COL32(240, 190, 50, 255);
    dl->AddRectFilled({x(m.begin), y0}, {std::max(x(m.begin) + 2, x(m.end)), y0 + (bh - 10) / 4 - 1}, colour);
    const bool over = io.MousePos.x >= x(m.begin) - 2 && io.MousePos.x <= std::max(x(m.begin) + 2, x(m.end)) && io.MousePos.y >= y0 &&
                      io.MousePos.y < y0 + (bh - 10) / 4;
    if (over && ImGui::IsItemHovered()) ImGui::SetTooltip("%s %s: %.3g %s (click: its start)", m.id.c_str(), m.verdict.c_str(), m.value, m.unit.c_str());
    if (over && clicked) jump = m.begin;
  }
  for (int fall : {show->findings.fall_frame, rollout->fall_frame()}) {
    if (fall < 0) continue;
    dl->AddRectFilled({x(fall) - 1.5f, p.y}, {x(fall) + 1.5f, p.y + bh}, IM_COL32(0, 0, 0, 255));
    if (clicked && std::abs(io.MousePos.x - x(fall)) < 4) jump = fall;
  }
  if (clicked) {
    clip_s = jump >= 0 ? (jump + 0.5) * t.frame_time_s() : std::clamp((io.MousePos.x - p.x) / bw, 0.0f, 1.0f) * length_s();
    playing = jump >= 0 ? false : playing;
  }
  const float head = x(frame());
  dl->AddTriangleFilled({head - 6, p.y}, {head + 6, p.y}, {head, p.y + 9}, IM_COL32(255, 255, 255, 255));
  dl->AddLine({head, p.y}, {head, p.y + bh}, IM_COL32(255, 255, 255, 255), 1.5f);
  ImGui::End();
}

Viewer* of(GLFWwindow* w) { return static_cast<Viewer*>(glfwGetWindowUserPointer(w)); }

void install_callbacks(GLFWwindow* window) {
  glfwSetKeyCallback(window, [](GLFWwindow* w, int key, int scancode, int action, int mods) {
    ImGui_ImplGlfw_KeyCallback(w, key, scancode, action, mods);
    if (action != GLFW_RELEASE && !ImGui::GetIO().WantCaptureKeyboard) of(w)->key(key);
  });
  glfwSetCharCallback(window, [](GLFWwindow* w, unsigned int c) {
    ImGui_ImplGlfw_CharCallback(w, c);
    if (c == '?' && !ImGui::GetIO().WantCaptureKeyboard) of(w)->help = !of(w)->help;
  });
  glfwSetMouseButtonCallback(window, [](GLFWwindow* w, int button, int action, int mods) {
    ImGui_ImplGlfw_MouseButtonCallback(w, button, action, mods);
    Viewer* v = of(w);
    const bool press = action == GLFW_PRESS && !ImGui::GetIO().WantCaptureMouse;
    if (button == GLFW_MOUSE_BUTTON_LEFT) v->dragging_left = press;
    if (button == GLFW_MOUSE_BUTTON_RIGHT) v->dragging_right = press;
    glfwGetCursorPos(w, &v->last_x, &v->last_y);
  });
  glfwSetCursorPosCallback(window, [](GLFWwindow* w, double x, double y) { of(w)->mouse_move(x, y); });
  glfwSetScrollCallback(window, [](GLFWwindow* w, double dx, double dy) {
    ImGui_ImplGlfw_ScrollCallback(w, dx, dy);
    if (!ImGui::GetIO().WantCaptureMouse) of(w)->scroll(dy);
  });
  glfwSetDropCallback(window, [](GLFWwindow* w, int count, const char** paths) {
    for (int i = 0; i < count; ++i) of(w)->dropped.push_back(paths[i]);
  });
  glfwSetFramebufferSizeCallback(window, [](GLFWwindow*, int, int) {});
}

Image read_window(int w, int h) {
  Image image{w, h, std::vector<uint8_t>(static_cast<size_t>(w) * h * 3)};
  std::vector<uint8_t> bottom_up(image.rgb.size());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, bottom_up.data());
  for (int y = 0; y < h; ++y) {
    std::copy_n(&bottom_up[static_cast<size_t>(h - 1 - y) * w * 3], static_cast<size_t>(w) * 3, &image.rgb[static_cast<size_t>(y) * w * 3]);
  }
  return image;
}

// DejaVu Sans where it is installed: the metrics' units need ·, √, ² and ×, which ImGui's own font lacks.
void load_font() {
  static const ImWchar ranges[] = {0x0020, 0x00FF, 0x2190, 0x21FF, 0x2200, 0x22FF, 0};
  const char* path = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  if (std::FILE* f = std::fopen(path, "rb")) {
    std::fclose(f);
    ImGui::GetIO().Fonts->AddFontFromFileTTF(path, 15.0f, nullptr, ranges);
  }
}

// The renderer's GL objects go while their context is still current.
void close(Viewer& v) {
  v.renderer.reset();
  ImGui_ImplOpenGL2_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(v.window);
  glfwTerminate();
}

}  // namespace

ViewerSummary run_viewer(std::unique_ptr<Show> show, const ViewerOptions& options) {
  glfwSetErrorCallback([](int, const char*) {});
  if (!glfwInit()) {
    const char* display = std::getenv("DISPLAY");
    throw Unavailable(std::string("no display: GLFW could not open one (DISPLAY=") + (display ? display : "unset") +
                      "); run under xvfb-run, or use `puppetry render` (no display needed)");
  }
  glfwWindowHint(GLFW_SAMPLES, options.samples);
  GLFWwindow* window = glfwCreateWindow(options.width, options.height, "Puppetry", nullptr, nullptr);
  if (!window) {
    glfwTerminate();
    throw Unavailable("no OpenGL: GLFW could not create an OpenGL window on this display");
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(options.quit_after_frames > 0 ? 0 : 1);  // measured runs draw as fast as they can
  Viewer v;
  v.o = options;
  v.window = window;
  glfwSetWindowUserPointer(window, &v);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini left in the working folder
  ImGui::StyleColorsDark();
  load_font();
  ImGui_ImplGlfw_InitForOpenGL(window, false);
  ImGui_ImplOpenGL2_Init();
  install_callbacks(window);
  ViewerSummary summary;
  summary.gl = std::string(reinterpret_cast<const char*>(glGetString(GL_RENDERER))) + ", OpenGL " +
               reinterpret_cast<const char*>(glGetString(GL_VERSION));
  try {
    v.load(std::move(show));
    auto last = std::chrono::steady_clock::now();
    const auto first = last;
    double sim_behind_s = 0;
    while (!glfwWindowShouldClose(window)) {
      glfwPollEvents();
      v.open_dropped();
      const auto now = std::chrono::steady_clock::now();
      const double dt = std::chrono::duration<double>(now - last).count();
      last = now;
      if (v.playing && summary.frames_drawn > 0) {
        v.clip_s += dt * v.o.speed;
        if (v.clip_s >= v.length_s()) {
          if (v.o.loop) v.clip_s = std::fmod(v.clip_s, v.length_s());
          else v.clip_s = v.length_s(), v.playing = false;
        }
      }
      const int f = v.frame();
      const auto sim_start = std::chrono::steady_clock::now();
      const int before = v.rollout->simulated_frames();
      v.rollout->state_at(f, v.data.get());
      const double sim_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - sim_start).count();
      const int advanced = v.rollout->simulated_frames() - before;
      // Behind real time when simulating these frames took longer than they last.
      if (advanced > 0 && summary.frames_drawn > 0) sim_behind_s = std::max(sim_behind_s, sim_s - advanced * v.target().frame_time_s() / v.o.speed);
      v.builder->aim(v.o.camera, f);
      v.builder->build({f, v.data.get(), v.rollout.get()}, v.o.overlays);
      int w = 0, h = 0;
      glfwGetFramebufferSize(window, &w, &h);
      v.renderer->draw_to_window(v.builder->scene(), {0, 0, w, h});
      if (v.o.panels) {
        ImGui_ImplOpenGL2_NewFrame();
        ImGui_ImplGlfw_NewFrame();
        ImGui::NewFrame();
        v.panels();
        v.timeline();
        ImGui::Render();
        ImGui_ImplOpenGL2_RenderDrawData(ImGui::GetDrawData());
      }
      ++summary.frames_drawn;
      const bool last_frame = options.quit_after_frames > 0 && summary.frames_drawn >= options.quit_after_frames;
      if (last_frame && !options.screenshot.empty()) write_png(options.screenshot, read_window(w, h));
      glfwSwapBuffers(window);
      if (last_frame) break;
    }
    summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - first).count();
    summary.frames_per_second = summary.seconds > 0 ? summary.frames_drawn / summary.seconds : 0;
    summary.clip_frames_simulated = v.rollout->simulated_frames();
    summary.simulation_steps_per_second = v.rollout->steps_per_second();
    summary.kept_real_time = sim_behind_s < 0.05;  // never more than 50 ms behind the clip's clock
  } catch (...) {
    close(v);
    throw;
  }
  close(v);
  return summary;
}

}  // namespace puppetry::view
