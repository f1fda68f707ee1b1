// lfd_env_render through the C ABI: the argument checks, the envs that do
// not render (built-in, Bullet, a host env without a render callback, a
// host table from before the render field), a host render callback's pixels
// and statuses, and outputs left alone on failure. MuJoCo's renderer itself
// is tested in tests/mujoco/mj_render_test.cc.
#define LFD_EXPERIMENTAL_API
#include <vector>

#include "capi/capi_test_util.h"

namespace {

int32_t still_reset(uint64_t, float* obs, void*) {
  obs[0] = 0.0f;
  return 0;
}

int32_t still_step(const float*, float* obs, float* reward, uint32_t* flags, void*) {
  obs[0] = 0.0f;
  *reward = 0.0f;
  *flags = 0;
  return 0;
}

// What the host render callback does, and what it saw.
struct Painter {
  int32_t status = 0;         // returned (non-zero: after lfd_set_error)
  std::string camera = "-";   // "-" = not called, "(null)" = NULL
  uint32_t width = 0, height = 0;
};

int32_t paint(const char* camera, uint32_t width, uint32_t height, uint8_t* rgb, void* user) {
  Painter* p = static_cast<Painter*>(user);
  p->camera = camera ? camera : "(null)";
  p->width = width;
  p->height = height;
  if (p->status != 0) {
    lfd_set_error(p->status, "the painter's reason");
    return p->status;
  }
  for (uint32_t y = 0; y < height; ++y)
    for (uint32_t x = 0; x < width; ++x) {
      uint8_t* px = rgb + (size_t{y} * width + x) * 3;
      px[0] = static_cast<uint8_t>(x);
      px[1] = static_cast<uint8_t>(y);
      px[2] = 7;
    }
  return 0;
}

lfd_env* painter_env(Painter* p, bool with_render = true,
                     uint32_t struct_size = sizeof(lfd_env_callbacks)) {
  lfd_env_callbacks cb =
      lfd_test::box_env_callbacks(1, 1, 0, true, "host:painter", still_reset, still_step);
  cb.struct_size = struct_size;
  if (with_render) cb.render = paint;
  lfd_env* env = nullptr;
  EXPECT_EQ(lfd_env_create_callbacks(&cb, p, &env), LFD_OK) << lfd_last_error();
  return env;
}

TEST(EnvRender, BuiltinEnvsDoNotRenderAndSayWhichDo) {
  lfd_env* env = nullptr;
  ASSERT_LFD_OK(lfd_env_create("builtin:point_reach", nullptr, &env));
  std::vector<uint8_t> rgb(4 * 4 * 3, 0xAB);
  EXPECT_LFD_ERR(lfd_env_render(env, 4, 4, nullptr, rgb.data()), LFD_E_UNSUPPORTED,
                 "does not render");
  const std::string msg = lfd_last_error();
  EXPECT_NE(msg.find("builtin:point_reach"), std::string::npos) << msg;
  EXPECT_NE(msg.find("mujoco"), std::string::npos) << msg;
  EXPECT_NE(msg.find("lfd_env_callbacks.render"), std::string::npos) << msg;
  EXPECT_EQ(rgb, std::vector<uint8_t>(4 * 4 * 3, 0xAB));  // untouched
  lfd_env_destroy(env);
}

TEST(EnvRender, BulletEnvsDoNotRender) {
  lfd_env* env = nullptr;
  ASSERT_LFD_OK(lfd_env_create("bullet:cartpole", nullptr, &env));
  std::vector<uint8_t> rgb(8 * 8 * 3);
  EXPECT_LFD_ERR(lfd_env_render(env, 8, 8, nullptr, rgb.data()), LFD_E_UNSUPPORTED,
                 "bullet:cartpole' does not render; the envs that render are MuJoCo's");
  lfd_env_destroy(env);
}

TEST(EnvRender, BadArgumentsAreRefusedByName) {
  Painter p;
  lfd_env* env = painter_env(&p);
  std::vector<uint8_t> rgb(3 * 9000, 0xAB);
  EXPECT_LFD_ERR(lfd_env_render(env, 0, 4, nullptr, rgb.data()), LFD_E_INVALID_ARGUMENT,
                 "width is 0; expected 1..8192");
  EXPECT_LFD_ERR(lfd_env_render(env, 4, 0, nullptr, rgb.data()), LFD_E_INVALID_ARGUMENT,
                 "height is 0; expected 1..8192");
  EXPECT_LFD_ERR(lfd_env_render(env, LFD_RENDER_MAX_SIZE + 1, 1, nullptr, rgb.data()),
                 LFD_E_INVALID_ARGUMENT, "width is 8193");
  EXPECT_LFD_ERR(lfd_env_render(env, 1, LFD_RENDER_MAX_SIZE + 1, nullptr, rgb.data()),
                 LFD_E_INVALID_ARGUMENT, "height is 8193");
  EXPECT_LFD_ERR(lfd_env_render(env, 4, 4, nullptr, nullptr), LFD_E_INVALID_ARGUMENT,
                 "rgb_out");
  EXPECT_EQ(p.camera, "-");  // refused before the env was asked
  EXPECT_EQ(rgb, std::vector<uint8_t>(3 * 9000, 0xAB));
  EXPECT_LFD_ERR(lfd_env_render(nullptr, 4, 4, nullptr, rgb.data()), LFD_E_INVALID_HANDLE,
                 "env");
  lfd_env_destroy(env);
  EXPECT_LFD_ERR(lfd_env_render(env, 4, 4, nullptr, rgb.data()), LFD_E_INVALID_HANDLE, "env");
}

TEST(EnvRender, HostRenderCallbackDrawsTopRowFirst) {
  Painter p;
  lfd_env* env = painter_env(&p);
  std::vector<uint8_t> rgb(5 * 3 * 3);
  ASSERT_LFD_OK(lfd_env_render(env, 5, 3, nullptr, rgb.data()));
  EXPECT_EQ(p.camera, "(null)");
  EXPECT_EQ(p.width, 5u);
  EXPECT_EQ(p.height, 3u);
  for (uint32_t y = 0; y < 3; ++y)
    for (uint32_t x = 0; x < 5; ++x) {
      EXPECT_EQ(rgb[(y * 5 + x) * 3 + 0], x);
      EXPECT_EQ(rgb[(y * 5 + x) * 3 + 1], y);
      EXPECT_EQ(rgb[(y * 5 + x) * 3 + 2], 7);
    }
  // "" is the default view too; a name reaches the callback as it is.
  ASSERT_LFD_OK(lfd_env_render(env, 5, 3, "", rgb.data()));
  EXPECT_EQ(p.camera, "(null)");
  ASSERT_LFD_OK(lfd_env_render(env, 5, 3, "top", rgb.data()));
  EXPECT_EQ(p.camera, "top");
  lfd_env_destroy(env);
}

TEST(EnvRender, HostRenderStatusesPassOrBecomeCallbackErrors) {
  Painter p;
  lfd_env* env = painter_env(&p);
  std::vector<uint8_t> rgb(2 * 2 * 3, 0xAB);
  for (lfd_status s : {LFD_E_UNSUPPORTED, LFD_E_NOT_FOUND, LFD_E_OUT_OF_MEMORY}) {
    p.status = s;
    EXPECT_LFD_ERR(lfd_env_render(env, 2, 2, "x", rgb.data()), s, "the painter's reason");
    EXPECT_NE(std::string(lfd_last_error()).find("host:painter"), std::string::npos);
  }
  p.status = 99;  // not a status render passes on
  EXPECT_LFD_ERR(lfd_env_render(env, 2, 2, nullptr, rgb.data()), LFD_E_CALLBACK,
                 "env callback 'render' of 'host:painter' returned 99: the painter's reason");
  EXPECT_EQ(rgb, std::vector<uint8_t>(2 * 2 * 3, 0xAB));
  // A failed render changes nothing else: the env still steps.
  float obs = 0, reward = 0, act = 0;
  uint32_t flags = 0;
  ASSERT_LFD_OK(lfd_env_reset(env, 0, &obs));
  ASSERT_LFD_OK(lfd_env_step(env, &act, &obs, &reward, &flags));
  lfd_env_destroy(env);
}

TEST(EnvRender, HostEnvsWithoutTheCallbackDoNotRender) {
  Painter p;
  lfd_env* plain = painter_env(&p, false);
  std::vector<uint8_t> rgb(2 * 2 * 3);
  EXPECT_LFD_ERR(lfd_env_render(plain, 2, 2, nullptr, rgb.data()), LFD_E_UNSUPPORTED,
                 "host:painter' does not render");
  lfd_env_destroy(plain);
  // A table from before the render field: the field is not read, even if
  // the memory behind the old size holds a pointer.
  lfd_env* old = painter_env(&p, true, offsetof(lfd_env_callbacks, render));
  EXPECT_LFD_ERR(lfd_env_render(old, 2, 2, nullptr, rgb.data()), LFD_E_UNSUPPORTED,
                 "does not render");
  EXPECT_EQ(p.camera, "-");
  lfd_env_destroy(old);
}

}  // namespace
