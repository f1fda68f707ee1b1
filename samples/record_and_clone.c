/*
 * record_and_clone.c -- a host simulator, imperfect demonstrations, behavior cloning.
 *
 * Copy this file to connect your own simulator to lfd. It shows, in plain C99 against
 * include/lfd/lfd.h:
 *
 *   1. a host environment given to lfd through lfd_env_create_callbacks: a point on a
 *      2-D table that must come to rest on a target (obs: position, velocity, target;
 *      action: a force in [-1, 1]^2), with get/set state and a destroy callback that frees
 *      the host's own state;
 *   2. demonstrations recorded by the host's own scripted controller at two quality
 *      levels (level 0: a well-tuned controller; level 1: a badly damped, noisy one) with
 *      lfd_dataset_begin_episode / add_step / end_episode, saved and loaded back;
 *   3. behavior cloning ("bc") trained on all of them with a progress callback, the
 *      policy exported, saved, and loaded back as a host that ships it would;
 *   4. lfd_evaluate of that policy on the host environment, next to the demonstrators
 *      and a zero and a random controller.
 *
 * Build: cc -std=c99 -Wall -Wextra -pedantic -I<lfd>/include record_and_clone.c -llfd -lm
 * Run:   record_and_clone [--steps N] [--episodes N] [POLICY_OUT [DATASET_OUT]]
 *        (defaults: policy.lfdp, demos.lfdd in the current directory; --steps is the
 *        training budget in gradient steps, --episodes the demonstrations per level)
 *
 * Exit status: 0 if the learned policy beats both the zero and the random controller,
 * 1 if an lfd call failed, 3 if the policy is no better than those, 64 bad command line.
 */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lfd/lfd.h"

/* Calls an lfd function; on failure prints the call, the status name and lfd's message,
   and jumps to the function's cleanup label `fail`. */
#define TRY(call)                                                     \
  do {                                                                \
    lfd_status try_status_ = (call);                                  \
    if (try_status_ != LFD_OK) {                                      \
      fprintf(stderr, "record_and_clone: %s failed: %s: %s\n", #call, \
              lfd_status_name(try_status_), lfd_last_error());        \
      goto fail;                                                      \
    }                                                                 \
  } while (0)

/* ------------------------------------------------------------------------ */
/* The host simulator: a point that must come to rest on a target           */
/* ------------------------------------------------------------------------ */

#define OBS_DIM 6   /* px py vx vy tx ty */
#define ACT_DIM 2   /* force x, y in [-1, 1] */
#define HORIZON 60  /* lfd truncates episodes here */
#define STATE_DIM 7 /* px py vx vy tx ty t */

typedef struct {
  double p[2], v[2], target[2];
  uint32_t t;
} Table;

/* A small deterministic generator (SplitMix64): the host's own randomness. */
static uint64_t next_u64(uint64_t* s) {
  uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
static double uniform(uint64_t* s, double lo, double hi) {
  return lo + (hi - lo) * ((double)(next_u64(s) >> 11) / 9007199254740992.0);
}
static double gaussian(uint64_t* s) { /* Box-Muller */
  const double u = uniform(s, 1e-12, 1.0), w = uniform(s, 0.0, 6.283185307179586);
  return sqrt(-2.0 * log(u)) * cos(w);
}
static double clip(double x, double lo, double hi) { return x < lo ? lo : x > hi ? hi : x; }

static void write_obs(const Table* tb, float* obs) {
  int i;
  for (i = 0; i < 2; ++i) {
    obs[i] = (float)tb->p[i];
    obs[2 + i] = (float)tb->v[i];
    obs[4 + i] = (float)tb->target[i];
  }
}

/* lfd_env_callbacks.reset: a random start, a target at least 0.4 away. */
static int32_t table_reset(uint64_t seed, float* obs_out, void* user) {
  Table* tb = user;
  uint64_t s = seed * 0x2545F4914F6CDD1Dull + 1;
  int i;
  for (i = 0; i < 2; ++i) tb->p[i] = uniform(&s, -1.0, 1.0);
  do {
    for (i = 0; i < 2; ++i) tb->target[i] = uniform(&s, -0.8, 0.8);
  } while (hypot(tb->p[0] - tb->target[0], tb->p[1] - tb->target[1]) < 0.4);
  tb->v[0] = tb->v[1] = 0.0;
  tb->t = 0;
  write_obs(tb, obs_out);
  return 0;
}

/* lfd_env_callbacks.step: force with friction, walls at +-1. Reward -0.1 * distance per
   step, +1 when the point rests (speed < 0.5) within 0.08 of the target. */
static int32_t table_step(const float* act, float* obs_out, float* reward_out,
                          uint32_t* end_flags_out, void* user) {
  Table* tb = user;
  double d;
  int i;
  for (i = 0; i < 2; ++i) {
    tb->v[i] += 0.25 * (double)act[i] - 0.1 * tb->v[i]; /* lfd clipped act to the bounds */
    tb->p[i] += 0.1 * tb->v[i];
    if (tb->p[i] > 1.0) tb->p[i] = 1.0, tb->v[i] = tb->v[i] < 0.0 ? tb->v[i] : 0.0;
    if (tb->p[i] < -1.0) tb->p[i] = -1.0, tb->v[i] = tb->v[i] > 0.0 ? tb->v[i] : 0.0;
  }
  ++tb->t;
  write_obs(tb, obs_out);
  d = hypot(tb->p[0] - tb->target[0], tb->p[1] - tb->target[1]);
  *reward_out = (float)(-0.1 * d);
  *end_flags_out = 0;
  if (d < 0.08 && hypot(tb->v[0], tb->v[1]) < 0.5) {
    *reward_out += 1.0f;
    *end_flags_out = LFD_END_TERMINATED | LFD_END_SUCCESS;
  }
  return 0;
}

/* Optional callbacks: full state access (learners that need oracle resets use them). */
static int32_t table_get_state(double* s, void* user) {
  const Table* tb = user;
  s[0] = tb->p[0], s[1] = tb->p[1], s[2] = tb->v[0], s[3] = tb->v[1];
  s[4] = tb->target[0], s[5] = tb->target[1], s[6] = (double)tb->t;
  return 0;
}
static int32_t table_set_state(const double* s, float* obs_out, void* user) {
  Table* tb = user;
  if (s[6] < 0.0 || s[6] > HORIZON) return 1; /* lfd reports LFD_E_CALLBACK */
  tb->p[0] = s[0], tb->p[1] = s[1], tb->v[0] = s[2], tb->v[1] = s[3];
  tb->target[0] = s[4], tb->target[1] = s[5], tb->t = (uint32_t)s[6];
  write_obs(tb, obs_out);
  return 0;
}
/* lfd calls this once from lfd_env_destroy: the env owns the Table from then on. */
static void table_destroy(void* user) { free(user); }

static lfd_status create_table_env(lfd_env** out) {
  static const float low[ACT_DIM] = {-1.0f, -1.0f}, high[ACT_DIM] = {1.0f, 1.0f};
  lfd_env_callbacks cb;
  lfd_status s;
  Table* tb = calloc(1, sizeof *tb);
  if (tb == NULL) return LFD_E_OUT_OF_MEMORY;
  memset(&cb, 0, sizeof cb);
  cb.struct_size = sizeof cb;
  cb.obs_dim = OBS_DIM;
  cb.act_dim = ACT_DIM;
  cb.action_kind = LFD_SPACE_BOX;
  cb.n_actions = 0;
  cb.horizon = HORIZON;
  cb.state_dim = STATE_DIM;
  cb.action_low = low;
  cb.action_high = high;
  cb.name = "host:table_reach";
  cb.reset = table_reset;
  cb.step = table_step;
  cb.get_state = table_get_state;
  cb.set_state = table_set_state;
  cb.destroy = table_destroy;
  s = lfd_env_create_callbacks(&cb, tb, out);
  if (s != LFD_OK) free(tb); /* not handed over: destroy is only called for a created env */
  return s;
}

/* ------------------------------------------------------------------------ */
/* Host-side controllers                                                    */
/* ------------------------------------------------------------------------ */

typedef struct {
  const char* name;
  double kp, kd;      /* PD gains toward the target */
  double noise;       /* Gaussian noise added to each force */
  double random_prob; /* probability of a uniformly random force instead */
  uint64_t rng;
} Controller;

static void controller_act(Controller* c, const float* obs, float* act) {
  int i;
  const int random_step = c->random_prob > 0.0 && uniform(&c->rng, 0.0, 1.0) < c->random_prob;
  for (i = 0; i < ACT_DIM; ++i) {
    double u = c->kp * ((double)obs[4 + i] - obs[i]) - c->kd * (double)obs[2 + i];
    if (c->noise > 0.0) u += c->noise * gaussian(&c->rng);
    if (random_step) u = uniform(&c->rng, -1.0, 1.0);
    act[i] = (float)clip(u, -1.0, 1.0);
  }
}

/* Runs one episode of `c` (or of `policy` when c is NULL) in `env` from `seed`, recording
   it into `ds` at `level` when ds is not NULL. */
static lfd_status run_episode(lfd_env* env, Controller* c, const lfd_policy* policy, uint64_t seed,
                              lfd_dataset* ds, int32_t level, double* return_out,
                              uint32_t* flags_out, uint32_t* length_out) {
  float obs[OBS_DIM], next[OBS_DIM], act[ACT_DIM], reward = 0.0f;
  uint32_t flags = 0, t = 0;
  double ret = 0.0;
  lfd_status s = lfd_env_reset(env, seed, obs);
  if (s == LFD_OK && ds != NULL) s = lfd_dataset_begin_episode(ds, level);
  while (s == LFD_OK && flags == 0) {
    if (t > HORIZON) return LFD_E_INTERNAL; /* lfd must have truncated at the horizon */
    if (c != NULL) {
      controller_act(c, obs, act);
    } else {
      s = lfd_policy_act(policy, obs, act);
      if (s != LFD_OK) break;
    }
    s = lfd_env_step(env, act, next, &reward, &flags);
    if (s != LFD_OK) break;
    if (ds != NULL) s = lfd_dataset_add_step(ds, obs, act, reward);
    ret += reward;
    memcpy(obs, next, sizeof obs);
    ++t;
  }
  if (s == LFD_OK && ds != NULL) s = lfd_dataset_end_episode(ds, obs, flags);
  if (s != LFD_OK && ds != NULL) {
    const lfd_status original = s;
    lfd_dataset_discard_episode(ds); /* keep the dataset consistent */
    s = original;
  }
  *return_out = ret;
  *flags_out = flags;
  *length_out = t;
  return s;
}

/* Evaluates a host controller the way lfd_evaluate evaluates a policy: episode i is reset
   with seed + i. */
static lfd_status evaluate_controller(lfd_env* env, Controller* c, uint32_t episodes, uint64_t seed,
                                      lfd_eval_result* out) {
  double sum = 0.0, sum_sq = 0.0, successes = 0.0, length = 0.0;
  uint32_t i;
  for (i = 0; i < episodes; ++i) {
    double ret;
    uint32_t flags, len;
    const lfd_status s = run_episode(env, c, NULL, seed + i, NULL, 0, &ret, &flags, &len);
    if (s != LFD_OK) return s;
    sum += ret;
    sum_sq += ret * ret;
    successes += (flags & LFD_END_SUCCESS) ? 1.0 : 0.0;
    length += len;
  }
  out->episodes = episodes;
  out->mean_return = sum / episodes;
  out->std_return = sqrt(fmax(0.0, sum_sq / episodes - out->mean_return * out->mean_return));
  out->success_rate = successes / episodes;
  out->mean_length = length / episodes;
  return LFD_OK;
}

/* ------------------------------------------------------------------------ */
/* Training progress                                                        */
/* ------------------------------------------------------------------------ */

typedef struct {
  double last_print;
} ProgressState;

/* Called by lfd about every 100 ms of training on this thread; prints twice a second.
   Returning non-zero would cancel training (LFD_E_CANCELLED). */
static int32_t on_progress(const lfd_progress* p, void* user) {
  ProgressState* ps = user;
  if (p->elapsed_seconds - ps->last_print >= 0.5 || (p->total != 0 && p->done >= p->total)) {
    ps->last_print = p->elapsed_seconds;
    printf("  %s: %llu/%llu steps, loss %.4f, validation %.4f, %.1f s\n", p->phase,
           (unsigned long long)p->done, (unsigned long long)p->total, p->loss, p->value,
           p->elapsed_seconds);
    fflush(stdout);
  }
  return 0;
}

/* ------------------------------------------------------------------------ */
/* main                                                                     */
/* ------------------------------------------------------------------------ */

static void print_row(const char* name, const lfd_eval_result* r) {
  printf("  %-26s %8lu %8.0f%% %9.3f +- %-7.3f %7.1f\n", name, (unsigned long)r->episodes,
         100.0 * r->success_rate, r->mean_return, r->std_return, r->mean_length);
}

int main(int argc, char** argv) {
  const char* policy_path = "policy.lfdp";
  const char* dataset_path = "demos.lfdd";
  unsigned long budget = 3000, episodes_per_level = 30;
  const uint32_t eval_episodes = 50;
  const uint64_t eval_seed = 100000;
  int positional = 0, i, exit_status = 1;

  lfd_env* env = NULL;
  lfd_dataset* recorded = NULL;
  lfd_dataset* demos = NULL;
  lfd_config* cfg = NULL;
  lfd_learner* learner = NULL;
  lfd_policy* trained = NULL;
  lfd_policy* policy = NULL;
  struct lfd_dataset_info dinfo = LFD_DATASET_INFO_INIT;
  lfd_eval_result level_eval[2] = {LFD_EVAL_RESULT_INIT, LFD_EVAL_RESULT_INIT};
  lfd_eval_result zero_eval = LFD_EVAL_RESULT_INIT, random_eval = LFD_EVAL_RESULT_INIT;
  lfd_eval_result bc_eval = LFD_EVAL_RESULT_INIT;
  ProgressState progress = {-1.0};
  char budget_text[32];
  uint32_t level;

  /* Level 0 is the better demonstrator, level 1 the worse (lfd's convention). */
  Controller demonstrators[2] = {
      {"level 0: tuned PD", 3.0, 1.5, 0.1, 0.0, 11},
      {"level 1: underdamped noisy", 3.0, 0.2, 0.8, 0.4, 12},
  };
  Controller zero = {"zero force", 0.0, 0.0, 0.0, 0.0, 13};
  Controller random_force = {"random force", 0.0, 0.0, 0.0, 1.0, 14};

  for (i = 1; i < argc; ++i) {
    char* end = NULL;
    if (strcmp(argv[i], "--steps") == 0 && i + 1 < argc) {
      budget = strtoul(argv[++i], &end, 10);
      if (*end != '\0' || budget == 0 || budget > 100000000ul) goto usage;
    } else if (strcmp(argv[i], "--episodes") == 0 && i + 1 < argc) {
      episodes_per_level = strtoul(argv[++i], &end, 10);
      if (*end != '\0' || episodes_per_level == 0 || episodes_per_level > 100000ul) goto usage;
    } else if (argv[i][0] != '-' && positional == 0) {
      policy_path = argv[i], ++positional;
    } else if (argv[i][0] != '-' && positional == 1) {
      dataset_path = argv[i], ++positional;
    } else {
      goto usage;
    }
  }
  printf("record_and_clone: lfd %lu (header %d), env 'host:table_reach'\n",
         (unsigned long)lfd_version(), LFD_VERSION_NUMBER);

  /* 1. The host environment, through callbacks. */
  TRY(create_table_env(&env));

  /* 2. Record demonstrations at two quality levels. */
  TRY(lfd_dataset_create(OBS_DIM, ACT_DIM, &recorded));
  TRY(lfd_dataset_set_field(recorded, "position", 0, 2));
  TRY(lfd_dataset_set_field(recorded, "velocity", 2, 2));
  TRY(lfd_dataset_set_field(recorded, "goal", 4, 2));
  TRY(lfd_dataset_set_metadata(recorded, "task", "host:table_reach"));
  TRY(lfd_dataset_set_metadata(recorded, "generator", "samples/record_and_clone.c"));
  for (level = 0; level < 2; ++level) {
    unsigned long e;
    for (e = 0; e < episodes_per_level; ++e) {
      double ret;
      uint32_t flags, len;
      TRY(run_episode(env, &demonstrators[level], NULL, 1 + level * 100000 + e, recorded,
                      (int32_t)level, &ret, &flags, &len));
    }
  }
  TRY(lfd_dataset_save(recorded, dataset_path));

  /* Load it back, as a separate training process would. */
  TRY(lfd_dataset_load(dataset_path, &demos));
  TRY(lfd_dataset_info(demos, &dinfo));
  printf("recorded %llu episodes, %llu steps at %lu quality levels into %s\n",
         (unsigned long long)dinfo.episodes, (unsigned long long)dinfo.steps,
         (unsigned long)dinfo.num_levels, dataset_path);
  for (level = 0; level < dinfo.num_levels; ++level) {
    lfd_level_info li = LFD_LEVEL_INFO_INIT;
    TRY(lfd_dataset_level_info(demos, level, &li));
    printf("  level %ld: %llu episodes, success %.0f%%, return %.3f +- %.3f, length %.1f\n",
           (long)li.level, (unsigned long long)li.episodes, 100.0 * li.success_rate, li.mean_return,
           li.std_return, li.mean_length);
  }
  if (dinfo.episodes != 2 * episodes_per_level || dinfo.num_levels != 2) {
    fprintf(stderr,
            "record_and_clone: the loaded dataset has %llu episodes at %lu levels, "
            "expected %lu at 2\n",
            (unsigned long long)dinfo.episodes, (unsigned long)dinfo.num_levels,
            2 * episodes_per_level);
    goto fail;
  }

  /* 3. Behavior cloning on all demonstrations. Keys: docs/learners/bc.md. */
  sprintf(budget_text, "%lu", budget);
  TRY(lfd_config_create(&cfg));
  TRY(lfd_config_set(cfg, "hidden", "64,64"));
  TRY(lfd_config_set(cfg, "steps", budget_text));
  TRY(lfd_config_set(cfg, "seed", "1"));
  TRY(lfd_learner_create("bc", cfg, &learner));
  TRY(lfd_learner_add_demonstrations(learner, demos));
  printf("training bc (hidden 64,64, at most %lu gradient steps)\n", budget);
  TRY(lfd_learner_train(learner, budget, on_progress, &progress));
  TRY(lfd_learner_export_policy(learner, &trained));
  TRY(lfd_policy_save(trained, policy_path));

  /* Load the saved file back, as the shipped host will; it must act exactly the same. */
  TRY(lfd_policy_load(policy_path, &policy));
  {
    float obs[OBS_DIM] = {0.5f, -0.5f, 0.1f, 0.0f, -0.2f, 0.3f}, a1[ACT_DIM], a2[ACT_DIM];
    TRY(lfd_policy_act(trained, obs, a1));
    TRY(lfd_policy_act(policy, obs, a2));
    if (memcmp(a1, a2, sizeof a1) != 0) {
      fprintf(stderr,
              "record_and_clone: the reloaded policy acts differently (%g, %g) vs "
              "(%g, %g)\n",
              (double)a2[0], (double)a2[1], (double)a1[0], (double)a1[1]);
      goto fail;
    }
  }
  printf("saved the policy to %s\n", policy_path);

  /* 4. Evaluate: the learned policy through lfd_evaluate, the host's controllers through
     the same episodes (seeds eval_seed + i). */
  TRY(lfd_evaluate(policy, env, eval_episodes, eval_seed, &bc_eval));
  for (level = 0; level < 2; ++level)
    TRY(evaluate_controller(env, &demonstrators[level], eval_episodes, eval_seed,
                            &level_eval[level]));
  TRY(evaluate_controller(env, &zero, eval_episodes, eval_seed, &zero_eval));
  TRY(evaluate_controller(env, &random_force, eval_episodes, eval_seed, &random_eval));

  printf("\n  %-26s %8s %9s %21s %7s\n", "controller", "episodes", "success", "return", "length");
  print_row(demonstrators[0].name, &level_eval[0]);
  print_row(demonstrators[1].name, &level_eval[1]);
  print_row(zero.name, &zero_eval);
  print_row(random_force.name, &random_eval);
  print_row("bc (learned, reloaded)", &bc_eval);
  printf("\n");

  if (bc_eval.episodes != eval_episodes) {
    fprintf(stderr, "record_and_clone: lfd_evaluate ran %lu episodes, asked for %lu\n",
            (unsigned long)bc_eval.episodes, (unsigned long)eval_episodes);
    goto fail;
  }
  if (bc_eval.mean_return > zero_eval.mean_return &&
      bc_eval.mean_return > random_eval.mean_return &&
      bc_eval.success_rate > zero_eval.success_rate &&
      bc_eval.success_rate > random_eval.success_rate) {
    printf("record_and_clone: OK: the cloned policy beats the zero and random controllers\n");
    exit_status = 0;
  } else {
    printf(
        "record_and_clone: FAIL: the cloned policy does not beat the zero and random "
        "controllers\n");
    exit_status = 3;
  }

fail:
  /* Destroying NULL is a no-op, so one cleanup path serves every exit. */
  lfd_policy_destroy(policy);
  lfd_policy_destroy(trained);
  lfd_learner_destroy(learner);
  lfd_config_destroy(cfg);
  lfd_dataset_destroy(demos);
  lfd_dataset_destroy(recorded);
  lfd_env_destroy(env); /* calls table_destroy */
  return exit_status;

usage:
  fprintf(stderr,
          "usage: record_and_clone [--steps N] [--episodes N] "
          "[POLICY_OUT [DATASET_OUT]]\n");
  return 64;
}
