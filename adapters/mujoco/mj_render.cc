#include "mj_render.h"

#include <algorithm>
#include <cstring>
#include <string>

#include "adapter_error.h"
#include "mj_guard.h"

namespace lfd_mujoco {

using lfd_adapter::raise;

namespace {

// Geoms a scene holds; the task suite's models have a few dozen.
constexpr int kMaxGeoms = 2000;

}  // namespace

Renderer::Renderer(const mjModel* m) : gl_(GlContext::create()) {
  mjv_defaultScene(&scene_);
  mjv_defaultOption(&option_);
  mjr_defaultContext(&context_);
  mjvScene* scene = &scene_;
  guarded("mjv_makeScene", LFD_E_OUT_OF_MEMORY, [=] { mjv_makeScene(m, scene, kMaxGeoms); });
  scene_made_ = true;
}

Renderer::~Renderer() {
  if (context_made_) {
    try {
      GlContext::Current current(*gl_);
      mjrContext* context = &context_;
      guarded("mjr_freeContext", [=] { mjr_freeContext(context); });
    } catch (...) {
      // The GL objects go with the context, destroyed below.
    }
  }
  if (scene_made_) {
    try {
      mjvScene* scene = &scene_;
      guarded("mjv_freeScene", [=] { mjv_freeScene(scene); });
    } catch (...) {
    }
  }
}

void Renderer::choose_camera(const mjModel* m, const char* camera, mjvCamera* cam) const {
  mjv_defaultCamera(cam);
  int id = -1;
  if (camera == nullptr) {
    id = m->ncam > 0 ? 0 : -1;
  } else {
    id = mj_name2id(m, mjOBJ_CAMERA, camera);
    if (id < 0 && std::strcmp(camera, "free") != 0) {
      std::string names;
      for (int i = 0; i < m->ncam; ++i) {
        const char* n = m->names + m->name_camadr[i];
        names += std::string(", '") + (*n ? n : "(unnamed)") + "'";
      }
      raise(LFD_E_NOT_FOUND, "no camera '%s'; the model's cameras are 'free'%s", camera,
            names.c_str());
    }
  }
  if (id >= 0) {
    cam->type = mjCAMERA_FIXED;
    cam->fixedcamid = id;
  } else {
    mjv_defaultFreeCamera(m, cam);
  }
}

void Renderer::make_buffer(const mjModel* m, int width, int height) {
  if (context_made_ && width <= buffer_width_ && height <= buffer_height_) return;
  width = std::max(width, buffer_width_);
  height = std::max(height, buffer_height_);
  // mjr_makeContext sizes its offscreen buffer from the model's visual
  // settings: a copy of the struct carries the size asked for, so the
  // model (perhaps a host's) is never written.
  std::unique_ptr<mjModel> sized(new mjModel(*m));
  sized->vis.global.offwidth = width;
  sized->vis.global.offheight = height;
  mjrContext* context = &context_;
  const mjModel* s = sized.get();
  if (context_made_) {
    context_made_ = false;
    guarded("mjr_freeContext", [=] { mjr_freeContext(context); });
  }
  mjr_defaultContext(&context_);
  try {
    guarded("mjr_makeContext", LFD_E_UNSUPPORTED, [=] {
      mjr_makeContext(s, context, mjFONTSCALE_100);
      mjr_setBuffer(mjFB_OFFSCREEN, context);
    });
  } catch (...) {
    // Whatever it made before failing.
    guarded("mjr_freeContext", [=] { mjr_freeContext(context); });
    mjr_defaultContext(&context_);
    throw;
  }
  context_made_ = true;
  if (context_.offWidth < width || context_.offHeight < height)
    raise(LFD_E_UNSUPPORTED, "MuJoCo made a %dx%d offscreen buffer; %dx%d was asked for",
          context_.offWidth, context_.offHeight, width, height);
  buffer_width_ = width;
  buffer_height_ = height;
}

void Renderer::render(const mjModel* m, const mjData* d, uint32_t width, uint32_t height,
                      const char* camera, uint8_t* rgb) {
  mjvCamera cam;
  choose_camera(m, camera, &cam);
  const int w = static_cast<int>(width), h = static_cast<int>(height);
  GlContext::Current current(*gl_);
  make_buffer(m, w, h);
  rows_.resize(size_t{width} * height * 3);

  // mjv_updateScene takes mjData* but only reads it (its scratch use of
  // d's stack is undone before it returns; restored here if it fails).
  mjData* data = const_cast<mjData*>(d);
  const int pstack = data->pstack;
  const mjvOption* option = &option_;
  mjvCamera* c = &cam;
  mjvScene* scene = &scene_;
  mjrContext* context = &context_;
  unsigned char* pixels = rows_.data();
  int gl_error = 0;
  int* gl_error_out = &gl_error;
  try {
    guarded("mjv_updateScene", [=] {
      mjv_updateScene(m, data, option, nullptr, c, mjCAT_ALL, scene);
    });
  } catch (...) {
    data->pstack = pstack;
    throw;
  }
  guarded("mjr_render", [=] {
    const mjrRect viewport = {0, 0, w, h};
    mjr_setBuffer(mjFB_OFFSCREEN, context);
    mjr_render(viewport, scene, context);
    mjr_readPixels(pixels, nullptr, viewport, context);
    *gl_error_out = mjr_getError();
  });
  if (gl_error != 0)
    raise(LFD_E_INTERNAL, "OpenGL error 0x%04x while drawing with MuJoCo's renderer (%s)",
          static_cast<unsigned>(gl_error), GlContext::description().c_str());
  // MuJoCo reads the bottom row first; lfd's images start at the top.
  const size_t row = size_t{width} * 3;
  for (uint32_t y = 0; y < height; ++y)
    std::memcpy(rgb + y * row, rows_.data() + (height - 1 - y) * row, row);
}

}  // namespace lfd_mujoco
