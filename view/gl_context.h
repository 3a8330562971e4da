// An OpenGL context without a window, for MuJoCo's renderer: EGL on Mesa's surfaceless platform
// (no display needed), else EGL on the default display.
#pragma once
#include <stdexcept>
#include <string>

namespace puppetry::view {

// Rendering cannot happen here (no OpenGL, no display): not the input's fault, so not a
// motion::Error. The commands exit with kExitNoRender on it; validate leaves its sheet out.
struct Unavailable : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class OffscreenGl {
 public:
  OffscreenGl();  // makes the context current on this thread; throws Unavailable saying why not
  ~OffscreenGl();
  OffscreenGl(const OffscreenGl&) = delete;
  OffscreenGl& operator=(const OffscreenGl&) = delete;
  const std::string& description() const { return description_; }  // "EGL 1.5 (Mesa Project, surfaceless)"

 private:
  void* display_ = nullptr;
  void* context_ = nullptr;
  std::string description_;
};

}  // namespace puppetry::view
