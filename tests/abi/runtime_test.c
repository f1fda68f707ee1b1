/* liblfd_runtime.so against liblfd.so in one process: both are dlopened
 * (RTLD_LOCAL, so each resolves its own copy of every lfd_* name). liblfd
 * records demonstrations and trains a BC policy and a VINS policy (whose
 * actions come from the vins_shoot procedure); the runtime loads their bytes
 * and must give bit-identical actions, one at a time and in batches, the same
 * info and metadata, refuse a corrupt file with LFD_E_FORMAT, and have
 * nothing but its policy calls. Four threads then act on one runtime policy
 * at once (the header's promise for lfd_policy_act) while a fifth loads and
 * destroys other copies of it: every action stays bit-identical (ctest label
 * "threads": the ThreadSanitizer phase runs this against instrumented
 * libraries).
 *   runtime_test LIBLFD LIBLFD_RUNTIME */
#include <dlfcn.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lfd/lfd.h"

static int failures = 0;
#define CHECK(cond, what)                                              \
  do {                                                                 \
    if (!(cond)) {                                                     \
      fprintf(stderr, "FAIL: %s (%s:%d)\n", what, __FILE__, __LINE__); \
      ++failures;                                                      \
    }                                                                  \
  } while (0)

/* The runtime's calls, resolved by name. */
typedef struct {
  void* h;
  lfd_status (*load_memory)(const void*, size_t, lfd_policy**);
  lfd_status (*act)(const lfd_policy*, const float*, float*);
  lfd_status (*act_batch)(const lfd_policy*, uint32_t, const float*, float*);
  lfd_status (*info)(const lfd_policy*, struct lfd_policy_info*);
  lfd_status (*metadata)(const lfd_policy*, const char*, char*, size_t, size_t*);
  lfd_status (*metadata_key_at)(const lfd_policy*, uint32_t, char*, size_t, size_t*);
  lfd_status (*destroy)(lfd_policy*);
  const char* (*last_error)(void);
} runtime_api;

static void* sym(void* h, const char* name) {
  void* p = dlsym(h, name);
  if (!p) {
    fprintf(stderr, "FAIL: the runtime lacks %s\n", name);
    ++failures;
  }
  return p;
}

static int open_runtime(const char* path, runtime_api* r) {
  r->h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
  if (!r->h) {
    fprintf(stderr, "FAIL: dlopen %s: %s\n", path, dlerror());
    return 0;
  }
  *(void**)&r->load_memory = sym(r->h, "lfd_policy_load_memory");
  *(void**)&r->act = sym(r->h, "lfd_policy_act");
  *(void**)&r->act_batch = sym(r->h, "lfd_policy_act_batch");
  *(void**)&r->info = sym(r->h, "lfd_policy_info");
  *(void**)&r->metadata = sym(r->h, "lfd_policy_metadata");
  *(void**)&r->metadata_key_at = sym(r->h, "lfd_policy_metadata_key_at");
  *(void**)&r->destroy = sym(r->h, "lfd_policy_destroy");
  *(void**)&r->last_error = sym(r->h, "lfd_last_error");
  /* Nothing else: no learners, datasets, envs or function table. */
  CHECK(dlsym(r->h, "lfd_learner_create") == NULL, "runtime has no learners");
  CHECK(dlsym(r->h, "lfd_dataset_create") == NULL, "runtime has no datasets");
  CHECK(dlsym(r->h, "lfd_env_create") == NULL, "runtime has no envs");
  CHECK(dlsym(r->h, "lfd_get_api") == NULL, "runtime has no function table");
  CHECK(dlsym(r->h, "lfd_policy_save") == NULL, "runtime does not save policies");
  return failures == 0;
}

/* Trains `algorithm` on `ds` through liblfd and returns the policy's bytes. */
static unsigned char* train(const lfd_api* api, const lfd_dataset* ds, const char* algorithm,
                            const char* config, size_t* size, lfd_policy** policy) {
  lfd_config* cfg = NULL;
  lfd_learner* learner = NULL;
  unsigned char* bytes;
  api->config_create(&cfg);
  api->config_parse(cfg, config);
  if (api->learner_create(algorithm, cfg, &learner) != LFD_OK ||
      api->learner_add_demonstrations(learner, ds) != LFD_OK ||
      api->learner_train(learner, 0, NULL, NULL) != LFD_OK ||
      api->learner_export_policy(learner, policy) != LFD_OK) {
    fprintf(stderr, "FAIL: training %s: %s\n", algorithm, api->last_error());
    exit(1);
  }
  api->learner_destroy(learner);
  api->config_destroy(cfg);
  api->policy_serialize(*policy, NULL, 0, size);
  bytes = (unsigned char*)malloc(*size);
  CHECK(api->policy_serialize(*policy, bytes, *size, size) == LFD_OK, "serialize");
  return bytes;
}

/* ---- Many threads on one runtime policy. */
enum { kActors = 4, kRounds = 20, kLoads = 40 };

typedef struct {
  const runtime_api* rt;
  const lfd_policy* policy;
  const float* obs;      /* n observations of obs_dim */
  const float* expected; /* liblfd's actions for them */
  const unsigned char* bytes;
  size_t size;
  uint32_t n, obs_dim, act_dim;
  int errors;            /* written by this thread only, read after join */
} actor_job;

static void* actor(void* arg) {
  actor_job* j = (actor_job*)arg;
  float act[8];
  uint32_t round, i;
  for (round = 0; round < kRounds; ++round)
    for (i = 0; i < j->n; ++i) {
      if (j->rt->act(j->policy, j->obs + i * j->obs_dim, act) != LFD_OK ||
          memcmp(act, j->expected + i * j->act_dim, sizeof(float) * j->act_dim) != 0)
        ++j->errors;
    }
  return NULL;
}

static void* loader(void* arg) {
  actor_job* j = (actor_job*)arg;
  float act[8];
  int k;
  for (k = 0; k < kLoads; ++k) {
    lfd_policy* p = NULL;
    if (j->rt->load_memory(j->bytes, j->size, &p) != LFD_OK ||
        j->rt->act(p, j->obs, act) != LFD_OK ||
        memcmp(act, j->expected, sizeof(float) * j->act_dim) != 0 || j->rt->destroy(p) != LFD_OK)
      ++j->errors;
  }
  return NULL;
}

static void act_on_threads(const runtime_api* rt, const lfd_policy* policy, const float* obs,
                           const float* expected, uint32_t n, uint32_t obs_dim, uint32_t act_dim,
                           const unsigned char* bytes, size_t size, const char* algorithm) {
  pthread_t threads[kActors + 1];
  actor_job jobs[kActors + 1];
  int t, started = 0, errors = 0;
  char what[128];
  for (t = 0; t <= kActors; ++t) {
    actor_job j = {rt, policy, obs, expected, bytes, size, n, obs_dim, act_dim, 0};
    jobs[t] = j;
  }
  for (t = 0; t <= kActors; ++t)
    if (pthread_create(&threads[t], NULL, t < kActors ? actor : loader, &jobs[t]) == 0) ++started;
  for (t = 0; t < started; ++t) {
    pthread_join(threads[t], NULL);
    errors += jobs[t].errors;
  }
  snprintf(what, sizeof what, "%s: %d threads act bit-identically on one runtime policy",
           algorithm, kActors);
  CHECK(started == kActors + 1 && errors == 0, what);
  printf("ok: %s: %d threads x %u actions on one policy, %d loads beside them: %d errors\n",
         algorithm, kActors, kRounds * n, kLoads, errors);
}

static void compare(const lfd_api* api, const runtime_api* rt, const char* algorithm,
                    const char* config, const lfd_dataset* ds, lfd_env* env) {
  enum { N = 64 };
  size_t size = 0;
  lfd_policy* full = NULL;
  lfd_policy* small = NULL;
  unsigned char* bytes = train(api, ds, algorithm, config, &size, &full);
  struct lfd_env_info ei = LFD_ENV_INFO_INIT;
  struct lfd_policy_info a = LFD_POLICY_INFO_INIT, b = LFD_POLICY_INFO_INIT;
  float obs[N * 16], act_full[N * 8], act_rt[N * 8], batch_full[N * 8], batch_rt[N * 8];
  uint32_t i, k;
  char what[128];

  api->env_info(env, &ei);
  snprintf(what, sizeof what, "%s: the runtime loads the policy", algorithm);
  CHECK(rt->load_memory(bytes, size, &small) == LFD_OK, what);
  if (!small) {
    fprintf(stderr, "  %s\n", rt->last_error());
    return;
  }
  /* Observations along rolled-out episodes (what a host would feed). */
  for (i = 0; i < N; ++i) {
    uint32_t flags = 0;
    float r = 0;
    if (i % 16 == 0) api->env_reset(env, 100 + i, obs + i * ei.obs_dim);
    else {
      memcpy(obs + i * ei.obs_dim, obs + (i - 1) * ei.obs_dim, sizeof(float) * ei.obs_dim);
      api->policy_act(full, obs + (i - 1) * ei.obs_dim, act_full);
      api->env_step(env, act_full, obs + i * ei.obs_dim, &r, &flags);
    }
  }
  for (i = 0; i < N; ++i) {
    CHECK(api->policy_act(full, obs + i * ei.obs_dim, act_full + i * ei.act_dim) == LFD_OK,
          "liblfd acts");
    CHECK(rt->act(small, obs + i * ei.obs_dim, act_rt + i * ei.act_dim) == LFD_OK,
          "the runtime acts");
  }
  CHECK(api->policy_act_batch(full, N, obs, batch_full) == LFD_OK, "liblfd acts in a batch");
  CHECK(rt->act_batch(small, N, obs, batch_rt) == LFD_OK, "the runtime acts in a batch");
  snprintf(what, sizeof what, "%s: bit-identical actions", algorithm);
  CHECK(memcmp(act_full, act_rt, sizeof(float) * N * ei.act_dim) == 0, what);
  snprintf(what, sizeof what, "%s: bit-identical batch actions", algorithm);
  CHECK(memcmp(batch_full, batch_rt, sizeof(float) * N * ei.act_dim) == 0, what);
  for (k = 0; k < N * ei.act_dim; ++k) CHECK(isfinite(act_rt[k]), "finite actions");
  act_on_threads(rt, small, obs, act_full, N, ei.obs_dim, ei.act_dim, bytes, size, algorithm);

  CHECK(api->policy_info(full, &a) == LFD_OK && rt->info(small, &b) == LFD_OK, "info");
  CHECK(memcmp(&a, &b, sizeof a) == 0, "the same info");
  for (k = 0;; ++k) {
    char key[256], v1[4096], v2[4096];
    lfd_status s = rt->metadata_key_at(small, k, key, sizeof key, NULL);
    if (s == LFD_LIST_END) break;
    CHECK(s == LFD_OK, "metadata keys");
    if (s != LFD_OK) break;
    CHECK(api->policy_metadata(full, key, v1, sizeof v1, NULL) == LFD_OK &&
              rt->metadata(small, key, v2, sizeof v2, NULL) == LFD_OK && strcmp(v1, v2) == 0,
          "the same metadata");
  }
  CHECK(k > 0, "a policy has metadata");
  printf("ok: %s policy (%zu bytes, act_kind %u): %u actions bit-identical\n", algorithm, size,
         a.act_kind, N);

  bytes[size / 2] ^= 0xFF; /* corrupt */
  {
    lfd_policy* bad = NULL;
    CHECK(rt->load_memory(bytes, size, &bad) == LFD_E_FORMAT && bad == NULL,
          "the runtime refuses a corrupt policy with LFD_E_FORMAT");
  }
  rt->destroy(small);
  api->policy_destroy(full);
  free(bytes);
}

int main(int argc, char** argv) {
  void* full;
  lfd_get_api_fn get_api;
  const lfd_api* api;
  runtime_api rt;
  lfd_env* env = NULL;
  lfd_dataset* ds = NULL;
  lfd_record_options opt = LFD_RECORD_OPTIONS_INIT;

  if (argc != 3) {
    fprintf(stderr, "usage: runtime_test LIBLFD LIBLFD_RUNTIME\n");
    return 2;
  }
  full = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
  if (!full) {
    fprintf(stderr, "FAIL: dlopen %s: %s\n", argv[1], dlerror());
    return 1;
  }
  *(void**)&get_api = dlsym(full, "lfd_get_api");
  api = get_api ? get_api(LFD_ABI_VERSION) : NULL;
  if (!api) {
    fprintf(stderr, "FAIL: %s has no version-%d table\n", argv[1], LFD_ABI_VERSION);
    return 1;
  }
  if (!open_runtime(argv[2], &rt)) return 1;

  CHECK(api->env_create("builtin:point_reach", NULL, &env) == LFD_OK, "env");
  CHECK(api->dataset_create_for_env(env, &ds) == LFD_OK, "dataset");
  opt.episodes = 8;
  opt.noise = 0.2f;
  CHECK(api->record(env, NULL, &opt, ds, NULL, NULL) == LFD_OK, "record");
  compare(api, &rt, "bc", "steps=300;seed=2", ds, env);
  compare(api, &rt, "vins",
          "value_hidden=16;model_hidden=32,32;steps=200;bc_steps=200;k=8;seed=3", ds, env);
  api->dataset_destroy(ds);
  api->env_destroy(env);
  if (failures) {
    fprintf(stderr, "%d failure(s)\n", failures);
    return 1;
  }
  printf("ok: liblfd_runtime acts as liblfd\n");
  return 0;
}
