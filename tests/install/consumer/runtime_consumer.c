/* A host that only runs policies links the runtime library alone. */
#include <lfd/lfd.h>
#include <stdio.h>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  lfd_policy* p = NULL;
  if (lfd_policy_load(argv[1], &p) != LFD_OK) {
    fprintf(stderr, "runtime_consumer: %s\n", lfd_last_error());
    return 1;
  }
  struct lfd_policy_info info = LFD_POLICY_INFO_INIT;
  if (lfd_policy_info(p, &info) != LFD_OK) return 1;
  float obs[64] = {0}, act[64];
  if (info.obs_dim > 64 || info.act_dim > 64 || lfd_policy_act(p, obs, act) != LFD_OK) return 1;
  lfd_policy_destroy(p);
  printf("runtime ok: obs %u act %u\n", info.obs_dim, info.act_dim);
  return 0;
}
