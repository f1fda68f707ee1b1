#include "mj_egl.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <dlfcn.h>

#include <cstdio>
#include <cstring>
#include <mutex>
#include <string>
#include <type_traits>
#include <vector>

#include "adapter_error.h"

namespace lfd_mujoco {

using lfd_adapter::raise;

namespace {

// The EGL calls used, looked up in libEGL.so.1 (never linked).
struct Egl {
  decltype(&::eglGetProcAddress) GetProcAddress = nullptr;
  decltype(&::eglQueryString) QueryString = nullptr;
  decltype(&::eglGetDisplay) GetDisplay = nullptr;
  decltype(&::eglInitialize) Initialize = nullptr;
  decltype(&::eglChooseConfig) ChooseConfig = nullptr;
  decltype(&::eglBindAPI) BindAPI = nullptr;
  decltype(&::eglQueryAPI) QueryAPI = nullptr;
  decltype(&::eglCreateContext) CreateContext = nullptr;
  decltype(&::eglDestroyContext) DestroyContext = nullptr;
  decltype(&::eglMakeCurrent) MakeCurrent = nullptr;
  decltype(&::eglGetCurrentContext) GetCurrentContext = nullptr;
  decltype(&::eglGetCurrentDisplay) GetCurrentDisplay = nullptr;
  decltype(&::eglGetCurrentSurface) GetCurrentSurface = nullptr;
  decltype(&::eglGetError) GetError = nullptr;
  PFNEGLGETPLATFORMDISPLAYEXTPROC GetPlatformDisplayEXT = nullptr;
  PFNEGLQUERYDEVICESEXTPROC QueryDevicesEXT = nullptr;
};

// The process's display, found once (see mj_egl.h).
struct Display {
  bool tried = false;
  std::string failure;  // why no display works, when none does
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLConfig config = nullptr;
  std::string description;
};

std::mutex g_mutex;
Egl g_egl;
Display g_display;

const char* egl_error_name(EGLint e) {
  switch (e) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_CURRENT_SURFACE: return "EGL_BAD_CURRENT_SURFACE";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_NATIVE_PIXMAP: return "EGL_BAD_NATIVE_PIXMAP";
    case EGL_BAD_NATIVE_WINDOW: return "EGL_BAD_NATIVE_WINDOW";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
    case EGL_CONTEXT_LOST: return "EGL_CONTEXT_LOST";
    default: return "an unknown EGL error";
  }
}

std::string egl_error(const char* call) {
  const EGLint e = g_egl.GetError();
  char buf[128];
  std::snprintf(buf, sizeof buf, "%s failed (%s, 0x%04x)", call, egl_error_name(e),
                static_cast<unsigned>(e));
  return buf;
}

bool has_extension(const char* list, const char* name) {
  if (list == nullptr) return false;
  const size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

// Loads libEGL.so.1 and its calls; "" on success, else why not.
std::string load_egl() {
  // RTLD_GLOBAL: MuJoCo's own GL loader (inside mjr_makeContext) finds
  // eglGetProcAddress in the process.
  void* lib = dlopen("libEGL.so.1", RTLD_NOW | RTLD_GLOBAL);
  if (lib == nullptr) {
    const char* why = dlerror();
    return std::string("libEGL.so.1 could not be loaded (") + (why ? why : "no reason given") +
           "); Debian: apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri";
  }
  Egl e;
  bool ok = true;
  auto get = [&](auto& fn, const char* name) {
    fn = reinterpret_cast<std::remove_reference_t<decltype(fn)>>(dlsym(lib, name));
    if (fn == nullptr) ok = false;
  };
  get(e.GetProcAddress, "eglGetProcAddress");
  get(e.QueryString, "eglQueryString");
  get(e.GetDisplay, "eglGetDisplay");
  get(e.Initialize, "eglInitialize");
  get(e.ChooseConfig, "eglChooseConfig");
  get(e.BindAPI, "eglBindAPI");
  get(e.QueryAPI, "eglQueryAPI");
  get(e.CreateContext, "eglCreateContext");
  get(e.DestroyContext, "eglDestroyContext");
  get(e.MakeCurrent, "eglMakeCurrent");
  get(e.GetCurrentContext, "eglGetCurrentContext");
  get(e.GetCurrentDisplay, "eglGetCurrentDisplay");
  get(e.GetCurrentSurface, "eglGetCurrentSurface");
  get(e.GetError, "eglGetError");
  if (!ok) return "libEGL.so.1 lacks an EGL 1.4 call";
  e.GetPlatformDisplayEXT = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      e.GetProcAddress("eglGetPlatformDisplayEXT"));
  e.QueryDevicesEXT =
      reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(e.GetProcAddress("eglQueryDevicesEXT"));
  g_egl = e;
  return "";
}

const EGLint kConfigAttributes[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE,
                                    EGL_OPENGL_BIT,   EGL_RED_SIZE,    8,
                                    EGL_GREEN_SIZE,   8,               EGL_BLUE_SIZE,
                                    8,                EGL_NONE};

// Makes a context on `dpy` and releases it; on success fills g_display
// and returns "", else returns why not.
std::string try_display(EGLDisplay dpy, const std::string& how, const char* get_call) {
  if (dpy == EGL_NO_DISPLAY) return how + ": " + egl_error(get_call);
  EGLint major = 0, minor = 0;
  if (!g_egl.Initialize(dpy, &major, &minor)) return how + ": " + egl_error("eglInitialize");
  // Drawing goes to MuJoCo's own framebuffer object, so the context needs
  // no surface: EGL_KHR_surfaceless_context (Mesa and the GPU drivers have it).
  if (!has_extension(g_egl.QueryString(dpy, EGL_EXTENSIONS), "EGL_KHR_surfaceless_context"))
    return how + ": the display lacks EGL_KHR_surfaceless_context";
  EGLConfig config = nullptr;
  EGLint n = 0;
  if (!g_egl.ChooseConfig(dpy, kConfigAttributes, &config, 1, &n))
    return how + ": " + egl_error("eglChooseConfig");
  if (n < 1) return how + ": no EGL config with OpenGL and 8-bit RGB";
  if (!g_egl.BindAPI(EGL_OPENGL_API)) return how + ": " + egl_error("eglBindAPI(EGL_OPENGL_API)");
  EGLContext ctx = g_egl.CreateContext(dpy, config, EGL_NO_CONTEXT, nullptr);
  if (ctx == EGL_NO_CONTEXT) return how + ": " + egl_error("eglCreateContext");
  std::string gl = "OpenGL";
  if (g_egl.MakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx)) {
    using GetString = const unsigned char* (*)(unsigned);
    auto get_string = reinterpret_cast<GetString>(g_egl.GetProcAddress("glGetString"));
    const unsigned char* v = get_string ? get_string(0x1F02 /* GL_VERSION */) : nullptr;
    if (v != nullptr) gl += std::string(" ") + reinterpret_cast<const char*>(v);
    g_egl.MakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    g_egl.DestroyContext(dpy, ctx);
    if (v == nullptr) return how + ": the context gives no GL_VERSION";
  } else {
    const std::string why = egl_error("eglMakeCurrent");
    g_egl.DestroyContext(dpy, ctx);
    return how + ": " + why;
  }
  const char* vendor = g_egl.QueryString(dpy, EGL_VENDOR);
  g_display.display = dpy;
  g_display.config = config;
  g_display.description = "EGL " + std::to_string(major) + "." + std::to_string(minor) + ", " +
                          how + " (" + (vendor ? vendor : "unknown vendor") + "), " + gl;
  return "";
}

// Finds the process's display (g_mutex held); "" on success, else every
// way tried and why it failed.
std::string find_display() {
  const std::string loaded = load_egl();
  if (!loaded.empty()) return loaded;
  const char* client = g_egl.QueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  std::vector<std::string> tried;
  if (g_egl.GetPlatformDisplayEXT != nullptr &&
      has_extension(client, "EGL_MESA_platform_surfaceless")) {
    const std::string why = try_display(
        g_egl.GetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr),
        "Mesa surfaceless platform", "eglGetPlatformDisplayEXT");
    if (why.empty()) return "";
    tried.push_back(why);
  } else {
    tried.push_back("Mesa surfaceless platform: libEGL lacks EGL_MESA_platform_surfaceless");
  }
  if (g_egl.GetPlatformDisplayEXT != nullptr && g_egl.QueryDevicesEXT != nullptr &&
      has_extension(client, "EGL_EXT_platform_device")) {
    EGLDeviceEXT devices[16];
    EGLint n = 0;
    if (!g_egl.QueryDevicesEXT(16, devices, &n)) {
      tried.push_back("EGL devices: " + egl_error("eglQueryDevicesEXT"));
    } else if (n == 0) {
      tried.push_back("EGL devices: none");
    }
    for (EGLint i = 0; i < n; ++i) {
      const std::string why = try_display(
          g_egl.GetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr),
          "EGL device " + std::to_string(i), "eglGetPlatformDisplayEXT");
      if (why.empty()) return "";
      tried.push_back(why);
    }
  } else {
    tried.push_back("EGL devices: libEGL lacks EGL_EXT_platform_device");
  }
  const std::string why =
      try_display(g_egl.GetDisplay(EGL_DEFAULT_DISPLAY), "default EGL display", "eglGetDisplay");
  if (why.empty()) return "";
  tried.push_back(why);
  std::string all;
  for (const std::string& t : tried) all += (all.empty() ? "" : "; ") + t;
  return all;
}

}  // namespace

std::unique_ptr<GlContext> GlContext::create() {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (!g_display.tried) {
    g_display.tried = true;
    g_display.failure = find_display();
  }
  if (!g_display.failure.empty())
    raise(LFD_E_UNSUPPORTED, "no OpenGL context for MuJoCo's renderer: %s",
          g_display.failure.c_str());
  // eglBindAPI is per thread: bind for the creation, then give the thread
  // back the API it had.
  const EGLenum api = g_egl.QueryAPI();
  if (!g_egl.BindAPI(EGL_OPENGL_API))
    raise(LFD_E_UNSUPPORTED, "%s", egl_error("eglBindAPI(EGL_OPENGL_API)").c_str());
  EGLContext ctx = g_egl.CreateContext(g_display.display, g_display.config, EGL_NO_CONTEXT,
                                       nullptr);
  const std::string why = ctx == EGL_NO_CONTEXT ? egl_error("eglCreateContext") : "";
  g_egl.BindAPI(api);
  if (ctx == EGL_NO_CONTEXT)
    raise(LFD_E_UNSUPPORTED, "no OpenGL context for MuJoCo's renderer on %s: %s",
          g_display.description.c_str(), why.c_str());
  return std::unique_ptr<GlContext>(new GlContext(g_display.display, ctx));
}

GlContext::~GlContext() {
  // Not current on any thread here (Current scopes end first).
  g_egl.DestroyContext(display_, context_);
}

std::string GlContext::description() {
  std::lock_guard<std::mutex> lock(g_mutex);
  return g_display.description;
}

GlContext::Current::Current(GlContext& gl) : gl_(gl) {
  // What the thread has current for the API it has bound (OpenGL and OpenGL
  // ES share one slot: making ours current releases either).
  api_ = g_egl.QueryAPI();
  display_ = g_egl.GetCurrentDisplay();
  draw_ = g_egl.GetCurrentSurface(EGL_DRAW);
  read_ = g_egl.GetCurrentSurface(EGL_READ);
  context_ = g_egl.GetCurrentContext();
  if (!g_egl.BindAPI(EGL_OPENGL_API))
    raise(LFD_E_INTERNAL, "%s", egl_error("eglBindAPI(EGL_OPENGL_API)").c_str());
  if (!g_egl.MakeCurrent(gl.display_, EGL_NO_SURFACE, EGL_NO_SURFACE, gl.context_)) {
    const std::string why = egl_error("eglMakeCurrent");
    g_egl.BindAPI(api_);
    raise(LFD_E_INTERNAL, "the env's OpenGL context cannot be made current: %s", why.c_str());
  }
}

GlContext::Current::~Current() {
  g_egl.MakeCurrent(gl_.display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  g_egl.BindAPI(api_);
  if (context_ != EGL_NO_CONTEXT) g_egl.MakeCurrent(display_, draw_, read_, context_);
}

}  // namespace lfd_mujoco
