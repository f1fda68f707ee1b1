/*
 * lfd_mujoco.h -- the MuJoCo 2.2 adapter (liblfd_mujoco.so).
 *
 * Tasks are also reachable without this header through
 * lfd_env_create("mujoco:<task>?key=value", ...), which loads the adapter at
 * run time. This header is for hosts that link the adapter to build an env
 * from their own MJCF file or to attach lfd to a simulation they own.
 *
 * Every MuJoCo call made by the adapter is guarded: MuJoCo's error handler
 * (which by default waits on stdin and exits) is replaced, for the duration
 * of each call, by one that returns control to the adapter, so an error
 * becomes a status with MuJoCo's message (lfd_last_error()) and never ends
 * the host. A NaN/huge state, or MuJoCo's own silent reset of one, ends the
 * episode with LFD_END_TRUNCATED | LFD_END_SIM_FAILURE.
 *
 * Errors are reported like the core's: an lfd_status, and a message for
 * lfd_last_error().
 *
 * THE MAPPING TEXT (lfd_mujoco_env_create_from_file, _attach, recorder)
 * says which parts of the model form the observation and the action, and
 * how reward, termination and success are computed. Its grammar is
 * documented in docs/envs/mujoco.md ("The mapping text").
 */
#ifndef LFD_LFD_MUJOCO_H_
#define LFD_LFD_MUJOCO_H_

#include "lfd/lfd.h"

#if defined(__GNUC__) || defined(__clang__)
#define LFD_MUJOCO_API __attribute__((visibility("default")))
#else
#define LFD_MUJOCO_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

struct mjModel_; /* MuJoCo's mjModel */
struct mjData_;  /* MuJoCo's mjData */

/** Creates a task of the suite ("hopper", "walker2d", "halfcheetah", "ant",
 *  "inverted_double_pendulum", "reach", "push", "pick_and_place"); the same
 *  as lfd_env_create("mujoco:<task>", cfg, out). */
LFD_MUJOCO_API lfd_status lfd_mujoco_env_create(const char* task, const lfd_config* cfg,
                                                lfd_env** out);

/** Creates an env from any MJCF file and a mapping text. `cfg` (may be NULL)
 *  sets frame_skip, horizon, reset noise and name (see docs/envs.md).
 *  Errors: LFD_E_INVALID_ARGUMENT, LFD_E_IO (file missing), LFD_E_FORMAT (a
 *  bad MJCF file, with MuJoCo's message; or a bad mapping, naming the line),
 *  LFD_E_CONFIG. */
LFD_MUJOCO_API lfd_status lfd_mujoco_env_create_from_file(const char* mjcf_path,
                                                          const char* mapping,
                                                          const lfd_config* cfg,
                                                          lfd_env** out);

/** Wraps a model and data the host owns. lfd never frees or reallocates
 *  them; both must outlive the env, and the host must not step `data`
 *  while an lfd call on the env runs. reset restores `data` to the model's
 *  initial state (plus the configured noise); step writes the mapped
 *  actuator controls and calls mj_step frame_skip times. Errors:
 *  LFD_E_INVALID_ARGUMENT, LFD_E_FORMAT (bad mapping), LFD_E_CONFIG. */
LFD_MUJOCO_API lfd_status lfd_mujoco_env_attach(struct mjModel_* model, struct mjData_* data,
                                                const char* mapping, const lfd_config* cfg,
                                                lfd_env** out);

/** Sets goal `name` of the mapping of an env made by lfd_mujoco_env_attach or
 *  lfd_mujoco_env_create_from_file (a `goal NAME ...` line; see "Goals and
 *  constants" in docs/envs/mujoco.md) to `n` values. The value holds from
 *  the next observation, reward and success test on, until set again; a
 *  `goal NAME uniform ...` goal is drawn anew at every reset, so set it
 *  after lfd_env_reset. When obs_out is not NULL it receives the current
 *  observation with the new goal (obs_dim floats). Not thread-safe with
 *  other calls on the same env: one running on another thread makes this
 *  call fail with LFD_E_BUSY. Errors: LFD_E_INVALID_HANDLE (env NULL,
 *  destroyed or not an env), LFD_E_UNSUPPORTED (an env of another kind, or
 *  `name` is a constant), LFD_E_INVALID_ARGUMENT (name or values NULL),
 *  LFD_E_NOT_FOUND (no goal of that name; the message lists the goals),
 *  LFD_E_DIMENSION (n differs from the goal's size), LFD_E_NUMERIC
 *  (NaN/Inf), LFD_E_BUSY. On error nothing changes. */
LFD_MUJOCO_API lfd_status lfd_mujoco_env_set_goal(lfd_env* env, const char* name,
                                                  const double* values, uint32_t n,
                                                  float* obs_out);

/** Records demonstrations from a loop the host runs itself: after each of
 *  the host's steps, the recorder reads the observation through the
 *  mapping, computes reward, termination and success, and appends the step
 *  to a dataset. */
typedef struct lfd_mujoco_recorder lfd_mujoco_recorder;

/** Creates a recorder over the host's model and data, writing to `ds`
 *  (whose obs/act dims must match the mapping). `cfg` may be NULL (option:
 *  horizon). The model, data and dataset must outlive the recorder. A
 *  dataset without fields or action bounds gets the mapping's (the
 *  actuators' ctrlrange), so learners keep their actions inside them.
 *  Errors: LFD_E_INVALID_ARGUMENT, LFD_E_INVALID_HANDLE (ds), LFD_E_FORMAT
 *  (mapping), LFD_E_DIMENSION (the dataset's sizes or action bounds differ
 *  from the mapping's), LFD_E_CONFIG. */
LFD_MUJOCO_API lfd_status lfd_mujoco_recorder_create(const struct mjModel_* model,
                                                     struct mjData_* data, const char* mapping,
                                                     const lfd_config* cfg, lfd_dataset* ds,
                                                     lfd_mujoco_recorder** out);

/** Begins an episode at the host's current state. Errors:
 *  LFD_E_INVALID_HANDLE, LFD_E_BUSY, LFD_E_STATE (an episode is open),
 *  LFD_E_NUMERIC (the host's state is not finite). */
LFD_MUJOCO_API lfd_status lfd_mujoco_recorder_begin(lfd_mujoco_recorder* rec,
                                                    int32_t quality_level);

/** Records one step: `act` (act_dim floats) is the action the host applied
 *  before the simulation step(s) it just took. Writes the reward and the
 *  end flags (may be NULL each); when the mapping's termination or the
 *  horizon ends the episode, it is closed in the dataset. Errors:
 *  LFD_E_INVALID_HANDLE, LFD_E_BUSY, LFD_E_STATE (no open episode),
 *  LFD_E_INVALID_ARGUMENT (act NULL), LFD_E_NUMERIC (NaN/Inf in act). */
LFD_MUJOCO_API lfd_status lfd_mujoco_recorder_step(lfd_mujoco_recorder* rec, const float* act,
                                                   float* reward_out, uint32_t* end_flags_out);

/** Ends the open episode with `end_flags` (for example LFD_END_TRUNCATED
 *  when the host stops early). Errors: LFD_E_INVALID_HANDLE, LFD_E_STATE. */
LFD_MUJOCO_API lfd_status lfd_mujoco_recorder_end(lfd_mujoco_recorder* rec,
                                                  uint32_t end_flags);

/** Sets goal `name` of the recorder's mapping to `n` values, as
 *  lfd_mujoco_env_set_goal does for an env: the host says which goal its
 *  own loop is pursuing (a `goal NAME uniform ...` goal keeps the centre of
 *  its box until set: the recorder never draws one). It holds from the next
 *  lfd_mujoco_recorder_begin or _step on. Errors: LFD_E_INVALID_HANDLE,
 *  LFD_E_BUSY, LFD_E_INVALID_ARGUMENT, LFD_E_NOT_FOUND, LFD_E_UNSUPPORTED
 *  (a constant), LFD_E_DIMENSION, LFD_E_NUMERIC; nothing changes on error. */
LFD_MUJOCO_API lfd_status lfd_mujoco_recorder_set_goal(lfd_mujoco_recorder* rec,
                                                       const char* name, const double* values,
                                                       uint32_t n);

/** Destroys a recorder (an open episode is discarded). NULL is a no-op.
 *  Errors: LFD_E_INVALID_HANDLE. */
LFD_MUJOCO_API lfd_status lfd_mujoco_recorder_destroy(lfd_mujoco_recorder* rec);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* LFD_LFD_MUJOCO_H_ */
