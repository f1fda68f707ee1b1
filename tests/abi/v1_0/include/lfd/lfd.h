/*
 * lfd.h -- the public C interface of lfd, a library for learning control
 * policies from imperfect demonstrations.
 *
 * This header is the specification of the library as a host sees it. It is
 * plain C99 (it also compiles as C++), uses only fixed-width integers, float,
 * double, size_t, UTF-8 NUL-terminated strings and POD structs whose first
 * field is `uint32_t struct_size`, and never exposes a C++ or third-party type.
 *
 * Conventions that hold for every call unless its comment says otherwise:
 *
 *  - Status. A call that can fail returns an lfd_status. LFD_OK is 0; every
 *    other value is an error. New status codes may be added in later versions;
 *    treat an unknown non-zero value as a generic failure.
 *  - Outputs. Outputs are written only on success. A failed call changes no
 *    handle and no file.
 *  - Errors. After a failure, lfd_last_error() returns a one-line message for
 *    the calling thread naming the argument and what was expected.
 *  - Handles. Every object is an opaque handle. Handles are checked against a
 *    registry (slot, generation and kind), never dereferenced: a NULL,
 *    destroyed, or wrong-kind handle gives LFD_E_INVALID_HANDLE, never a crash.
 *    lfd_*_destroy(NULL) is a no-op that returns LFD_OK.
 *  - Threads. A handle is used by one thread at a time; a second thread that
 *    calls into a handle already in use gets LFD_E_BUSY. The exception is
 *    lfd_policy_act and lfd_policy_act_batch, which many threads may call on
 *    one policy at once (but not concurrently with lfd_policy_destroy).
 *    Distinct handles may be used from distinct threads freely.
 *  - Ownership. Strings and arrays passed in are copied before the call
 *    returns unless stated otherwise; the caller keeps ownership.
 *  - Info structs. As with POSIX stat(), the three summary structs share their
 *    name with the call that fills them and have no typedef: write
 *    `struct lfd_env_info info = LFD_ENV_INFO_INIT; lfd_env_info(env, &info);`.
 *  - Output structs. A caller sets `struct_size = sizeof(struct)` (or uses the
 *    matching *_INIT macro) before passing an output struct; the library fills
 *    the fields its version knows and that fit.
 *  - Nothing in this library aborts, exits, or writes to stdout/stderr unless
 *    the host installs a log callback with lfd_set_log_callback.
 */
#ifndef LFD_LFD_H_
#define LFD_LFD_H_

#include <stddef.h>
#include <stdint.h>

#include "lfd/lfd_export.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------------------ */
/* Versions                                                                 */
/* ------------------------------------------------------------------------ */

#define LFD_VERSION_MAJOR 1 /* incompatible ABI changes bump this and the SONAME */
#define LFD_VERSION_MINOR 0 /* compatible additions */
#define LFD_VERSION_PATCH 0 /* fixes */
/* M * 10^6 + m * 10^3 + p */
#define LFD_VERSION_NUMBER \
  (LFD_VERSION_MAJOR * 1000000 + LFD_VERSION_MINOR * 1000 + LFD_VERSION_PATCH)
/* Version of the function table returned by lfd_get_api (append-only). */
#define LFD_ABI_VERSION 1

/** Version of the library actually loaded, as LFD_VERSION_NUMBER encodes it.
 *  A host compiled against this header should refuse a library whose major
 *  differs from LFD_VERSION_MAJOR or whose number is below LFD_VERSION_NUMBER.
 *  Thread-safe. Never fails. */
LFD_API uint32_t lfd_version(void);

/** Highest function-table version (see lfd_get_api) the loaded library
 *  serves. Thread-safe. Never fails. */
LFD_API uint32_t lfd_abi_version(void);

/* ------------------------------------------------------------------------ */
/* Status codes and errors                                                  */
/* ------------------------------------------------------------------------ */

typedef int32_t lfd_status;

#define LFD_OK 0                  /* success */
#define LFD_E_INVALID_ARGUMENT 1  /* an argument is NULL or out of range */
#define LFD_E_INVALID_HANDLE 2    /* NULL, destroyed or wrong-kind handle */
#define LFD_E_DIMENSION 3         /* an array has the wrong number of values */
#define LFD_E_NUMERIC 4           /* NaN or Inf in an input, or training diverged */
#define LFD_E_FORMAT 5            /* a file or buffer is corrupt or not an lfd file */
#define LFD_E_IO 6                /* a file could not be read or written */
#define LFD_E_CALLBACK 7          /* a host callback returned non-zero */
#define LFD_E_BUSY 8              /* the handle is in use by another thread */
#define LFD_E_CANCELLED 9         /* a progress callback asked to stop */
#define LFD_E_UNSUPPORTED 10      /* the operation does not apply to this object */
#define LFD_E_OUT_OF_MEMORY 11    /* an allocation failed */
#define LFD_E_STATE 12            /* calls made in the wrong order */
#define LFD_E_CONFIG 13           /* unknown config key or invalid value */
#define LFD_E_NOT_FOUND 14        /* a named thing (env, algorithm, file) does not exist */
#define LFD_E_INTERNAL 15         /* a bug in lfd; please report the message */

/** Stable upper-case name of a status ("LFD_E_FORMAT"); "LFD_E_UNKNOWN" for a
 *  value this version does not know. The string is static. Thread-safe. */
LFD_API const char* lfd_status_name(lfd_status status);

/** Message describing the last failure on the calling thread, or "" if the
 *  last call on this thread succeeded or none failed yet. The string is owned
 *  by the library and stays valid until the next lfd call on this thread.
 *  Thread-safe (thread-local). */
LFD_API const char* lfd_last_error(void);

/* ------------------------------------------------------------------------ */
/* Logging                                                                  */
/* ------------------------------------------------------------------------ */

#define LFD_LOG_ERROR 0
#define LFD_LOG_WARNING 1
#define LFD_LOG_INFO 2
#define LFD_LOG_DEBUG 3

/** Receives log lines. `message` is valid only during the call. */
typedef void (*lfd_log_fn)(int32_t level, const char* message, void* user);

/** Installs (or with fn = NULL removes) a process-wide log callback that
 *  receives messages up to `max_level`. Without one, lfd logs nothing.
 *  The callback may be called from any thread that calls into lfd.
 *  Returns LFD_E_INVALID_ARGUMENT for a level outside LFD_LOG_ERROR..DEBUG. */
LFD_API lfd_status lfd_set_log_callback(lfd_log_fn fn, int32_t max_level,
                                        void* user);

/* ------------------------------------------------------------------------ */
/* Handles                                                                  */
/* ------------------------------------------------------------------------ */

typedef struct lfd_config lfd_config;   /* key/value settings */
typedef struct lfd_dataset lfd_dataset; /* demonstrations */
typedef struct lfd_env lfd_env;         /* an environment */
typedef struct lfd_learner lfd_learner; /* a training algorithm and its state */
typedef struct lfd_policy lfd_policy;   /* a trained, self-contained policy */

/* ------------------------------------------------------------------------ */
/* Spaces and episode ends                                                  */
/* ------------------------------------------------------------------------ */

#define LFD_SPACE_BOX 0      /* continuous actions, act_dim floats */
#define LFD_SPACE_DISCRETE 1 /* one of n choices, passed as one float holding
                                the index 0..n-1 */

#define LFD_END_TERMINATED 0x1u  /* the episode reached a terminal state */
#define LFD_END_TRUNCATED 0x2u   /* the episode was cut (horizon, or failure) */
#define LFD_END_SUCCESS 0x4u     /* the task was solved */
#define LFD_END_SIM_FAILURE 0x8u /* the simulator failed (NaN, blow-up); the
                                    step is not a normal transition */

/* ------------------------------------------------------------------------ */
/* Configuration                                                            */
/* ------------------------------------------------------------------------ */

/** Creates an empty key/value configuration. Keys and values are UTF-8
 *  strings; values are parsed by the object that uses them, so an unknown
 *  key or a malformed value is reported when the config is used (by
 *  lfd_env_create, lfd_learner_create, ...), naming the key and the valid
 *  ones. Errors: LFD_E_INVALID_ARGUMENT (out is NULL), LFD_E_OUT_OF_MEMORY. */
LFD_API lfd_status lfd_config_create(lfd_config** out);

/** Sets `key` to `value`, replacing an earlier value. Keys are
 *  [a-z0-9_.]+, at most 64 bytes; values at most 4096 bytes.
 *  Errors: LFD_E_INVALID_HANDLE, LFD_E_INVALID_ARGUMENT (NULL or malformed
 *  key, NULL or overlong value). */
LFD_API lfd_status lfd_config_set(lfd_config* cfg, const char* key,
                                  const char* value);

/** Copies the value of `key` into `buf` (NUL-terminated) if it fits in
 *  `capacity` bytes, and its length (without NUL) into *length_out if that is
 *  not NULL. Errors: LFD_E_INVALID_HANDLE, LFD_E_NOT_FOUND (key not set),
 *  LFD_E_INVALID_ARGUMENT (buf too small: *length_out still receives the
 *  needed length). */
LFD_API lfd_status lfd_config_get(const lfd_config* cfg, const char* key,
                                  char* buf, size_t capacity,
                                  size_t* length_out);

/** Parses "key=value;key2=value2" (also accepts '&' or newlines between
 *  pairs) and sets each pair. All or nothing: on error no key is changed.
 *  Errors: LFD_E_INVALID_HANDLE, LFD_E_INVALID_ARGUMENT (syntax, naming the
 *  offending pair). */
LFD_API lfd_status lfd_config_parse(lfd_config* cfg, const char* text);

/** Destroys a configuration. NULL is a no-op. Objects created with it keep
 *  their own copy of what they read. Errors: LFD_E_INVALID_HANDLE, LFD_E_BUSY. */
LFD_API lfd_status lfd_config_destroy(lfd_config* cfg);

/* ------------------------------------------------------------------------ */
/* Datasets (demonstrations)                                                */
/* ------------------------------------------------------------------------ */

/** Summary of a dataset. */
struct lfd_dataset_info {
  uint32_t struct_size; /* sizeof(struct lfd_dataset_info), set by the caller */
  uint32_t obs_dim;     /* observation size */
  uint32_t act_dim;     /* action size (1 for a discrete space) */
  uint32_t action_kind; /* LFD_SPACE_BOX or LFD_SPACE_DISCRETE */
  uint32_t n_actions;   /* number of choices (discrete), 0 for box */
  uint32_t num_levels;  /* distinct quality levels present (see
                           lfd_dataset_level_info) */
  uint64_t episodes;    /* complete episodes */
  uint64_t steps;       /* transitions in complete episodes */
  uint32_t num_fields;  /* named observation fields */
  uint32_t open_episode; /* 1 if an episode is begun and not yet ended */
  double mean_return;   /* over all complete episodes; 0 if none */
  double success_rate;  /* fraction of episodes with LFD_END_SUCCESS */
};
#define LFD_DATASET_INFO_INIT {sizeof(struct lfd_dataset_info), 0, 0, 0, 0, 0, 0, 0, 0, 0, 0.0, 0.0}

/** Statistics of one quality level. */
typedef struct lfd_level_info {
  uint32_t struct_size; /* sizeof(lfd_level_info) */
  int32_t level;        /* quality level: 0 best, larger worse, -1 unknown */
  uint64_t episodes;    /* episodes at this level */
  uint64_t steps;       /* transitions at this level */
  double mean_return;   /* mean episode return */
  double std_return;    /* population standard deviation of the return */
  double success_rate;  /* fraction of successful episodes */
  double mean_length;   /* mean episode length in steps */
} lfd_level_info;
#define LFD_LEVEL_INFO_INIT {sizeof(lfd_level_info), 0, 0, 0, 0.0, 0.0, 0.0, 0.0}

/** One episode's summary. */
typedef struct lfd_episode_info {
  uint32_t struct_size;  /* sizeof(lfd_episode_info) */
  int32_t quality_level; /* as given to lfd_dataset_begin_episode */
  uint32_t steps;        /* number of actions; the episode has steps+1 observations */
  uint32_t end_flags;    /* LFD_END_* flags */
  double episode_return; /* sum of rewards */
} lfd_episode_info;
#define LFD_EPISODE_INFO_INIT {sizeof(lfd_episode_info), 0, 0, 0, 0.0}

/** Creates an empty dataset for a continuous (box) action space.
 *  Errors: LFD_E_INVALID_ARGUMENT (out NULL, obs_dim or act_dim 0 or above
 *  65536). */
LFD_API lfd_status lfd_dataset_create(uint32_t obs_dim, uint32_t act_dim,
                                      lfd_dataset** out);

/** Creates an empty dataset for a discrete action space with n_actions
 *  choices; each action is one float holding the index.
 *  Errors: LFD_E_INVALID_ARGUMENT (n_actions < 2 or above 65536). */
LFD_API lfd_status lfd_dataset_create_discrete(uint32_t obs_dim,
                                               uint32_t n_actions,
                                               lfd_dataset** out);

/** Names the observation values [offset, offset+size) `name` (for example
 *  "goal"); learners use fields to treat parts of the state differently.
 *  Fields may overlap; a name may be given once.
 *  Errors: LFD_E_INVALID_HANDLE, LFD_E_INVALID_ARGUMENT (bad name or
 *  duplicate), LFD_E_DIMENSION (range outside obs_dim). */
LFD_API lfd_status lfd_dataset_set_field(lfd_dataset* ds, const char* name,
                                         uint32_t offset, uint32_t size);

/** Sets a metadata key/value (task, generator, seed, ...), replacing an
 *  earlier value. Errors: LFD_E_INVALID_HANDLE, LFD_E_INVALID_ARGUMENT. */
LFD_API lfd_status lfd_dataset_set_metadata(lfd_dataset* ds, const char* key,
                                            const char* value);

/** Copies a metadata value like lfd_config_get. Errors: LFD_E_INVALID_HANDLE,
 *  LFD_E_NOT_FOUND, LFD_E_INVALID_ARGUMENT (buffer too small). */
LFD_API lfd_status lfd_dataset_get_metadata(const lfd_dataset* ds,
                                            const char* key, char* buf,
                                            size_t capacity,
                                            size_t* length_out);

/** Name, offset and size of the index-th named observation field (0 <=
 *  index < num_fields of lfd_dataset_info). name_out receives at most
 *  LFD_NAME_MAX bytes; any output may be NULL. Errors: LFD_E_INVALID_HANDLE,
 *  LFD_E_INVALID_ARGUMENT (index out of range). */
LFD_API lfd_status lfd_dataset_field(const lfd_dataset* ds, uint32_t index,
                                     char* name_out, uint32_t* offset_out,
                                     uint32_t* size_out);

/** Copies the index-th metadata key (keys in ascending byte order) like
 *  lfd_config_get; LFD_E_NOT_FOUND past the last key, so a host lists keys
 *  by counting up from 0 until it gets LFD_E_NOT_FOUND. */
LFD_API lfd_status lfd_dataset_metadata_key(const lfd_dataset* ds,
                                            uint32_t index, char* buf,
                                            size_t capacity, size_t* length_out);

/** Begins recording an episode of quality `quality_level` (0 = best, larger
 *  = worse, -1 = unknown). Errors: LFD_E_INVALID_HANDLE, LFD_E_STATE (an
 *  episode is already open), LFD_E_INVALID_ARGUMENT (level < -1 or > 1000). */
LFD_API lfd_status lfd_dataset_begin_episode(lfd_dataset* ds,
                                             int32_t quality_level);

/** Appends one transition: the observation `obs` (obs_dim values) seen
 *  before taking `act` (act_dim values; for a discrete space one float
 *  holding an integer index), and the reward received.
 *  Errors: LFD_E_INVALID_HANDLE, LFD_E_STATE (no open episode),
 *  LFD_E_INVALID_ARGUMENT (NULL array, discrete index out of range),
 *  LFD_E_NUMERIC (NaN/Inf anywhere). */
LFD_API lfd_status lfd_dataset_add_step(lfd_dataset* ds, const float* obs,
                                        const float* act, float reward);

/** Ends the open episode with its final observation (obs_dim values) and
 *  LFD_END_* flags. An episode with no step is refused.
 *  Errors: LFD_E_INVALID_HANDLE, LFD_E_STATE, LFD_E_NUMERIC,
 *  LFD_E_INVALID_ARGUMENT (unknown flag bits). */
LFD_API lfd_status lfd_dataset_end_episode(lfd_dataset* ds,
                                           const float* final_obs,
                                           uint32_t end_flags);

/** Drops the open episode, if any. Errors: LFD_E_INVALID_HANDLE. */
LFD_API lfd_status lfd_dataset_discard_episode(lfd_dataset* ds);

/** Appends every complete episode of `src` to `dst` (same spaces; fields and
 *  metadata of dst kept). Errors: LFD_E_INVALID_HANDLE, LFD_E_DIMENSION
 *  (spaces differ), LFD_E_STATE (dst has an open episode). */
LFD_API lfd_status lfd_dataset_append(lfd_dataset* dst, const lfd_dataset* src);

/** Writes the complete episodes to `path` (.lfdd) atomically: a temporary
 *  file in the same directory, fsync, rename, fsync of the directory. On
 *  failure the old file, if any, is untouched. An open episode is not saved.
 *  Datasets above 1.5 GiB are split into shards "path", "path.1", ...
 *  Errors: LFD_E_INVALID_HANDLE, LFD_E_INVALID_ARGUMENT, LFD_E_IO. */
LFD_API lfd_status lfd_dataset_save(const lfd_dataset* ds, const char* path);

/** Loads a dataset file (and its shards). The file is fully verified
 *  (envelope, checksum, FlatBuffers verifier, then meaning: dims, counts,
 *  finiteness); a bad file gives LFD_E_FORMAT and never crashes.
 *  Errors: LFD_E_INVALID_ARGUMENT, LFD_E_IO (cannot read), LFD_E_FORMAT. */
LFD_API lfd_status lfd_dataset_load(const char* path, lfd_dataset** out);

/** Like lfd_dataset_load, from `size` bytes at `bytes` (a whole .lfdd file
 *  image, single shard). The bytes are copied. */
LFD_API lfd_status lfd_dataset_load_memory(const void* bytes, size_t size,
                                           lfd_dataset** out);

/** Fills *out with the dataset summary. Errors: LFD_E_INVALID_HANDLE,
 *  LFD_E_INVALID_ARGUMENT (out NULL or struct_size too small). */
LFD_API lfd_status lfd_dataset_info(const lfd_dataset* ds,
                                    struct lfd_dataset_info* out);

/** Statistics of the index-th quality level (0 <= index < num_levels, levels
 *  sorted ascending with -1 first). Errors: LFD_E_INVALID_HANDLE,
 *  LFD_E_INVALID_ARGUMENT (index out of range, out NULL). */
LFD_API lfd_status lfd_dataset_level_info(const lfd_dataset* ds,
                                          uint32_t index, lfd_level_info* out);

/** Summary of the index-th complete episode. Errors: LFD_E_INVALID_HANDLE,
 *  LFD_E_INVALID_ARGUMENT (index out of range). */
LFD_API lfd_status lfd_dataset_episode_info(const lfd_dataset* ds,
                                            uint64_t index,
                                            lfd_episode_info* out);

/** Copies the index-th episode's data: obs_out receives (steps+1)*obs_dim
 *  floats, act_out steps*act_dim, reward_out steps; any may be NULL to skip.
 *  Sizes come from lfd_dataset_episode_info. Errors: LFD_E_INVALID_HANDLE,
 *  LFD_E_INVALID_ARGUMENT. */
LFD_API lfd_status lfd_dataset_episode_data(const lfd_dataset* ds,
                                            uint64_t index, float* obs_out,
                                            float* act_out, float* reward_out);

/** Destroys a dataset. NULL is a no-op. Errors: LFD_E_INVALID_HANDLE,
 *  LFD_E_BUSY. */
LFD_API lfd_status lfd_dataset_destroy(lfd_dataset* ds);

/* ------------------------------------------------------------------------ */
/* Environments                                                             */
/* ------------------------------------------------------------------------ */

#define LFD_NAME_MAX 128 /* bytes of a name buffer, NUL included */

/** Description of an environment. */
struct lfd_env_info {
  uint32_t struct_size;     /* sizeof(struct lfd_env_info) */
  uint32_t obs_dim;         /* observation size */
  uint32_t act_dim;         /* action size (1 for discrete) */
  uint32_t action_kind;     /* LFD_SPACE_BOX or LFD_SPACE_DISCRETE */
  uint32_t n_actions;       /* choices for discrete, 0 for box */
  uint32_t horizon;         /* step limit of an episode; 0 = none */
  uint32_t has_bounds;      /* 1 if box actions have finite bounds */
  uint32_t has_expert;      /* 1 if a scripted expert is built in */
  uint32_t state_dim;       /* size of get/set state; 0 if unsupported */
  uint32_t num_fields;      /* named observation fields */
  char name[LFD_NAME_MAX];  /* canonical spec, e.g. "builtin:point_reach" */
};
#define LFD_ENV_INFO_INIT {sizeof(struct lfd_env_info), 0, 0, 0, 0, 0, 0, 0, 0, 0, {0}}

/** A host environment, implemented by callbacks. Every callback returns 0 on
 *  success; any other value makes the lfd call that invoked it fail with
 *  LFD_E_CALLBACK. `user` is the pointer given to lfd_env_create_callbacks. */
typedef struct lfd_env_callbacks {
  uint32_t struct_size; /* sizeof(lfd_env_callbacks) */
  uint32_t obs_dim;     /* observation size, >= 1 */
  uint32_t act_dim;     /* box: action size >= 1; discrete: must be 1 */
  uint32_t action_kind; /* LFD_SPACE_BOX or LFD_SPACE_DISCRETE */
  uint32_t n_actions;   /* discrete: choices >= 2; box: 0 */
  uint32_t horizon;     /* lfd truncates episodes at this many steps; 0 = never */
  uint32_t state_dim;   /* doubles in get_state/set_state; 0 if not given */
  const float* action_low;  /* act_dim lower bounds, or NULL (unbounded) */
  const float* action_high; /* act_dim upper bounds, or NULL */
  const char* name;         /* shown in messages and info; may be NULL */
  /* Starts an episode from `seed` and writes obs_dim floats. */
  int32_t (*reset)(uint64_t seed, float* obs_out, void* user);
  /* Applies act_dim floats; writes the next observation, the reward, and
     LFD_END_* flags (0 while the episode goes on). */
  int32_t (*step)(const float* act, float* obs_out, float* reward_out,
                  uint32_t* end_flags_out, void* user);
  /* Optional (NULL): writes state_dim doubles describing the full state. */
  int32_t (*get_state)(double* state_out, void* user);
  /* Optional (NULL): restores a state from get_state and writes the
     observation of that state. */
  int32_t (*set_state)(const double* state, float* obs_out, void* user);
  /* Optional (NULL): called once when the env is destroyed. */
  void (*destroy)(void* user);
} lfd_env_callbacks;

/** Creates a built-in or adapter environment from a spec such as
 *  "builtin:point_reach", "builtin:mountain_car?actions=discrete&reward=sparse"
 *  or "mujoco:hopper". Keys after '?' and keys in `cfg` (may be NULL) set
 *  options; the spec's win. Errors: LFD_E_INVALID_ARGUMENT, LFD_E_NOT_FOUND
 *  (no such task, listing the known ones), LFD_E_CONFIG (unknown key or bad
 *  value, naming the valid keys), LFD_E_UNSUPPORTED (adapter library
 *  missing). */
LFD_API lfd_status lfd_env_create(const char* spec, const lfd_config* cfg,
                                  lfd_env** out);

/** Wraps a host simulator given by callbacks. The callback table is copied;
 *  `user` is passed back to each callback and must outlive the env.
 *  Errors: LFD_E_INVALID_ARGUMENT (missing reset/step, bad dims or bounds,
 *  naming the field). */
LFD_API lfd_status lfd_env_create_callbacks(const lfd_env_callbacks* cb,
                                            void* user, lfd_env** out);

/** Starts an episode from `seed` and writes obs_dim floats to obs_out.
 *  Errors: LFD_E_INVALID_HANDLE, LFD_E_BUSY, LFD_E_INVALID_ARGUMENT,
 *  LFD_E_CALLBACK, LFD_E_NUMERIC (the env produced NaN/Inf). */
LFD_API lfd_status lfd_env_reset(lfd_env* env, uint64_t seed, float* obs_out);

/** Takes one step with act_dim floats. Box actions outside the bounds are
 *  clipped. After an end flag is returned the env must be reset.
 *  Errors: LFD_E_INVALID_HANDLE, LFD_E_BUSY, LFD_E_STATE (not reset, or the
 *  episode has ended), LFD_E_NUMERIC (NaN/Inf action), LFD_E_INVALID_ARGUMENT
 *  (discrete index out of range), LFD_E_CALLBACK. */
LFD_API lfd_status lfd_env_step(lfd_env* env, const float* act, float* obs_out,
                                float* reward_out, uint32_t* end_flags_out);

/** Fills *out. Errors: LFD_E_INVALID_HANDLE, LFD_E_INVALID_ARGUMENT. */
LFD_API lfd_status lfd_env_info(const lfd_env* env, struct lfd_env_info* out);

/** Copies the box action bounds (act_dim floats each; +-INFINITY where
 *  unbounded). Errors: LFD_E_INVALID_HANDLE, LFD_E_UNSUPPORTED (discrete). */
LFD_API lfd_status lfd_env_action_bounds(const lfd_env* env, float* low_out,
                                         float* high_out);

/** Name, offset and size of the index-th named observation field.
 *  name_out receives at most LFD_NAME_MAX bytes. Errors:
 *  LFD_E_INVALID_HANDLE, LFD_E_INVALID_ARGUMENT (index out of range). */
LFD_API lfd_status lfd_env_field(const lfd_env* env, uint32_t index,
                                 char* name_out, uint32_t* offset_out,
                                 uint32_t* size_out);

/** The scripted expert's action for `obs` (noise-free). Errors:
 *  LFD_E_INVALID_HANDLE, LFD_E_UNSUPPORTED (no expert). */
LFD_API lfd_status lfd_env_expert_act(lfd_env* env, const float* obs,
                                      float* act_out);

/** Writes state_dim doubles. Errors: LFD_E_UNSUPPORTED (no state access),
 *  LFD_E_STATE (not reset), LFD_E_CALLBACK. */
LFD_API lfd_status lfd_env_get_state(lfd_env* env, double* state_out);

/** Restores a state and writes its observation. Errors: LFD_E_UNSUPPORTED,
 *  LFD_E_NUMERIC, LFD_E_CALLBACK. */
LFD_API lfd_status lfd_env_set_state(lfd_env* env, const double* state,
                                     float* obs_out);

/** Writes a comma-separated list of the built-in task specs (for example
 *  "builtin:point_reach,builtin:mountain_car,...") into buf like
 *  lfd_config_get. Errors: LFD_E_INVALID_ARGUMENT (buffer too small). */
LFD_API lfd_status lfd_env_list(char* buf, size_t capacity, size_t* length_out);

/** Destroys an env (calling the host's destroy callback). NULL is a no-op.
 *  Errors: LFD_E_INVALID_HANDLE, LFD_E_BUSY. */
LFD_API lfd_status lfd_env_destroy(lfd_env* env);

/* ------------------------------------------------------------------------ */
/* Progress                                                                 */
/* ------------------------------------------------------------------------ */

/** Progress of a long call, passed to an lfd_progress_fn. */
typedef struct lfd_progress {
  uint32_t struct_size; /* sizeof(lfd_progress) */
  uint32_t reserved;    /* 0 */
  uint64_t done;        /* units done (gradient steps, env steps, episodes) */
  uint64_t total;       /* units planned; 0 if unknown */
  double elapsed_seconds; /* wall time since the call began */
  double loss;          /* latest training loss, NaN if none */
  double value;         /* latest validation loss or return, NaN if none */
  const char* phase;    /* short static label: "train", "record", "eval" */
} lfd_progress;

/** Called periodically during long calls on the calling thread. Return 0 to
 *  continue, non-zero to stop: the call then returns LFD_E_CANCELLED after
 *  leaving its handle in a consistent state. */
typedef int32_t (*lfd_progress_fn)(const lfd_progress* progress, void* user);

/* ------------------------------------------------------------------------ */
/* Recording demonstrations                                                 */
/* ------------------------------------------------------------------------ */

/** Options of lfd_record. */
typedef struct lfd_record_options {
  uint32_t struct_size;   /* sizeof(lfd_record_options) */
  uint32_t episodes;      /* episodes to record (kept, if only_successful) */
  uint64_t seed;          /* episode i is reset with seed + i */
  int32_t quality_level;  /* level stored with each episode */
  uint32_t only_successful; /* 1: discard episodes without LFD_END_SUCCESS */
  float noise;            /* box: Gaussian noise std as a fraction of half
                             the action range (or absolute if unbounded);
                             discrete: probability of a uniform random choice */
  uint32_t max_attempts;  /* with only_successful, give up after this many
                             episodes (0 = 100 * episodes) */
} lfd_record_options;
#define LFD_RECORD_OPTIONS_INIT {sizeof(lfd_record_options), 10, 0, 0, 0, 0.0f, 0}

/** Rolls out `policy` (or, if NULL, the env's scripted expert) with noise,
 *  appending the episodes to `ds`. The dataset must match the env's spaces;
 *  its fields are set from the env's if it has none. On error or
 *  cancellation the episodes recorded so far stay in ds.
 *  Errors: LFD_E_INVALID_HANDLE, LFD_E_DIMENSION, LFD_E_UNSUPPORTED (no
 *  expert), LFD_E_STATE (ds has an open episode), LFD_E_CALLBACK,
 *  LFD_E_CANCELLED, LFD_E_NOT_FOUND (only_successful and too few successes). */
LFD_API lfd_status lfd_record(lfd_env* env, const lfd_policy* policy,
                              const lfd_record_options* options,
                              lfd_dataset* ds, lfd_progress_fn cb, void* user);

/* ------------------------------------------------------------------------ */
/* Learners                                                                 */
/* ------------------------------------------------------------------------ */

/** What one iteration did. */
typedef struct lfd_train_report {
  uint32_t struct_size; /* sizeof(lfd_train_report) */
  uint32_t finished;    /* 1 once the learner has nothing more to do (early
                           stopping, budget reached) */
  uint64_t iteration;   /* iterations done so far */
  uint64_t steps;       /* gradient steps (offline) or env steps (online) so far */
  double loss;          /* training loss of the iteration, NaN if none */
  double validation_loss; /* validation loss, NaN if none */
  double train_return;  /* mean return of training episodes, NaN if none */
  double elapsed_seconds; /* wall time spent in the learner so far */
} lfd_train_report;
#define LFD_TRAIN_REPORT_INIT {sizeof(lfd_train_report), 0, 0, 0, 0.0, 0.0, 0.0, 0.0}

/** Creates a learner for `algorithm` ("bc", ...; lfd_learner_list names
 *  them) with settings from cfg (may be NULL). Keys are documented in
 *  docs/learners/<algorithm>.md. Errors: LFD_E_INVALID_ARGUMENT,
 *  LFD_E_NOT_FOUND (unknown algorithm, listing the known ones), LFD_E_CONFIG
 *  (unknown key, naming the valid ones; bad value, naming the range). */
LFD_API lfd_status lfd_learner_create(const char* algorithm,
                                      const lfd_config* cfg,
                                      lfd_learner** out);

/** Writes a comma-separated list of the registered algorithms into buf
 *  (like lfd_config_get). Errors: LFD_E_INVALID_ARGUMENT. */
LFD_API lfd_status lfd_learner_list(char* buf, size_t capacity,
                                    size_t* length_out);

/** Copies the complete episodes of `ds` into the learner. May be called
 *  several times before training starts; spaces must agree.
 *  Errors: LFD_E_INVALID_HANDLE, LFD_E_DIMENSION, LFD_E_STATE (training has
 *  started), LFD_E_INVALID_ARGUMENT (empty dataset). */
LFD_API lfd_status lfd_learner_add_demonstrations(lfd_learner* learner,
                                                  const lfd_dataset* ds);

/** Gives an online learner its environment (not owned; env = NULL detaches
 *  it). The env is looked up again at every training call, so destroying it
 *  early gives LFD_E_INVALID_HANDLE there, never a crash. Offline learners
 *  accept an env and do not need one. Errors: LFD_E_INVALID_HANDLE,
 *  LFD_E_DIMENSION (env and demonstrations disagree). */
LFD_API lfd_status lfd_learner_set_env(lfd_learner* learner, lfd_env* env);

/** Trains until `budget` more units (gradient steps offline, env steps
 *  online; 0 = the learner's configured default) are done or the learner
 *  finishes. cb (may be NULL) is called about every 100 ms of work.
 *  Errors: LFD_E_INVALID_HANDLE, LFD_E_BUSY, LFD_E_STATE (no
 *  demonstrations / env), LFD_E_CANCELLED, LFD_E_NUMERIC (diverged: the
 *  learner is rolled back to its last finite state), LFD_E_CALLBACK. */
LFD_API lfd_status lfd_learner_train(lfd_learner* learner, uint64_t budget,
                                     lfd_progress_fn cb, void* user);

/** Runs one iteration (an epoch offline, a rollout-and-update online) and
 *  reports it; for hosts that train inside their frame loop.
 *  Errors: as lfd_learner_train. */
LFD_API lfd_status lfd_learner_iterate(lfd_learner* learner,
                                       lfd_train_report* out);

/** Creates a self-contained policy from the learner's current (best)
 *  networks. Errors: LFD_E_INVALID_HANDLE, LFD_E_STATE (not trained). */
LFD_API lfd_status lfd_learner_export_policy(const lfd_learner* learner,
                                             lfd_policy** out);

/** Writes the learner's full state (config, data, networks, optimizer, RNG)
 *  to an .lfdc checkpoint, atomically. Loading it and training on gives the
 *  same result bit for bit as never stopping. Errors: LFD_E_INVALID_HANDLE,
 *  LFD_E_IO. */
LFD_API lfd_status lfd_learner_save_checkpoint(const lfd_learner* learner,
                                               const char* path);

/** Recreates a learner from a checkpoint. The env, if any, must be set again.
 *  Errors: LFD_E_IO, LFD_E_FORMAT, LFD_E_NOT_FOUND (algorithm not in this
 *  build). */
LFD_API lfd_status lfd_learner_load_checkpoint(const char* path,
                                               lfd_learner** out);

/** Destroys a learner. NULL is a no-op. Errors: LFD_E_INVALID_HANDLE,
 *  LFD_E_BUSY. */
LFD_API lfd_status lfd_learner_destroy(lfd_learner* learner);

/* ------------------------------------------------------------------------ */
/* Policies                                                                 */
/* ------------------------------------------------------------------------ */

#define LFD_ACT_MEAN 0      /* deterministic network output (clipped to bounds) */
#define LFD_ACT_ARGMAX 1    /* index of the largest logit */
#define LFD_ACT_PROCEDURE 2 /* a named procedure (e.g. value-guided shooting) */

/** Description of a policy. */
struct lfd_policy_info {
  uint32_t struct_size;  /* sizeof(struct lfd_policy_info) */
  uint32_t obs_dim;      /* observation size */
  uint32_t act_dim;      /* action size (1 for discrete) */
  uint32_t action_kind;  /* LFD_SPACE_BOX or LFD_SPACE_DISCRETE */
  uint32_t n_actions;    /* choices for discrete, 0 for box */
  uint32_t act_kind;     /* LFD_ACT_* */
  uint32_t num_networks; /* networks in the snapshot */
  uint32_t reserved;     /* 0 */
  uint64_t num_parameters; /* total weights and biases */
  char algorithm[LFD_NAME_MAX]; /* learner that made it, e.g. "bc" */
};
#define LFD_POLICY_INFO_INIT {sizeof(struct lfd_policy_info), 0, 0, 0, 0, 0, 0, 0, 0, {0}}

/** Loads a policy snapshot (.lfdp), fully verified like datasets.
 *  Errors: LFD_E_INVALID_ARGUMENT, LFD_E_IO, LFD_E_FORMAT. */
LFD_API lfd_status lfd_policy_load(const char* path, lfd_policy** out);

/** Loads a policy from a whole .lfdp image in memory (copied). */
LFD_API lfd_status lfd_policy_load_memory(const void* bytes, size_t size,
                                          lfd_policy** out);

/** Saves the policy to `path` atomically. Errors: LFD_E_INVALID_HANDLE,
 *  LFD_E_IO. */
LFD_API lfd_status lfd_policy_save(const lfd_policy* policy, const char* path);

/** Serializes the policy into buf (a whole .lfdp image) if it fits in
 *  capacity bytes; *size_out receives the needed size either way.
 *  Errors: LFD_E_INVALID_HANDLE, LFD_E_INVALID_ARGUMENT (too small). */
LFD_API lfd_status lfd_policy_save_memory(const lfd_policy* policy, void* buf,
                                          size_t capacity, size_t* size_out);

/** Deterministic action for one observation (obs_dim floats in, act_dim
 *  floats out). Does not allocate after the first call on a thread.
 *  Thread-safe on one policy. Errors: LFD_E_INVALID_HANDLE,
 *  LFD_E_INVALID_ARGUMENT (NULL), LFD_E_NUMERIC (NaN/Inf in obs). */
LFD_API lfd_status lfd_policy_act(const lfd_policy* policy, const float* obs,
                                  float* act_out);

/** Actions for n observations stored row after row (n*obs_dim floats in,
 *  n*act_dim out). Thread-safe on one policy. Errors: as lfd_policy_act. */
LFD_API lfd_status lfd_policy_act_batch(const lfd_policy* policy, uint32_t n,
                                        const float* obs, float* act_out);

/** Fills *out. Errors: LFD_E_INVALID_HANDLE, LFD_E_INVALID_ARGUMENT. */
LFD_API lfd_status lfd_policy_info(const lfd_policy* policy,
                                   struct lfd_policy_info* out);

/** Copies a metadata value of the snapshot (e.g. "config", "dataset_digest",
 *  "sdk_version") like lfd_config_get. Errors: LFD_E_INVALID_HANDLE,
 *  LFD_E_NOT_FOUND, LFD_E_INVALID_ARGUMENT. */
LFD_API lfd_status lfd_policy_get_metadata(const lfd_policy* policy,
                                           const char* key, char* buf,
                                           size_t capacity, size_t* length_out);

/** Copies the index-th metadata key of the snapshot (ascending order) like
 *  lfd_config_get; LFD_E_NOT_FOUND past the last key. */
LFD_API lfd_status lfd_policy_metadata_key(const lfd_policy* policy,
                                           uint32_t index, char* buf,
                                           size_t capacity, size_t* length_out);

/** Destroys a policy. NULL is a no-op. Must not race with lfd_policy_act.
 *  Errors: LFD_E_INVALID_HANDLE, LFD_E_BUSY (an act call is running). */
LFD_API lfd_status lfd_policy_destroy(lfd_policy* policy);

/* ------------------------------------------------------------------------ */
/* Evaluation                                                               */
/* ------------------------------------------------------------------------ */

/** Result of lfd_evaluate. */
typedef struct lfd_eval_result {
  uint32_t struct_size; /* sizeof(lfd_eval_result) */
  uint32_t episodes;    /* episodes run */
  double mean_return;   /* mean undiscounted return */
  double std_return;    /* population standard deviation of the return */
  double success_rate;  /* fraction of episodes ending with LFD_END_SUCCESS */
  double mean_length;   /* mean episode length */
} lfd_eval_result;
#define LFD_EVAL_RESULT_INIT {sizeof(lfd_eval_result), 0, 0.0, 0.0, 0.0, 0.0}

/** Runs `episodes` deterministic episodes of `policy` in `env`, episode i
 *  reset with seed + i, each until an end flag or the env's horizon (10000
 *  steps if the env has none). Errors: LFD_E_INVALID_HANDLE, LFD_E_BUSY,
 *  LFD_E_DIMENSION (policy and env disagree, naming both sizes),
 *  LFD_E_INVALID_ARGUMENT (episodes 0), LFD_E_CALLBACK. */
LFD_API lfd_status lfd_evaluate(const lfd_policy* policy, lfd_env* env,
                                uint32_t episodes, uint64_t seed,
                                lfd_eval_result* out);

/** lfd_evaluate with a progress callback (phase "eval", units episodes). */
LFD_API lfd_status lfd_evaluate_with_progress(const lfd_policy* policy,
                                              lfd_env* env, uint32_t episodes,
                                              uint64_t seed,
                                              lfd_eval_result* out,
                                              lfd_progress_fn cb, void* user);

/* ------------------------------------------------------------------------ */
/* Function table for dlopen hosts                                          */
/* ------------------------------------------------------------------------ */

/** Every public call, in a fixed order. Append-only: a later version only
 *  adds members at the end, so a host compiled against version N may use
 *  the first N-version members of a table from any later library. */
typedef struct lfd_api {
  uint32_t struct_size; /* sizeof the table the library filled */
  uint32_t abi_version; /* version of this table */
  uint32_t (*version)(void);
  uint32_t (*abi_version_fn)(void);
  const char* (*status_name)(lfd_status);
  const char* (*last_error)(void);
  lfd_status (*set_log_callback)(lfd_log_fn, int32_t, void*);
  lfd_status (*config_create)(lfd_config**);
  lfd_status (*config_set)(lfd_config*, const char*, const char*);
  lfd_status (*config_get)(const lfd_config*, const char*, char*, size_t, size_t*);
  lfd_status (*config_parse)(lfd_config*, const char*);
  lfd_status (*config_destroy)(lfd_config*);
  lfd_status (*dataset_create)(uint32_t, uint32_t, lfd_dataset**);
  lfd_status (*dataset_create_discrete)(uint32_t, uint32_t, lfd_dataset**);
  lfd_status (*dataset_set_field)(lfd_dataset*, const char*, uint32_t, uint32_t);
  lfd_status (*dataset_set_metadata)(lfd_dataset*, const char*, const char*);
  lfd_status (*dataset_get_metadata)(const lfd_dataset*, const char*, char*, size_t, size_t*);
  lfd_status (*dataset_begin_episode)(lfd_dataset*, int32_t);
  lfd_status (*dataset_add_step)(lfd_dataset*, const float*, const float*, float);
  lfd_status (*dataset_end_episode)(lfd_dataset*, const float*, uint32_t);
  lfd_status (*dataset_discard_episode)(lfd_dataset*);
  lfd_status (*dataset_append)(lfd_dataset*, const lfd_dataset*);
  lfd_status (*dataset_save)(const lfd_dataset*, const char*);
  lfd_status (*dataset_load)(const char*, lfd_dataset**);
  lfd_status (*dataset_load_memory)(const void*, size_t, lfd_dataset**);
  lfd_status (*dataset_info)(const lfd_dataset*, struct lfd_dataset_info*);
  lfd_status (*dataset_level_info)(const lfd_dataset*, uint32_t, lfd_level_info*);
  lfd_status (*dataset_episode_info)(const lfd_dataset*, uint64_t, lfd_episode_info*);
  lfd_status (*dataset_episode_data)(const lfd_dataset*, uint64_t, float*, float*, float*);
  lfd_status (*dataset_destroy)(lfd_dataset*);
  lfd_status (*env_create)(const char*, const lfd_config*, lfd_env**);
  lfd_status (*env_create_callbacks)(const lfd_env_callbacks*, void*, lfd_env**);
  lfd_status (*env_reset)(lfd_env*, uint64_t, float*);
  lfd_status (*env_step)(lfd_env*, const float*, float*, float*, uint32_t*);
  lfd_status (*env_info)(const lfd_env*, struct lfd_env_info*);
  lfd_status (*env_action_bounds)(const lfd_env*, float*, float*);
  lfd_status (*env_field)(const lfd_env*, uint32_t, char*, uint32_t*, uint32_t*);
  lfd_status (*env_expert_act)(lfd_env*, const float*, float*);
  lfd_status (*env_get_state)(lfd_env*, double*);
  lfd_status (*env_set_state)(lfd_env*, const double*, float*);
  lfd_status (*env_destroy)(lfd_env*);
  lfd_status (*record)(lfd_env*, const lfd_policy*, const lfd_record_options*, lfd_dataset*, lfd_progress_fn, void*);
  lfd_status (*learner_create)(const char*, const lfd_config*, lfd_learner**);
  lfd_status (*learner_list)(char*, size_t, size_t*);
  lfd_status (*learner_add_demonstrations)(lfd_learner*, const lfd_dataset*);
  lfd_status (*learner_set_env)(lfd_learner*, lfd_env*);
  lfd_status (*learner_train)(lfd_learner*, uint64_t, lfd_progress_fn, void*);
  lfd_status (*learner_iterate)(lfd_learner*, lfd_train_report*);
  lfd_status (*learner_export_policy)(const lfd_learner*, lfd_policy**);
  lfd_status (*learner_save_checkpoint)(const lfd_learner*, const char*);
  lfd_status (*learner_load_checkpoint)(const char*, lfd_learner**);
  lfd_status (*learner_destroy)(lfd_learner*);
  lfd_status (*policy_load)(const char*, lfd_policy**);
  lfd_status (*policy_load_memory)(const void*, size_t, lfd_policy**);
  lfd_status (*policy_save)(const lfd_policy*, const char*);
  lfd_status (*policy_save_memory)(const lfd_policy*, void*, size_t, size_t*);
  lfd_status (*policy_act)(const lfd_policy*, const float*, float*);
  lfd_status (*policy_act_batch)(const lfd_policy*, uint32_t, const float*, float*);
  lfd_status (*policy_info)(const lfd_policy*, struct lfd_policy_info*);
  lfd_status (*policy_get_metadata)(const lfd_policy*, const char*, char*, size_t, size_t*);
  lfd_status (*policy_destroy)(lfd_policy*);
  lfd_status (*evaluate)(const lfd_policy*, lfd_env*, uint32_t, uint64_t, lfd_eval_result*);
  lfd_status (*evaluate_with_progress)(const lfd_policy*, lfd_env*, uint32_t, uint64_t, lfd_eval_result*, lfd_progress_fn, void*);
  lfd_status (*dataset_field)(const lfd_dataset*, uint32_t, char*, uint32_t*, uint32_t*);
  lfd_status (*dataset_metadata_key)(const lfd_dataset*, uint32_t, char*, size_t, size_t*);
  lfd_status (*env_list)(char*, size_t, size_t*);
  lfd_status (*policy_metadata_key)(const lfd_policy*, uint32_t, char*, size_t, size_t*);
  /* ---- end of version 1 ---- */
} lfd_api;

/** Returns the function table of version `abi_version` (1 ..
 *  lfd_abi_version()), or NULL for a version this library does not serve.
 *  The table is static and valid for the life of the library.
 *  Thread-safe. The only symbol a dlopen host needs. */
LFD_API const lfd_api* lfd_get_api(uint32_t abi_version);

/** Signature of lfd_get_api, for dlsym. */
typedef const lfd_api* (*lfd_get_api_fn)(uint32_t abi_version);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* LFD_LFD_H_ */
