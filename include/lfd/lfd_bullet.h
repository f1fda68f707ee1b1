/*
 * lfd_bullet.h -- the Bullet 3.24 adapter (liblfd_bullet.so).
 *
 * Tasks are also reachable without this header through
 * lfd_env_create("bullet:<task>?key=value", ...). This header is for hosts
 * that link the adapter, in particular to attach lfd to a dynamics world
 * they own. Bullet reports nothing on NaN or blow-up: the adapter checks
 * every body after every step and ends the episode with
 * LFD_END_TRUNCATED | LFD_END_SIM_FAILURE. Which Bullet build (float or
 * double) the adapter uses, and why, is in docs/envs.md.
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
 *  The mapping text (grammar in docs/envs.md, "Bullet mapping") names the
 *  bodies that form the observation, how the action drives them, and the
 *  reward, termination and success terms. lfd never deletes or re-creates
 *  anything in the world; the world must outlive the env. Errors:
 *  LFD_E_INVALID_ARGUMENT, LFD_E_FORMAT (bad mapping, naming the line),
 *  LFD_E_CONFIG. */
LFD_BULLET_API lfd_status lfd_bullet_env_attach(void* world, const char* mapping,
                                                const lfd_config* cfg, lfd_env** out);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* LFD_LFD_BULLET_H_ */
