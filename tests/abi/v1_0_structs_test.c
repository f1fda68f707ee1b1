/* A host compiled against the 1.0 header (tests/abi/v1_0/include, the lfd.h
 * of lfd 1.0 kept unchanged) calls today's library with its own struct sizes:
 * every output struct it passes sits in a larger buffer whose bytes past the
 * 1.0 struct must stay untouched, and every call must succeed and fill the
 * fields the 1.0 header knows. Also the 1.0 record options (without the
 * fields appended in 1.1 and 1.2) and the 1.0 function table. */
#include <stdio.h>
#include <string.h>

#include "lfd/lfd.h"

#if LFD_VERSION_MINOR != 0 || LFD_ABI_VERSION != 1
#error "this test must be compiled against the 1.0 header (tests/abi/v1_0/include)"
#endif

static int failures = 0;

#define CHECK(cond, what)                                                     \
  do {                                                                        \
    if (!(cond)) {                                                            \
      fprintf(stderr, "FAIL: %s (%s:%d) %s\n", what, __FILE__, __LINE__,      \
              lfd_last_error());                                              \
      ++failures;                                                             \
    }                                                                         \
  } while (0)

#define GUARD 32
#define GUARD_BYTE 0xA5

/* A 1.0-sized struct followed by guard bytes. */
#define GUARDED(type, name)          \
  struct {                           \
    type s;                          \
    unsigned char guard[GUARD];      \
  } name;                            \
  memset(&name, GUARD_BYTE, sizeof name); \
  name.s.struct_size = (uint32_t)sizeof(type)

static int guard_intact(const unsigned char* g) {
  int i;
  for (i = 0; i < GUARD; ++i)
    if (g[i] != GUARD_BYTE) return 0;
  return 1;
}

int main(void) {
  lfd_env* env = NULL;
  lfd_dataset* ds = NULL;
  lfd_learner* learner = NULL;
  lfd_policy* policy = NULL;
  lfd_config* cfg = NULL;
  const lfd_api* api;

  CHECK(lfd_version() >= LFD_VERSION_NUMBER, "library at least 1.0");
  CHECK(lfd_env_create("builtin:point_reach", NULL, &env) == LFD_OK, "env_create");
  CHECK(lfd_dataset_create(6, 2, &ds) == LFD_OK, "dataset_create");
  {
    /* The 1.0 lfd_record_options: 32 bytes, no random_prob or max_steps. */
    lfd_record_options opt = LFD_RECORD_OPTIONS_INIT;
    CHECK(sizeof opt == 32, "1.0 record options are 32 bytes");
    opt.episodes = 6;
    CHECK(lfd_record(env, NULL, &opt, ds, NULL, NULL) == LFD_OK, "record with 1.0 options");
  }
  {
    GUARDED(struct lfd_dataset_info, di);
    CHECK(lfd_dataset_info(ds, &di.s) == LFD_OK, "dataset_info");
    CHECK(di.s.episodes == 6 && di.s.obs_dim == 6 && di.s.act_dim == 2, "dataset_info fields");
    CHECK(di.s.struct_size == sizeof di.s, "dataset_info struct_size");
    CHECK(guard_intact(di.guard), "dataset_info wrote past the 1.0 struct");
  }
  {
    GUARDED(lfd_level_info, li);
    CHECK(lfd_dataset_level_info(ds, 0, &li.s) == LFD_OK, "level_info");
    CHECK(li.s.episodes == 6, "level_info fields");
    CHECK(guard_intact(li.guard), "level_info wrote past the 1.0 struct");
  }
  {
    GUARDED(lfd_episode_info, ei);
    CHECK(lfd_dataset_episode_info(ds, 0, &ei.s) == LFD_OK, "episode_info");
    CHECK(ei.s.steps > 0, "episode_info fields");
    CHECK(guard_intact(ei.guard), "episode_info wrote past the 1.0 struct");
  }
  {
    GUARDED(struct lfd_env_info, info);
    CHECK(lfd_env_info(env, &info.s) == LFD_OK, "env_info");
    CHECK(info.s.obs_dim == 6 && strcmp(info.s.name, "builtin:point_reach") == 0,
          "env_info fields");
    CHECK(guard_intact(info.guard), "env_info wrote past the 1.0 struct");
  }
  CHECK(lfd_config_create(&cfg) == LFD_OK, "config_create");
  CHECK(lfd_config_parse(cfg, "steps=200") == LFD_OK, "config_parse");
  CHECK(lfd_learner_create("bc", cfg, &learner) == LFD_OK, "learner_create");
  CHECK(lfd_learner_add_demonstrations(learner, ds) == LFD_OK, "add_demonstrations");
  {
    GUARDED(lfd_train_report, rep);
    CHECK(lfd_learner_iterate(learner, &rep.s) == LFD_OK, "learner_iterate");
    CHECK(rep.s.iteration == 1 && rep.s.steps > 0, "train_report fields");
    CHECK(guard_intact(rep.guard), "train_report wrote past the 1.0 struct");
  }
  CHECK(lfd_learner_train(learner, 0, NULL, NULL) == LFD_OK, "learner_train");
  CHECK(lfd_learner_export_policy(learner, &policy) == LFD_OK, "export_policy");
  {
    GUARDED(struct lfd_policy_info, pi);
    CHECK(lfd_policy_info(policy, &pi.s) == LFD_OK, "policy_info");
    CHECK(pi.s.obs_dim == 6 && strcmp(pi.s.algorithm, "bc") == 0, "policy_info fields");
    CHECK(guard_intact(pi.guard), "policy_info wrote past the 1.0 struct");
  }
  {
    GUARDED(lfd_eval_result, er);
    CHECK(lfd_evaluate(policy, env, 2, 0, &er.s) == LFD_OK, "evaluate");
    CHECK(er.s.episodes == 2, "eval_result fields");
    CHECK(guard_intact(er.guard), "eval_result wrote past the 1.0 struct");
  }
  /* The 1.0 table from today's library: its size is the 1.0 size. */
  api = lfd_get_api(LFD_ABI_VERSION);
  CHECK(api != NULL && api->struct_size == sizeof(lfd_api) && api->abi_version == 1,
        "the version-1 table");
  if (api) {
    struct lfd_policy_info pi = LFD_POLICY_INFO_INIT;
    CHECK(api->policy_info(policy, &pi) == LFD_OK && pi.act_dim == 2, "a call through the table");
  }

  lfd_policy_destroy(policy);
  lfd_learner_destroy(learner);
  lfd_config_destroy(cfg);
  lfd_dataset_destroy(ds);
  lfd_env_destroy(env);
  if (failures) {
    fprintf(stderr, "%d failure(s)\n", failures);
    return 1;
  }
  printf("ok: a 1.0 host's structs against lfd %u\n", (unsigned)lfd_version());
  return 0;
}
