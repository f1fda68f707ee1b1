// An OpenGL context for offscreen drawing, from EGL, with no window and no
// display server: what MuJoCo's renderer (mj_render.h) draws on.
//
// libEGL.so.1 is loaded with dlopen on the first context made, so the
// adapter library itself does not depend on GL: an env that never renders
// never touches it, and a machine without EGL gets LFD_E_UNSUPPORTED from
// render, not a library that fails to load. The display is chosen once per
// process, the first of these on which an OpenGL context can be made:
//   1. Mesa's surfaceless platform (EGL_MESA_platform_surfaceless): no GPU,
//      no X; llvmpipe software rendering on a plain Debian machine,
//   2. each EGL device (EGL_EXT_platform_device): a GPU driver's headless EGL,
//   3. the default display (eglGetDisplay(EGL_DEFAULT_DISPLAY)).
// That display is initialized once and never terminated (contexts of other
// envs may live on it; EGL displays are shared by the whole process). If
// none works, the reasons are kept and every later attempt fails at once
// with the same message.
//
// Each context is the one env's own. It is current only inside a Current
// scope, on the calling thread; the EGL binding that thread had before
// (API, display, surfaces, context) is restored when the scope ends, so a
// host that draws with its own EGL context keeps it.
#ifndef LFD_ADAPTERS_MUJOCO_MJ_EGL_H_
#define LFD_ADAPTERS_MUJOCO_MJ_EGL_H_

#include <memory>
#include <string>

namespace lfd_mujoco {

class GlContext {
 public:
  // A new OpenGL (compatibility profile) context on the process's display.
  // Throws AdapterError: LFD_E_UNSUPPORTED naming every way tried and why
  // it failed (libEGL missing, a platform the library lacks, an EGL error).
  static std::unique_ptr<GlContext> create();
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  // How the process's display was found ("EGL, Mesa surfaceless platform:
  // Mesa Project, OpenGL 4.5 (Compatibility Profile) Mesa 22.3.6"); "" before
  // the first context.
  static std::string description();

  // Makes the context current on this thread for the scope's life. Throws
  // AdapterError(LFD_E_INTERNAL) when EGL refuses.
  class Current {
   public:
    explicit Current(GlContext& gl);
    ~Current();
    Current(const Current&) = delete;
    Current& operator=(const Current&) = delete;

   private:
    GlContext& gl_;
    unsigned api_ = 0;  // the thread's EGL API and binding before
    void* display_ = nullptr;
    void* draw_ = nullptr;
    void* read_ = nullptr;
    void* context_ = nullptr;
  };

 private:
  GlContext(void* display, void* context) : display_(display), context_(context) {}
  void* display_;
  void* context_;
};

}  // namespace lfd_mujoco

#endif  // LFD_ADAPTERS_MUJOCO_MJ_EGL_H_
