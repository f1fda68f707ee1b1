/*
 * lfd_bullet.h -- the Bullet 3.24 adapter (liblfd_bullet.so).
 *
 * Tasks are also reachable without this header through
 * lfd_env_create("bullet:<task>?key=value", ...). This header is for hosts
 * that link the adapter, in particular to attach lfd to a dynamics world
 * they own. Bullet reports nothing on NaN or blow-up: the adapter checks
 * every body after every step and ends the episode with
 * LFD_END_TRUNCATED | LFD_END_SIM_FAILURE. Which Bullet build (float or
 * double) the adapter uses, and why, is in docs/envs/bullet.md.
 *
 * Errors are reported like the core's: an lfd_status, and a message for
 * lfd_last_error(). Nothing here aborts, exits or prints.
 */
#ifndef LFD_LFD_BULLET_H_
#define LFD_LFD_BULLET_H_

#include "lfd/lfd.h"

#if defined(__GNUC__) || defined(__clang__)
#define LFD_BULLET_API __attribute__((visibility("default")))
#else
#define LFD_BULLET_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

/** Creates a task of the suite ("cartpole", "cartpole_swingup", "reacher",
 *  "push"); the same as lfd_env_create("bullet:<task>", cfg, out). */
LFD_BULLET_API lfd_status lfd_bullet_env_create(const char* task, const lfd_config* cfg,
                                                lfd_env** out);

/** Wraps a dynamics world the host owns (a btDiscreteDynamicsWorld* or
 *  btMultiBodyDynamicsWorld*, passed as void* so that C hosts can hold it).
 *  The mapping text (grammar in docs/envs/bullet.md, "Bullet mapping") names
 *  the bodies that form the observation, how the action drives them, the
 *  reward, termination and success terms, the goals, and the noise added to
 *  the start state at each reset (drawn from the reset seed: the same seed
 *  gives the same start). lfd never deletes or re-creates anything in the
 *  world; the world must outlive the env. `cfg` may be NULL (options:
 *  horizon, max_position, max_velocity). Errors: LFD_E_INVALID_ARGUMENT
 *  (world, mapping or out NULL; a world of another kind), LFD_E_FORMAT (bad
 *  mapping, naming the line), LFD_E_CONFIG. */
LFD_BULLET_API lfd_status lfd_bullet_env_attach(void* world, const char* mapping,
                                                const lfd_config* cfg, lfd_env** out);

/** Sets goal `name` of an attached env's mapping (a `goal NAME ...` line) to
 *  `n` values. The value holds from the next observation, reward and
 *  success test on, until set again; a `goal NAME uniform ...` goal is drawn
 *  anew at every reset, so set it after lfd_env_reset. When obs_out is not
 *  NULL it receives the current observation with the new goal (obs_dim
 *  floats). A call on the same env running on another thread makes this one
 *  fail with LFD_E_BUSY. Errors: LFD_E_INVALID_HANDLE (env NULL, destroyed or
 *  not an env), LFD_E_UNSUPPORTED (not an attached env, or `name` is a
 *  `const`), LFD_E_INVALID_ARGUMENT (name or values NULL), LFD_E_NOT_FOUND
 *  (no goal of that name; the message lists the goals), LFD_E_DIMENSION (n
 *  differs from the goal's size), LFD_E_NUMERIC (NaN/Inf), LFD_E_BUSY. On
 *  error nothing changes. */
LFD_BULLET_API lfd_status lfd_bullet_env_set_goal(lfd_env* env, const char* name,
                                                  const double* values, uint32_t n,
                                                  float* obs_out);

/** Records demonstrations from a loop the host runs itself on its own world:
 *  the host applies its action to its bodies and calls stepSimulation as it
 *  always does; after each of its steps the recorder reads the observation
 *  through the mapping, computes reward, termination and success, and
 *  appends the transition to a dataset. The recorder never steps, drives
 *  or wakes anything (the mapping's timestep, substeps, action scales and
 *  reset_noise lines are not used by it). The same mapping text serves the
 *  recorder and lfd_bullet_env_attach, so a policy trained on the recorded
 *  episodes runs on the attached env. A recorder handle is used by one
 *  thread at a time (LFD_E_BUSY otherwise). */
typedef struct lfd_bullet_recorder lfd_bullet_recorder;

/** Creates a recorder over the host's world (as lfd_bullet_env_attach takes
 *  it), writing to `ds`, whose obs_dim and act_dim must be the mapping's. A
 *  dataset without fields gets the mapping's field names; one without action
 *  bounds gets the mapping's [-1, 1] (so learners keep their actions inside
 *  them, bc's squash=tanh included). `cfg` may be NULL (options: horizon,
 *  default the mapping's; max_position, max_velocity: a body beyond them is
 *  a simulation failure). The world and the dataset must outlive the
 *  recorder. Errors: LFD_E_INVALID_ARGUMENT (world, mapping or out NULL; a
 *  world of another kind), LFD_E_INVALID_HANDLE (ds), LFD_E_FORMAT (mapping),
 *  LFD_E_DIMENSION (the dataset's sizes differ from the mapping's, it is
 *  discrete, or its action bounds are not [-1, 1]), LFD_E_CONFIG. */
LFD_BULLET_API lfd_status lfd_bullet_recorder_create(void* world, const char* mapping,
                                                     const lfd_config* cfg, lfd_dataset* ds,
                                                     lfd_bullet_recorder** out);

/** Begins an episode at the world's current state (the held-success streak
 *  restarts). Errors: LFD_E_INVALID_HANDLE, LFD_E_BUSY, LFD_E_STATE (an
 *  episode is open), LFD_E_NUMERIC (a body is not finite or beyond the
 *  bounds). */
LFD_BULLET_API lfd_status lfd_bullet_recorder_begin(lfd_bullet_recorder* rec,
                                                    int32_t quality_level);

/** Records one step: `act` (act_dim floats, in [-1, 1] as the mapping's
 *  action lines scale them) is the action the host applied before the
 *  stepSimulation call(s) it just made. Writes the reward and the end flags
 *  (each may be NULL). When the mapping's termination, its success (held
 *  success_hold steps) or the horizon ends the episode, it is closed in the
 *  dataset; a body that went non-finite or beyond the bounds closes it as
 *  LFD_END_TRUNCATED | LFD_END_SIM_FAILURE without recording that
 *  transition. Errors: LFD_E_INVALID_HANDLE, LFD_E_BUSY, LFD_E_STATE (no open
 *  episode: call lfd_bullet_recorder_begin first), LFD_E_INVALID_ARGUMENT
 *  (act NULL), LFD_E_NUMERIC (NaN/Inf in act); on error nothing is
 *  recorded and the episode stays open. */
LFD_BULLET_API lfd_status lfd_bullet_recorder_step(lfd_bullet_recorder* rec, const float* act,
                                                   float* reward_out, uint32_t* end_flags_out);

/** Ends the open episode with `end_flags` (for example LFD_END_TRUNCATED
 *  when the host stops early). Errors: LFD_E_INVALID_HANDLE, LFD_E_BUSY,
 *  LFD_E_STATE (no open episode), LFD_E_INVALID_ARGUMENT (unknown flag
 *  bits). */
LFD_BULLET_API lfd_status lfd_bullet_recorder_end(lfd_bullet_recorder* rec,
                                                  uint32_t end_flags);

/** Sets goal `name` of the recorder's mapping to `n` values: the goal the
 *  host's own loop pursues (the recorder never draws one: a `goal NAME
 *  uniform ...` goal keeps the centre of its box until set). It holds from
 *  the next lfd_bullet_recorder_begin or _step on. Errors:
 *  LFD_E_INVALID_HANDLE, LFD_E_BUSY, LFD_E_INVALID_ARGUMENT (name or values
 *  NULL), LFD_E_NOT_FOUND (no such goal), LFD_E_UNSUPPORTED (a `const`),
 *  LFD_E_DIMENSION (n differs from the goal's size), LFD_E_NUMERIC; nothing
 *  changes on error. */
LFD_BULLET_API lfd_status lfd_bullet_recorder_set_goal(lfd_bullet_recorder* rec,
                                                       const char* name, const double* values,
                                                       uint32_t n);

/** Destroys a recorder (an open episode is discarded from the dataset).
 *  NULL is a no-op. Errors: LFD_E_INVALID_HANDLE (destroyed or not a Bullet
 *  recorder), LFD_E_BUSY. */
LFD_BULLET_API lfd_status lfd_bullet_recorder_destroy(lfd_bullet_recorder* rec);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* LFD_LFD_BULLET_H_ */
