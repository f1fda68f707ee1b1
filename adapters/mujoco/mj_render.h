// Offscreen drawing of one env with MuJoCo's own renderer (mjv_ scene,
// mjr_ context) on the env's own GL context (mj_egl.h). An MjEnv makes its
// Renderer on its first render call and frees it with itself.
//
// What is drawn: the model's geoms as the data places them, after the last
// MuJoCo call that computed positions (reset and set_state end with
// mj_forward; a step's positions are those of its last physics substep's
// start, a few milliseconds of simulated time behind qpos). Rendering only
// reads the model and data: it never changes what the env does next.
//
// Cameras: camera NULL is the model's first camera when it has one (the
// task suite's models each define theirs), else the free camera MuJoCo
// frames the whole model with (mjv_defaultFreeCamera). A name is a camera
// of the model, or "free" for that free camera.
#ifndef LFD_ADAPTERS_MUJOCO_MJ_RENDER_H_
#define LFD_ADAPTERS_MUJOCO_MJ_RENDER_H_

#include <mujoco/mujoco.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mj_egl.h"

namespace lfd_mujoco {

class Renderer {
 public:
  // Makes the GL context and the scene for m. Throws AdapterError:
  // LFD_E_UNSUPPORTED when no GL context can be made (GlContext::create).
  explicit Renderer(const mjModel* m);
  ~Renderer();  // frees the GL objects, the scene and the context
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Draws d (of the model given to the constructor) into rgb: width x height
  // x 3 bytes, rows from the top. The offscreen buffer grows to the largest
  // size asked so far. Throws AdapterError: LFD_E_NOT_FOUND for an unknown
  // camera (listing the model's), LFD_E_UNSUPPORTED when MuJoCo cannot
  // make its offscreen buffer at that size, LFD_E_INTERNAL for a GL error.
  void render(const mjModel* m, const mjData* d, uint32_t width, uint32_t height,
              const char* camera, uint8_t* rgb);

 private:
  void choose_camera(const mjModel* m, const char* camera, mjvCamera* cam) const;
  void make_buffer(const mjModel* m, int width, int height);

  std::unique_ptr<GlContext> gl_;
  mjvScene scene_;
  mjvOption option_;
  mjrContext context_;
  bool scene_made_ = false;
  bool context_made_ = false;  // mjr_makeContext has run (GL objects exist)
  int buffer_width_ = 0;
  int buffer_height_ = 0;
  std::vector<uint8_t> rows_;  // bottom-up pixels as MuJoCo reads them
};

}  // namespace lfd_mujoco

#endif  // LFD_ADAPTERS_MUJOCO_MJ_RENDER_H_
