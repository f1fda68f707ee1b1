/*
 * dlopen_host.c -- a host that loads liblfd at run time and runs a trained policy.
 *
 * Copy this file to start a host that must not link against lfd (a plugin, a game
 * engine module, a simulator that picks the library at run time). It shows the whole
 * contract of a dlopen host:
 *
 *   1. dlopen the library ("liblfd.so.<major>", or a path) and resolve ONE symbol,
 *      lfd_get_api; every other call goes through the function table it returns;
 *   2. ask for the table version this file was compiled against (LFD_ABI_VERSION) and
 *      refuse a library that does not serve it, whose major version differs, or that is
 *      older than the header (exit status 2, with the reason);
 *   3. load a policy (.lfdp), print what it is, and act: on synthetic observations, or in
 *      an environment created through the table (e.g. "builtin:point_reach");
 *   4. handle errors: every call returns an lfd_status, and api->last_error() says why.
 *
 * Build (only the header is needed, no -llfd):
 *   cc -std=c99 -Wall -Wextra -pedantic -I<lfd>/include dlopen_host.c -ldl -lm -o dlopen_host
 * Run:
 *   dlopen_host [--library PATH] [--abi-version N] [--steps N] [--env SPEC] POLICY.lfdp
 *   (the library path may also come from the LFD_LIBRARY environment variable)
 *
 * Exit status: 0 success, 1 an lfd call failed unexpectedly, 2 library refused or not
 * found, 64 bad command line.
 */
#define _POSIX_C_SOURCE 200809L

#include <dlfcn.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lfd/lfd.h"

#define STR2(x) #x
#define STR(x) STR2(x)
/* The SONAME of the major version this host was compiled against. */
#define LFD_DEFAULT_LIBRARY "liblfd.so." STR(LFD_VERSION_MAJOR)

/* The part of the table this host uses: everything up to the last version-1 slot. */
#define HOST_TABLE_BYTES \
  (offsetof(lfd_api, evaluate_with_progress) + sizeof(((lfd_api*)0)->evaluate_with_progress))

enum { EXIT_LFD_ERROR = 1, EXIT_REFUSED = 2, EXIT_USAGE = 64 };

static const lfd_api* api; /* the table: every lfd call of this file goes through it */

/* Prints a failed call with its status and message; returns the status. */
static lfd_status report(const char* what, lfd_status status) {
  if (status != LFD_OK) {
    fprintf(stderr, "dlopen_host: %s failed: %s: %s\n", what, api->status_name(status),
            api->last_error());
  }
  return status;
}

/* Resolves lfd_get_api and checks that the library is one this host can use. Returns
   NULL (after printing why) to refuse. */
static const lfd_api* open_library(const char* path, uint32_t abi_version, void** handle_out) {
  void* handle;
  void* symbol;
  lfd_get_api_fn get_api;
  const lfd_api* table;
  uint32_t version;

  handle = dlopen(path, RTLD_NOW | RTLD_LOCAL);
  if (handle == NULL) {
    fprintf(stderr, "dlopen_host: refusing: cannot load %s: %s\n", path, dlerror());
    return NULL;
  }
  *handle_out = handle;
  symbol = dlsym(handle, "lfd_get_api");
  if (symbol == NULL) {
    fprintf(stderr, "dlopen_host: refusing: %s has no lfd_get_api: %s\n", path, dlerror());
    return NULL;
  }
  /* ISO C has no conversion from void* to a function pointer; POSIX guarantees that the
     representations agree, and memcpy says so without a cast. */
  memcpy(&get_api, &symbol, sizeof get_api);

  table = get_api(abi_version);
  if (table == NULL) {
    const lfd_api* v1 = get_api(1);
    fprintf(stderr,
            "dlopen_host: refusing: %s does not serve function-table version %lu "
            "(it serves 1..%lu); this host needs version %lu\n",
            path, (unsigned long)abi_version,
            (unsigned long)(v1 != NULL && v1->abi_version_fn != NULL ? v1->abi_version_fn() : 0),
            (unsigned long)abi_version);
    return NULL;
  }
  if (table->struct_size < HOST_TABLE_BYTES || table->version == NULL) {
    fprintf(stderr,
            "dlopen_host: refusing: %s returned a %lu-byte table; this host uses %lu bytes\n", path,
            (unsigned long)table->struct_size, (unsigned long)HOST_TABLE_BYTES);
    return NULL;
  }
  version = table->version();
  if (version / 1000000u != LFD_VERSION_MAJOR) {
    fprintf(stderr,
            "dlopen_host: refusing: %s is lfd %lu.%lu.%lu, major version %lu; this host was "
            "built for major version %d\n",
            path, (unsigned long)(version / 1000000u), (unsigned long)(version / 1000u % 1000u),
            (unsigned long)(version % 1000u), (unsigned long)(version / 1000000u),
            LFD_VERSION_MAJOR);
    return NULL;
  }
  if (version < (uint32_t)LFD_VERSION_NUMBER) {
    fprintf(stderr,
            "dlopen_host: refusing: %s is lfd %lu.%lu.%lu, older than the header this host "
            "was built with (%d.%d.%d)\n",
            path, (unsigned long)(version / 1000000u), (unsigned long)(version / 1000u % 1000u),
            (unsigned long)(version % 1000u), LFD_VERSION_MAJOR, LFD_VERSION_MINOR,
            LFD_VERSION_PATCH);
    return NULL;
  }
  printf("loaded %s: lfd %lu.%lu.%lu, function table version %lu (%lu bytes)\n", path,
         (unsigned long)(version / 1000000u), (unsigned long)(version / 1000u % 1000u),
         (unsigned long)(version % 1000u), (unsigned long)table->abi_version,
         (unsigned long)table->struct_size);
  return table;
}

static void print_policy_info(const struct lfd_policy_info* info) {
  printf("policy: algorithm '%s', obs_dim %lu, act_dim %lu, %s", info->algorithm,
         (unsigned long)info->obs_dim, (unsigned long)info->act_dim,
         info->action_kind == LFD_SPACE_DISCRETE ? "discrete" : "box");
  if (info->action_kind == LFD_SPACE_DISCRETE)
    printf(" (%lu actions)", (unsigned long)info->n_actions);
  printf(", action by %s, %lu network(s), %llu parameters\n",
         info->act_kind == LFD_ACT_MEAN     ? "mean"
         : info->act_kind == LFD_ACT_ARGMAX ? "argmax"
                                            : "procedure",
         (unsigned long)info->num_networks, (unsigned long long)info->num_parameters);
}

/* Acts on `steps` synthetic observations, one by one and then as one batch, and checks
   that both agree and stay finite. */
static int act_synthetic(const lfd_policy* policy, const struct lfd_policy_info* info,
                         uint32_t steps) {
  uint32_t t, i;
  const uint32_t obs_dim = info->obs_dim, act_dim = info->act_dim;
  float* obs = malloc(sizeof(float) * (size_t)steps * obs_dim);
  float* act = malloc(sizeof(float) * (size_t)steps * act_dim);
  float* batch = malloc(sizeof(float) * (size_t)steps * act_dim);
  double checksum = 0.0, max_diff = 0.0;
  int ok = 0;
  if (obs == NULL || act == NULL || batch == NULL) goto done;

  for (t = 0; t < steps; ++t) {
    for (i = 0; i < obs_dim; ++i) obs[t * obs_dim + i] = (float)sin(0.05 * t + 0.7 * i);
    if (report("policy_act", api->policy_act(policy, obs + t * obs_dim, act + t * act_dim)))
      goto done;
    for (i = 0; i < act_dim; ++i) {
      if (!isfinite(act[t * act_dim + i])) {
        fprintf(stderr, "dlopen_host: action %lu of step %lu is not finite\n", (unsigned long)i,
                (unsigned long)t);
        goto done;
      }
      checksum += act[t * act_dim + i];
    }
  }
  if (report("policy_act_batch", api->policy_act_batch(policy, steps, obs, batch))) goto done;
  for (i = 0; i < steps * act_dim; ++i) {
    double d = fabs((double)batch[i] - (double)act[i]);
    if (d > max_diff) max_diff = d;
  }
  printf(
      "acted on %lu synthetic observations: first action %g, action sum %.6g, "
      "batch vs single max |diff| %.3g\n",
      (unsigned long)steps, (double)act[0], checksum, max_diff);
  if (max_diff > 1e-4) {
    fprintf(stderr, "dlopen_host: lfd_policy_act_batch disagrees with lfd_policy_act\n");
    goto done;
  }
  ok = 1;
done:
  free(obs);
  free(act);
  free(batch);
  return ok;
}

/* Runs the policy in an environment created through the table for `steps` steps. */
static int act_in_env(const lfd_policy* policy, const struct lfd_policy_info* pinfo,
                      const char* spec, uint32_t steps) {
  lfd_env* env = NULL;
  struct lfd_env_info info = LFD_ENV_INFO_INIT;
  float *obs = NULL, *act = NULL;
  float reward = 0.0f;
  uint32_t flags = 0, t, episodes = 0, successes = 0;
  double ret = 0.0, total = 0.0;
  int ok = 0;

  if (report("env_create", api->env_create(spec, NULL, &env))) return 0;
  if (report("env_info", api->env_info(env, &info))) goto done;
  printf("env '%s': obs_dim %lu, act_dim %lu, horizon %lu\n", info.name,
         (unsigned long)info.obs_dim, (unsigned long)info.act_dim, (unsigned long)info.horizon);
  if (info.obs_dim != pinfo->obs_dim || info.act_dim != pinfo->act_dim) {
    fprintf(stderr,
            "dlopen_host: the policy (obs %lu, act %lu) does not fit env '%s' "
            "(obs %lu, act %lu)\n",
            (unsigned long)pinfo->obs_dim, (unsigned long)pinfo->act_dim, info.name,
            (unsigned long)info.obs_dim, (unsigned long)info.act_dim);
    goto done;
  }
  obs = malloc(sizeof(float) * info.obs_dim);
  act = malloc(sizeof(float) * info.act_dim);
  if (obs == NULL || act == NULL) goto done;

  if (report("env_reset", api->env_reset(env, 0, obs))) goto done;
  for (t = 0; t < steps; ++t) {
    if (report("policy_act", api->policy_act(policy, obs, act))) goto done;
    if (report("env_step", api->env_step(env, act, obs, &reward, &flags))) goto done;
    ret += reward;
    if (flags != 0) { /* the episode ended: count it and start the next one */
      ++episodes;
      total += ret;
      ret = 0.0;
      if (flags & LFD_END_SUCCESS) ++successes;
      if (report("env_reset", api->env_reset(env, episodes, obs))) goto done;
    }
  }
  printf("%lu steps in '%s': %lu episode(s) ended, %lu successful, mean return %.3f\n",
         (unsigned long)steps, info.name, (unsigned long)episodes, (unsigned long)successes,
         episodes ? total / episodes : ret);
  ok = 1;
done:
  free(obs);
  free(act);
  report("env_destroy", api->env_destroy(env));
  return ok;
}

/* Misuse must come back as a status with a message, never as a crash. */
static int exercise_errors(lfd_policy* policy, const struct lfd_policy_info* info) {
  float* obs = calloc(info->obs_dim, sizeof(float));
  float* act = calloc(info->act_dim, sizeof(float));
  lfd_status s;
  int ok = 1;
  if (obs == NULL || act == NULL) {
    free(obs);
    free(act);
    return 0;
  }
  obs[0] = (float)NAN;
  s = api->policy_act(policy, obs, act);
  printf("act on a NaN observation -> %s: %s\n", api->status_name(s), api->last_error());
  if (s != LFD_E_NUMERIC) ok = 0;

  if (report("policy_destroy", api->policy_destroy(policy))) ok = 0;
  obs[0] = 0.0f;
  s = api->policy_act(policy, obs, act); /* `policy` is now a destroyed handle */
  printf("act with a destroyed policy -> %s: %s\n", api->status_name(s), api->last_error());
  if (s != LFD_E_INVALID_HANDLE) ok = 0;
  s = api->policy_destroy(policy);
  printf("destroy it again -> %s\n", api->status_name(s));
  if (s != LFD_E_INVALID_HANDLE) ok = 0;
  if (api->policy_destroy(NULL) != LFD_OK) ok = 0; /* NULL is a no-op */
  if (!ok) fprintf(stderr, "dlopen_host: a misuse did not give the documented status\n");
  free(obs);
  free(act);
  return ok;
}

static void usage(void) {
  fprintf(stderr,
          "usage: dlopen_host [--library PATH] [--abi-version N] [--steps N] [--env SPEC] "
          "POLICY.lfdp\n"
          "  --library PATH   library to load (default: $LFD_LIBRARY, else %s)\n"
          "  --abi-version N  function-table version to ask for (default %d)\n"
          "  --steps N        steps to act (default 200)\n"
          "  --env SPEC       act in this environment, e.g. builtin:point_reach\n",
          LFD_DEFAULT_LIBRARY, LFD_ABI_VERSION);
}

int main(int argc, char** argv) {
  const char* library = getenv("LFD_LIBRARY");
  const char* policy_path = NULL;
  const char* env_spec = NULL;
  unsigned long abi_version = LFD_ABI_VERSION, steps = 200;
  void* handle = NULL;
  lfd_policy* policy = NULL;
  struct lfd_policy_info info = LFD_POLICY_INFO_INIT;
  int i, status = EXIT_LFD_ERROR;

  for (i = 1; i < argc; ++i) {
    char* end = NULL;
    if (strcmp(argv[i], "--library") == 0 && i + 1 < argc) {
      library = argv[++i];
    } else if (strcmp(argv[i], "--abi-version") == 0 && i + 1 < argc) {
      abi_version = strtoul(argv[++i], &end, 10);
      if (*end != '\0' || abi_version > UINT32_MAX) {
        usage();
        return EXIT_USAGE;
      }
    } else if (strcmp(argv[i], "--steps") == 0 && i + 1 < argc) {
      steps = strtoul(argv[++i], &end, 10);
      if (*end != '\0' || steps == 0 || steps > 1000000) {
        usage();
        return EXIT_USAGE;
      }
    } else if (strcmp(argv[i], "--env") == 0 && i + 1 < argc) {
      env_spec = argv[++i];
    } else if (argv[i][0] != '-' && policy_path == NULL) {
      policy_path = argv[i];
    } else {
      usage();
      return EXIT_USAGE;
    }
  }
  if (library == NULL || library[0] == '\0') library = LFD_DEFAULT_LIBRARY;

  api = open_library(library, (uint32_t)abi_version, &handle);
  if (api == NULL) {
    if (handle != NULL) dlclose(handle);
    return EXIT_REFUSED;
  }
  if (policy_path == NULL) {
    usage();
    status = EXIT_USAGE;
    goto done;
  }

  if (report("policy_load", api->policy_load(policy_path, &policy))) goto done;
  if (report("policy_info", api->policy_info(policy, &info))) goto done;
  print_policy_info(&info);

  if (env_spec != NULL ? !act_in_env(policy, &info, env_spec, (uint32_t)steps)
                       : !act_synthetic(policy, &info, (uint32_t)steps)) {
    goto done;
  }
  if (!exercise_errors(policy, &info)) {
    policy = NULL; /* destroyed by exercise_errors */
    goto done;
  }
  policy = NULL;
  status = 0;
  printf("dlopen_host: OK\n");
done:
  if (policy != NULL) api->policy_destroy(policy);
  dlclose(handle);
  return status;
}
