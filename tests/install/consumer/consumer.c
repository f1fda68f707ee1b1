/* A host of the installed SDK: the header's version matches the library's,
 * an adapter task loads (liblfd_mujoco beside liblfd), and a dataset goes
 * out and back in through liblfd_interop (also found beside liblfd). */
#define LFD_EXPERIMENTAL_API
#include <lfd/lfd.h>
#include <lfd/lfd_mujoco.h>
#include <stdio.h>

static int fail(const char* what) {
  fprintf(stderr, "consumer: %s: %s\n", what, lfd_last_error());
  return 1;
}

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  if (lfd_version() != LFD_VERSION_NUMBER) return fail("version");
  lfd_env* env = NULL;
  if (lfd_env_create("mujoco:hopper", NULL, &env) != LFD_OK) return fail("mujoco:hopper");
  lfd_dataset* ds = NULL;
  if (lfd_dataset_create_for_env(env, &ds) != LFD_OK) return fail("dataset");
  float obs[2][11], act[3] = {0.1f, -0.2f, 0.3f}, reward = 0;
  uint32_t flags = 0;
  if (lfd_env_reset(env, 1, obs[0]) != LFD_OK) return fail("reset");
  if (lfd_env_step(env, act, obs[1], &reward, &flags) != LFD_OK) return fail("step");
  if (lfd_dataset_add_episode(ds, 0, 1, &obs[0][0], act, &reward, NULL, LFD_END_TRUNCATED) !=
      LFD_OK)
    return fail("add_episode");
  if (lfd_dataset_export(ds, LFD_FORMAT_CSV, argv[1]) != LFD_OK) return fail("export");
  lfd_dataset* back = NULL;
  const char* paths[1] = {argv[1]};
  if (lfd_dataset_import(paths, 1, NULL, &back) != LFD_OK) return fail("import");
  struct lfd_dataset_info info = LFD_DATASET_INFO_INIT;
  if (lfd_dataset_info(back, &info) != LFD_OK || info.steps != 1) return fail("info");
  lfd_dataset_destroy(back);
  lfd_dataset_destroy(ds);
  lfd_env_destroy(env);
  printf("consumer ok: lfd %u\n", lfd_version());
  return 0;
}
