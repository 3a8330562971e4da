#include "view/gl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>

namespace puppetry::view {

namespace {

std::string egl_error() {
  char buf[32];
  std::snprintf(buf, sizeof buf, "EGL error 0x%04x", eglGetError());
  return buf;
}

EGLDisplay open_display(std::string& platform) {
  const char* extensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (extensions && std::string(extensions).find("EGL_MESA_platform_surfaceless") != std::string::npos && get_platform_display) {
    EGLDisplay d = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major = 0, minor = 0;
    if (d != EGL_NO_DISPLAY && eglInitialize(d, &major, &minor)) return platform = "surfaceless", d;
  }
  EGLDisplay d = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  EGLint major = 0, minor = 0;
  if (d != EGL_NO_DISPLAY && eglInitialize(d, &major, &minor)) return platform = "default display", d;
  return EGL_NO_DISPLAY;
}

}  // namespace

OffscreenGl::OffscreenGl() {
  std::string platform;
  EGLDisplay display = open_display(platform);
  if (display == EGL_NO_DISPLAY) {
    throw Unavailable("no OpenGL: EGL found no display (" + egl_error() + "); install libegl-mesa0 and libgl1-mesa-dri");
  }
  display_ = display;
  // MuJoCo 2.2 draws with legacy OpenGL into its own framebuffer: any RGBA config will do.
  const EGLint attributes[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8,
                               EGL_DEPTH_SIZE, 24, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint configs = 0;
  if (!eglChooseConfig(display, attributes, &config, 1, &configs) || configs < 1 || !eglBindAPI(EGL_OPENGL_API)) {
    throw Unavailable("no OpenGL: EGL has no desktop OpenGL configuration (" + egl_error() + ")");
  }
  EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, nullptr);
  if (context == EGL_NO_CONTEXT || !eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
    const std::string why = egl_error();
    if (context != EGL_NO_CONTEXT) eglDestroyContext(display, context);
    throw Unavailable("no OpenGL: EGL could not make a context current without a surface (" + why + ")");
  }
  context_ = context;
  const char* vendor = eglQueryString(display, EGL_VENDOR);
  description_ = std::string("EGL ") + eglQueryString(display, EGL_VERSION) + " (" + (vendor ? vendor : "?") + ", " + platform + ")";
}

OffscreenGl::~OffscreenGl() {
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(display_, context_);
  // No eglTerminate: the display is the process's, shared by every thread's context.
}

}  // namespace puppetry::view
