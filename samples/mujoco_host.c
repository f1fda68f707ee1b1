/*
 * mujoco_host.c -- a MuJoCo host that owns its simulation and lets lfd learn from it.
 *
 * Copy this file when your program already has an mjModel and mjData and its own loop.
 * It shows, in plain C99 against include/lfd/lfd.h and include/lfd/lfd_mujoco.h:
 *
 *   1. the host loads its model and makes its data (here a slider on a rail that must
 *      stop on a target at x = 0.5) and runs its own loop with a noisy PD controller;
 *   2. lfd_mujoco_recorder_* turns that loop into demonstrations: after each of the
 *      host's steps the recorder reads observation, reward, termination and success
 *      through a mapping text (docs/envs/mujoco.md, "The mapping text");
 *   3. behavior cloning ("bc") on those demonstrations;
 *   4. lfd_mujoco_env_attach on the host's *same* model and data, and lfd_evaluate of the
 *      learned policy there; the host's model and data stay the host's (lfd never frees or
 *      reallocates them), and the host keeps stepping them after the env is gone.
 *
 * Build: cc -std=c99 -I<lfd>/include mujoco_host.c -llfd_mujoco -llfd -lmujoco -lm
 * Run:   mujoco_host [--episodes N] [--steps N]
 * Exit status: 0 if the policy succeeds in at least half of the evaluation episodes (a
 * do-nothing controller never does), 1 if a call failed, 3 if it does not, 64 bad usage.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mujoco/mujoco.h>

#include "lfd/lfd.h"
#include "lfd/lfd_mujoco.h"

#define TRY(call)                                                            \
  do {                                                                       \
    lfd_status try_status_ = (call);                                         \
    if (try_status_ != LFD_OK) {                                             \
      fprintf(stderr, "mujoco_host: %s failed: %s: %s\n", #call,             \
              lfd_status_name(try_status_), lfd_last_error());               \
      goto fail;                                                             \
    }                                                                        \
  } while (0)

/* The host's model: a 1 kg slider with a motor, on a rail from -1 to 1. */
static const char kModel[] =
    "<mujoco model='slider'>"
    "  <option timestep='0.01'/>"
    "  <worldbody>"
    "    <site name='target' pos='0.5 0 0' size='0.02'/>"
    "    <body name='cart'>"
    "      <joint name='x' type='slide' axis='1 0 0' range='-1 1' limited='true' damping='0.5'/>"
    "      <geom type='box' size='0.05 0.05 0.05' mass='1'/>"
    "      <site name='tip' pos='0 0 0' size='0.01'/>"
    "    </body>"
    "  </worldbody>"
    "  <actuator><motor name='push' joint='x' gear='4' ctrlrange='-1 1' ctrllimited='true'/>"
    "  </actuator>"
    "</mujoco>";

/* What lfd sees of it. */
static const char kMapping[] =
    "obs x qpos x\n"
    "obs v qvel x\n"
    "obs to_target relpos site:tip site:target x\n"
    "action push\n"
    "reward -1 distance site:tip site:target\n"
    "success distance site:tip site:target below 0.03\n"
    "horizon 150\n";

static mjModel* load_model(void) {
  mjVFS vfs;
  char err[512] = {0};
  mjModel* m;
  mj_defaultVFS(&vfs);
  if (mj_makeEmptyFileVFS(&vfs, "slider.xml", (int)sizeof kModel) != 0) return NULL;
  memcpy(vfs.filedata[vfs.nfile - 1], kModel, sizeof kModel);
  m = mj_loadXML("slider.xml", &vfs, err, (int)sizeof err);
  mj_deleteVFS(&vfs);
  if (m == NULL) fprintf(stderr, "mujoco_host: model: %s\n", err);
  return m;
}

/* The host's controller: PD towards the target, with noise `sigma` on the command. */
static float host_controller(const mjData* d, double sigma, unsigned* rng) {
  double u = 6.0 * (0.5 - d->qpos[0]) - 2.0 * d->qvel[0];
  *rng = *rng * 1664525u + 1013904223u;
  u += sigma * (((double)(*rng >> 8) / 16777216.0) * 2.0 - 1.0);
  return (float)(u > 1 ? 1 : (u < -1 ? -1 : u));
}

int main(int argc, char** argv) {
  int episodes = 20, steps = 1500, i, exit_code = 1;
  unsigned rng = 7;
  mjModel* m = NULL;
  mjData* d = NULL;
  lfd_dataset* ds = NULL;
  lfd_mujoco_recorder* rec = NULL;
  lfd_learner* bc = NULL;
  lfd_policy* policy = NULL;
  lfd_env* env = NULL;
  lfd_config* cfg = NULL;
  lfd_config* attach_cfg = NULL;
  lfd_eval_result learned = LFD_EVAL_RESULT_INIT;
  struct lfd_dataset_info info = LFD_DATASET_INFO_INIT;

  for (i = 1; i < argc; ++i) {
    if (strcmp(argv[i], "--episodes") == 0 && i + 1 < argc) {
      episodes = atoi(argv[++i]);
    } else if (strcmp(argv[i], "--steps") == 0 && i + 1 < argc) {
      steps = atoi(argv[++i]);
    } else {
      fprintf(stderr, "usage: mujoco_host [--episodes N] [--steps N]\n");
      return 64;
    }
  }

  /* 1. The host's simulation. */
  m = load_model();
  if (m == NULL) return 1;
  d = mj_makeData(m);

  /* 2. Demonstrations from the host's own loop: noisy PD from random starts. */
  TRY(lfd_dataset_create(3, 1, &ds));
  TRY(lfd_mujoco_recorder_create(m, d, kMapping, NULL, ds, &rec));
  for (i = 0; i < episodes; ++i) {
    uint32_t flags = 0;
    mj_resetData(m, d);
    rng = rng * 1664525u + 1013904223u;
    d->qpos[0] = -0.8 + 0.6 * ((double)(rng >> 8) / 16777216.0);
    mj_forward(m, d);
    TRY(lfd_mujoco_recorder_begin(rec, 0));
    while (!(flags & (LFD_END_TERMINATED | LFD_END_TRUNCATED))) {
      const float act = host_controller(d, 0.3, &rng);
      d->ctrl[0] = act; /* the host applies the action and steps its own data */
      mj_step(m, d);
      TRY(lfd_mujoco_recorder_step(rec, &act, NULL, &flags));
    }
  }
  TRY(lfd_dataset_info(ds, &info));
  printf("recorded %llu episodes, %llu steps from the host's loop (success %.0f%%)\n",
         (unsigned long long)info.episodes, (unsigned long long)info.steps,
         100.0 * info.success_rate);

  /* 3. Behavior cloning. */
  TRY(lfd_config_create(&cfg));
  TRY(lfd_config_parse(cfg, "hidden=64,64;seed=1"));
  TRY(lfd_learner_create("bc", cfg, &bc));
  TRY(lfd_learner_add_demonstrations(bc, ds));
  TRY(lfd_learner_train(bc, (uint64_t)steps, NULL, NULL));
  TRY(lfd_learner_export_policy(bc, &policy));

  /* 4. The policy on the host's own model and data, through an attached env. */
  /* Episodes start from the model's initial state plus uniform noise on qpos and qvel. */
  TRY(lfd_config_create(&attach_cfg));
  TRY(lfd_config_set(attach_cfg, "reset_noise", "0.4"));
  TRY(lfd_mujoco_env_attach(m, d, kMapping, attach_cfg, &env));
  TRY(lfd_evaluate(policy, env, 20, 100, &learned));
  printf("learned policy on the attached simulation: success %.0f%%, return %.1f\n",
         100.0 * learned.success_rate, learned.mean_return);
  TRY(lfd_env_destroy(env));
  env = NULL;
  /* The model and data are still the host's. */
  mj_resetData(m, d);
  for (i = 0; i < 100; ++i) mj_step(m, d);
  printf("host stepped its data again after the env was destroyed: t = %.2f s\n", d->time);
  exit_code = learned.success_rate >= 0.5 ? 0 : 3;

fail:
  lfd_env_destroy(env);
  lfd_policy_destroy(policy);
  lfd_learner_destroy(bc);
  lfd_config_destroy(cfg);
  lfd_config_destroy(attach_cfg);
  lfd_mujoco_recorder_destroy(rec);
  lfd_dataset_destroy(ds);
  if (d) mj_deleteData(d);
  if (m) mj_deleteModel(m);
  return exit_code;
}
