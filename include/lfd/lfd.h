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
 *    other value is an error except LFD_LIST_END (see Lists). New status codes
 *    may be added in later versions; treat an unknown non-zero value as a
 *    generic failure.
 *  - Outputs. Outputs are written only on success. A failed call changes no
 *    handle and no file.
 *  - Errors. After a failure, lfd_last_error() returns a one-line message for
 *    the calling thread naming the argument and what was expected. It stays
 *    valid until the thread's next lfd call; after a successful call it is ""
 *    (also when calls made from inside that call's host callbacks failed).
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
 *    matching *_INIT macro) before passing an output struct. Structs grow only
 *    by appending fields: the library accepts any struct_size from the
 *    struct's 1.0 size up, writes min(struct_size, its own sizeof) bytes,
 *    leaves the caller's bytes past that untouched, and sets struct_size to
 *    the bytes it wrote (less than the caller's when the library is older
 *    than the header the caller was built with).
 *  - Options structs (input). Fill one with its *_INIT macro, or, from a
 *    language without C macros, with lfd_*_options_init(&o, sizeof o), which
 *    writes the defaults. Fields appended by later versions are read only
 *    when struct_size covers them; the others take their defaults.
 *  - Strings and bytes out (since 1.2). A call that copies out a string takes
 *    (buf, capacity, length_out): when the value and its NUL fit in capacity
 *    bytes it is copied NUL-terminated; otherwise the call returns
 *    LFD_E_BUFFER_TOO_SMALL and writes nothing into buf. Either way
 *    *length_out (when not NULL) receives the length without the NUL. buf =
 *    NULL with capacity 0 asks for the length only and returns LFD_OK. Calls
 *    from 1.0 and 1.1 answer a small buffer with LFD_E_INVALID_ARGUMENT
 *    instead (each says so) and keep doing so.
 *  - Lists (since 1.2). Every list is read one item at a time by index with a
 *    call named lfd_*_at: items 0 .. count-1 give LFD_OK, and an index at or
 *    past the end gives LFD_LIST_END, a normal outcome rather than an error:
 *      for (uint32_t i = 0;; ++i) {
 *        lfd_status s = lfd_config_key_at(cfg, i, buf, sizeof buf, NULL);
 *        if (s == LFD_LIST_END) break;
 *        if (s != LFD_OK) { ... lfd_last_error() ... }
 *        ...
 *      }
 *  - Files. Loads read regular files only: a directory, FIFO, socket or
 *    device is refused at once with LFD_E_IO (never waited on). Saves are
 *    atomic (a temporary file beside the target, fsync, rename; the
 *    temporaries a killed save left, their process gone and older than ten
 *    minutes, are removed by the next save of that file) and replace
 *    regular files only: a target that exists and is not a regular file is
 *    refused with LFD_E_IO and left alone. A symbolic link is written through:
 *    its final target is replaced atomically and the link stays (a link to a
 *    missing file is refused).
 *  - Experimental calls. Calls declared in the "Experimental" section at the
 *    end are not frozen: they may change or go away in any minor version, are
 *    not in the lfd_api table, and are declared only when the host defines
 *    LFD_EXPERIMENTAL_API before including this header (as zstd fences its
 *    unstable API).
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
#define LFD_VERSION_MINOR 2 /* compatible additions */
#define LFD_VERSION_PATCH 0 /* fixes */
/* M * 10^6 + m * 10^3 + p */
#define LFD_VERSION_NUMBER \
  (LFD_VERSION_MAJOR * 1000000 + LFD_VERSION_MINOR * 1000 + LFD_VERSION_PATCH)
/* Version of the function table returned by lfd_get_api (append-only). */
#define LFD_ABI_VERSION 3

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
#define LFD_E_BUFFER_TOO_SMALL 16 /* an output buffer is too small; the needed
                                     size was written (since 1.2) */
#define LFD_LIST_END 17           /* not an error: the index is past the last
                                     item of a list (since 1.2) */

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
/** Sets this thread's last-error message and returns `status`. For adapter
 *  libraries and host wrappers that report through lfd_last_error(); an env
 *  callback that calls it before returning non-zero has `message` included
 *  in the LFD_E_CALLBACK error of the lfd call that invoked it. `message`
 *  may be NULL (then the status name is used). */
LFD_API lfd_status lfd_set_error(lfd_status status, const char* message);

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
 *  needed length). 
 *  Kept for 1.0 and 1.1 callers; new code uses lfd_config_value. */
LFD_API lfd_status lfd_config_get(const lfd_config* cfg, const char* key,
                                  char* buf, size_t capacity,
                                  size_t* length_out);

/** Parses "key=value;key2=value2" (also accepts '&' or newlines between
 *  pairs) and sets each pair. All or nothing: on error no key is changed.
 *  Errors: LFD_E_INVALID_HANDLE, LFD_E_INVALID_ARGUMENT (syntax, naming the
 *  offending pair). */
LFD_API lfd_status lfd_config_parse(lfd_config* cfg, const char* text);

/** Copies the index-th key (keys in ascending byte order) like
 *  lfd_config_get; LFD_E_NOT_FOUND past the last key. Errors:
 *  LFD_E_INVALID_HANDLE, LFD_E_NOT_FOUND, LFD_E_INVALID_ARGUMENT. 
 *  Kept for 1.0 and 1.1 callers; new code uses lfd_config_key_at. */
LFD_API lfd_status lfd_config_key(const lfd_config* cfg, uint32_t index, char* buf,
                                  size_t capacity, size_t* length_out);

/** Copies the value of `key` with the 1.2 buffer protocol (see "Strings and
 *  bytes out"). Since lfd 1.2. Errors: LFD_E_INVALID_HANDLE,
 *  LFD_E_INVALID_ARGUMENT (key NULL, buf NULL with capacity > 0),
 *  LFD_E_NOT_FOUND (key not set), LFD_E_BUFFER_TOO_SMALL. */
LFD_API lfd_status lfd_config_value(const lfd_config* cfg, const char* key, char* buf,
                                    size_t capacity, size_t* length_out);

/** The index-th key, keys in ascending byte order (see "Lists"). Since lfd
 *  1.2. Errors: LFD_E_INVALID_HANDLE, LFD_E_BUFFER_TOO_SMALL; LFD_LIST_END
 *  past the last key. */
LFD_API lfd_status lfd_config_key_at(const lfd_config* cfg, uint32_t index, char* buf,
                                     size_t capacity, size_t* length_out);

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

/** Creates an empty dataset with the spaces of `env`: its observation size,
 *  its action space with the bounds, its named observation fields and its
 *  env spec (see lfd_dataset_env_spec, experimental). A dataset that knows its action bounds gives
 *  learners what they need to keep their policies' actions inside them.
 *  Since lfd 1.2 (ABI version 3). Errors: LFD_E_INVALID_HANDLE,
 *  LFD_E_INVALID_ARGUMENT (out NULL). */
LFD_API lfd_status lfd_dataset_create_for_env(const lfd_env* env, lfd_dataset** out);

/** Sets the box action bounds: act_dim values each in `low` and `high`
 *  (-INFINITY / INFINITY for a coordinate without a bound), or both NULL for
 *  unbounded actions. For datasets a host builds step by step: learners
 *  (bc's squash=auto, every policy's clip) keep actions inside these bounds.
 *  Since lfd 1.2. Errors: LFD_E_INVALID_HANDLE, LFD_E_UNSUPPORTED (discrete
 *  actions), LFD_E_NUMERIC (NaN), LFD_E_INVALID_ARGUMENT (one of low/high
 *  NULL, or low above high). */
LFD_API lfd_status lfd_dataset_set_action_bounds(lfd_dataset* ds, const float* low,
                                                 const float* high);

/** Copies the box action bounds (act_dim floats each; -INFINITY / INFINITY
 *  where unbounded). Since lfd 1.2. Errors: LFD_E_INVALID_HANDLE,
 *  LFD_E_UNSUPPORTED (discrete), LFD_E_INVALID_ARGUMENT (NULL output). */
LFD_API lfd_status lfd_dataset_action_bounds(const lfd_dataset* ds, float* low_out,
                                             float* high_out);

/** Sets the observation bounds (obs_dim values each, infinities allowed),
 *  or both NULL for none; stored in the file, for hosts and importers that
 *  know them. Since lfd 1.2. Errors as lfd_dataset_set_action_bounds. */
LFD_API lfd_status lfd_dataset_set_observation_bounds(lfd_dataset* ds, const float* low,
                                                      const float* high);

/** Copies the observation bounds (obs_dim floats each; infinities where
 *  none are known). Since lfd 1.2. Errors: LFD_E_INVALID_HANDLE,
 *  LFD_E_INVALID_ARGUMENT (NULL output). */
LFD_API lfd_status lfd_dataset_observation_bounds(const lfd_dataset* ds, float* low_out,
                                                  float* high_out);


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
 *  LFD_E_NOT_FOUND, LFD_E_INVALID_ARGUMENT (buffer too small). 
 *  Kept for 1.0 and 1.1 callers; new code uses lfd_dataset_metadata. */
LFD_API lfd_status lfd_dataset_get_metadata(const lfd_dataset* ds,
                                            const char* key, char* buf,
                                            size_t capacity,
                                            size_t* length_out);

/** Name, offset and size of the index-th named observation field (0 <=
 *  index < num_fields of lfd_dataset_info). name_out receives at most
 *  LFD_NAME_MAX bytes; any output may be NULL. Errors: LFD_E_INVALID_HANDLE,
 *  LFD_E_INVALID_ARGUMENT (index out of range). 
 *  Kept for 1.0 and 1.1 callers; new code uses lfd_dataset_field_at. */
LFD_API lfd_status lfd_dataset_field(const lfd_dataset* ds, uint32_t index,
                                     char* name_out, uint32_t* offset_out,
                                     uint32_t* size_out);

/** Copies the index-th metadata key (keys in ascending byte order) like
 *  lfd_config_get; LFD_E_NOT_FOUND past the last key, so a host lists keys
 *  by counting up from 0 until it gets LFD_E_NOT_FOUND. 
 *  Kept for 1.0 and 1.1 callers; new code uses lfd_dataset_metadata_key_at. */
LFD_API lfd_status lfd_dataset_metadata_key(const lfd_dataset* ds,
                                            uint32_t index, char* buf,
                                            size_t capacity, size_t* length_out);

/** Copies a metadata value with the 1.2 buffer protocol. Since lfd 1.2.
 *  Errors: LFD_E_INVALID_HANDLE, LFD_E_INVALID_ARGUMENT (key NULL),
 *  LFD_E_NOT_FOUND (key not set), LFD_E_BUFFER_TOO_SMALL. */
LFD_API lfd_status lfd_dataset_metadata(const lfd_dataset* ds, const char* key, char* buf,
                                        size_t capacity, size_t* length_out);

/** The index-th metadata key, ascending byte order (see "Lists"). Since lfd
 *  1.2. Errors: LFD_E_INVALID_HANDLE, LFD_E_BUFFER_TOO_SMALL; LFD_LIST_END
 *  past the last key. */
LFD_API lfd_status lfd_dataset_metadata_key_at(const lfd_dataset* ds, uint32_t index,
                                               char* buf, size_t capacity,
                                               size_t* length_out);

/** The index-th named observation field, in the order they were set: its
 *  name with the 1.2 buffer protocol, its offset and size (each output may be
 *  NULL). Since lfd 1.2. Errors: LFD_E_INVALID_HANDLE,
 *  LFD_E_BUFFER_TOO_SMALL; LFD_LIST_END past the last field. */
LFD_API lfd_status lfd_dataset_field_at(const lfd_dataset* ds, uint32_t index, char* name,
                                        size_t capacity, size_t* length_out,
                                        uint32_t* offset_out, uint32_t* size_out);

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
 *  LFD_E_INVALID_ARGUMENT (index out of range, out NULL). 
 *  Kept for 1.0 and 1.1 callers; new code uses lfd_dataset_level_at. */
LFD_API lfd_status lfd_dataset_level_info(const lfd_dataset* ds,
                                          uint32_t index, lfd_level_info* out);

/** Summary of the index-th complete episode. Errors: LFD_E_INVALID_HANDLE,
 *  LFD_E_INVALID_ARGUMENT (index out of range). 
 *  Kept for 1.0 and 1.1 callers; new code uses lfd_dataset_episode_at. */
LFD_API lfd_status lfd_dataset_episode_info(const lfd_dataset* ds,
                                            uint64_t index,
                                            lfd_episode_info* out);

/** Statistics of the index-th quality level, best level first (see
 *  "Lists"). Since lfd 1.2. Errors: LFD_E_INVALID_HANDLE,
 *  LFD_E_INVALID_ARGUMENT (out NULL or struct_size too small); LFD_LIST_END
 *  past the last level. */
LFD_API lfd_status lfd_dataset_level_at(const lfd_dataset* ds, uint32_t index,
                                        lfd_level_info* out);

/** Summary of the index-th complete episode (see "Lists"). Since lfd 1.2.
 *  Errors: LFD_E_INVALID_HANDLE, LFD_E_INVALID_ARGUMENT (out NULL or
 *  struct_size too small); LFD_LIST_END past the last episode. */
LFD_API lfd_status lfd_dataset_episode_at(const lfd_dataset* ds, uint64_t index,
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
  /* ---- end of the 1.0 fields: the ones below are read only when
     struct_size covers them (LFD_ENV_CALLBACKS_V1_SIZE is the 1.0 size) ---- */
  /* Named observation fields (0 = none): num_fields names, offsets and
     sizes; the fields must lie inside obs_dim. Copied at creation. */
  uint32_t num_fields;
  const char* const* field_names;
  const uint32_t* field_offsets;
  const uint32_t* field_sizes;
  /* Optional (NULL): a scripted expert; writes act_dim floats for `obs`. */
  int32_t (*expert_act)(const float* obs, float* act_out, void* user);
  /* ---- read only when struct_size covers it (lfd 1.2.x, experimental
     until the next ABI version) ---- */
  /* Optional (NULL): makes an independent copy of this env -- a new
     simulator instance of the same task, in its own state -- and writes
     the copy's user pointer to *user_out. The copy is driven through these
     same callbacks with that pointer, and destroy(*user_out) ends it.
     Online learners asked for num_envs > 1 copy a host env this way (an
     env made from a spec is copied from its spec instead). */
  int32_t (*clone)(void* user, void** user_out);
  /* ---- read only when struct_size covers it (with lfd_env_render,
     experimental) ---- */
  /* Optional (NULL: the env does not render): draws the env's current
     state as width x height RGB pixels (3 bytes each, rows top first) into
     rgb_out, which holds width * height * 3 bytes (1 <= width, height <=
     LFD_RENDER_MAX_SIZE, checked by lfd). camera is NULL for the env's
     default view, or a camera name the env knows. Unlike the other
     callbacks, a non-zero return that is one of LFD_E_UNSUPPORTED (cannot
     render here, e.g. no GL), LFD_E_NOT_FOUND (no such camera) or
     LFD_E_OUT_OF_MEMORY is passed on by lfd_env_render as it is, with the
     message the callback left through lfd_set_error; any other non-zero
     value is LFD_E_CALLBACK. */
  int32_t (*render)(const char* camera, uint32_t width, uint32_t height, uint8_t* rgb_out,
                    void* user);
} lfd_env_callbacks;

/** Size of lfd_env_callbacks as version 1.0 defined it (through `destroy`). */
#define LFD_ENV_CALLBACKS_V1_SIZE \
  (offsetof(lfd_env_callbacks, destroy) + sizeof(void (*)(void*)))

/** Creates a built-in or adapter environment from a spec such as
 *  "builtin:point_reach", "builtin:mountain_car?actions=discrete&reward=sparse"
 *  or "mujoco:hopper?reward=sparse_progress". Keys after '?' and keys in
 *  `cfg` (may be NULL) set options; the spec's win. A prefix other than
 *  "builtin" names an adapter library, liblfd_<prefix>.so, looked for in each
 *  directory of the LFD_ADAPTER_PATH environment variable (':'-separated),
 *  then beside liblfd itself (see lfd_adapter.h). Errors:
 *  LFD_E_INVALID_ARGUMENT, LFD_E_NOT_FOUND (no such task, listing the known
 *  ones), LFD_E_CONFIG (unknown key or bad value, naming the valid keys),
 *  LFD_E_UNSUPPORTED (adapter library missing, naming the file and the
 *  directories searched), LFD_E_FORMAT (a model file the adapter could not
 *  read). */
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
 *  clipped. After an end flag is returned the env must be reset; so too
 *  after a step that failed in the simulation (LFD_E_CALLBACK: a host
 *  callback's non-zero status, a simulator error): until the next reset,
 *  steps give LFD_E_STATE. A step refused for its arguments (NaN action,
 *  bad index) leaves the episode going.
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
 *  LFD_E_INVALID_HANDLE, LFD_E_INVALID_ARGUMENT (index out of range). 
 *  Kept for 1.0 and 1.1 callers; new code uses lfd_env_field_at. */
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

/** Writes a comma-separated list of every task spec lfd can create (for
 *  example "builtin:point_reach,builtin:mountain_car,...,mujoco:hopper,...")
 *  into buf like lfd_config_get: the built-in tasks, then the tasks of each
 *  adapter library found (see lfd_env_create). Errors: LFD_E_INVALID_ARGUMENT
 *  (buffer too small). 
 *  Kept for 1.0 and 1.1 callers; new code uses lfd_env_spec_at. */
LFD_API lfd_status lfd_env_list(char* buf, size_t capacity, size_t* length_out);

/** Writes a one-line description of a task's options into buf like
 *  lfd_config_get, as "key=default (choice|choice): meaning; key=...", for
 *  example "reward=dense (dense|sparse_progress): reward variant; ...".
 *  `spec` is "prefix:name" (options after '?' are ignored). Errors:
 *  LFD_E_INVALID_ARGUMENT, LFD_E_NOT_FOUND, LFD_E_UNSUPPORTED (adapter
 *  library missing). 
 *  Kept for 1.0 and 1.1 callers; new code uses lfd_env_description. */
LFD_API lfd_status lfd_env_describe(const char* spec, char* buf, size_t capacity,
                                    size_t* length_out);

/** The index-th named observation field of the env, like
 *  lfd_dataset_field_at. Since lfd 1.2. Errors: LFD_E_INVALID_HANDLE,
 *  LFD_E_BUFFER_TOO_SMALL; LFD_LIST_END past the last field. */
LFD_API lfd_status lfd_env_field_at(const lfd_env* env, uint32_t index, char* name,
                                    size_t capacity, size_t* length_out,
                                    uint32_t* offset_out, uint32_t* size_out);

/** The index-th task spec lfd can create, in lfd_env_list's order: the
 *  built-in tasks, then each adapter library's (see "Lists"). Since lfd 1.2.
 *  Errors: LFD_E_BUFFER_TOO_SMALL; LFD_LIST_END past the last task. */
LFD_API lfd_status lfd_env_spec_at(uint32_t index, char* buf, size_t capacity,
                                   size_t* length_out);

/** lfd_env_describe with the 1.2 buffer protocol. Since lfd 1.2. Errors:
 *  LFD_E_INVALID_ARGUMENT (spec NULL), LFD_E_NOT_FOUND, LFD_E_UNSUPPORTED
 *  (adapter library missing), LFD_E_BUFFER_TOO_SMALL. */
LFD_API lfd_status lfd_env_description(const char* spec, char* buf, size_t capacity,
                                       size_t* length_out);

/** Destroys an env (calling the host's destroy callback). NULL is a no-op.
 *  Errors: LFD_E_INVALID_HANDLE, LFD_E_BUSY. */
LFD_API lfd_status lfd_env_destroy(lfd_env* env);

/* ------------------------------------------------------------------------ */
/* Vector environments                                                      */
/* ------------------------------------------------------------------------ */

/** N copies of one task stepped together by a pool of threads. Results do
 *  not depend on the thread count: env i's k-th episode (k = 0, 1, ...) is
 *  reset with a seed derived only from (seed, i, k). */
typedef struct lfd_vec_env lfd_vec_env;

/** Creates `num_envs` (1..4096) envs from `spec` and `cfg` like
 *  lfd_env_create, stepped by `num_threads` threads (0 = one per core, at
 *  most num_envs). Errors: as lfd_env_create, and LFD_E_INVALID_ARGUMENT
 *  (num_envs or num_threads out of range). */
LFD_API lfd_status lfd_vec_env_create(const char* spec, const lfd_config* cfg,
                                      uint32_t num_envs, uint32_t num_threads,
                                      lfd_vec_env** out);

/** Resets every env (episode 0 of each, seeds derived from `seed`) and
 *  writes num_envs * obs_dim floats (env-major) to obs_out. Errors:
 *  LFD_E_INVALID_HANDLE, LFD_E_BUSY, LFD_E_INVALID_ARGUMENT, LFD_E_CALLBACK,
 *  LFD_E_NUMERIC. */
LFD_API lfd_status lfd_vec_env_reset(lfd_vec_env* venv, uint64_t seed, float* obs_out);

/** Steps every env with num_envs * act_dim floats (env-major). Writes
 *  num_envs observations, rewards and LFD_END_* flags. An env whose episode
 *  ended is reset at once with its next episode seed: obs_out then holds
 *  the first observation of the new episode, and final_obs_out (may be NULL;
 *  num_envs * obs_dim floats) holds the last observation of the ended one
 *  (rows of envs that did not end are left as they were). Every action is
 *  checked before any env steps, so a bad action changes nothing. Errors:
 *  LFD_E_INVALID_HANDLE, LFD_E_BUSY, LFD_E_STATE (not reset),
 *  LFD_E_NUMERIC (NaN/Inf action, naming the env), LFD_E_INVALID_ARGUMENT,
 *  LFD_E_CALLBACK (then the vector env must be reset again). */
LFD_API lfd_status lfd_vec_env_step(lfd_vec_env* venv, const float* act,
                                    float* obs_out, float* reward_out,
                                    uint32_t* end_flags_out, float* final_obs_out);

/** Fills *out with the description of one of the envs and writes the
 *  number of envs to *num_envs_out (may be NULL). Errors:
 *  LFD_E_INVALID_HANDLE, LFD_E_INVALID_ARGUMENT. */
LFD_API lfd_status lfd_vec_env_info(const lfd_vec_env* venv, struct lfd_env_info* out,
                                    uint32_t* num_envs_out);

/** Destroys a vector env and its envs. NULL is a no-op. Errors:
 *  LFD_E_INVALID_HANDLE, LFD_E_BUSY. */
LFD_API lfd_status lfd_vec_env_destroy(lfd_vec_env* venv);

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
  /* ---- version 1.2: present when struct_size covers them (lfd 1.0 and 1.1
     pass 56 bytes). The strings are valid during the callback only. ---- */
  const char* stage;      /* the learner's stage within "train" ("bc",
                             "value and model", "rl 2/3", ...); NULL when
                             the learner has a single stage or phase is not
                             "train" */
  const char* loss_name;  /* what `loss` is ("loss", "critic loss", ...);
                             NULL when loss is NaN */
  const char* value_name; /* what `value` is ("validation loss", "return",
                             "model loss", ...); NULL when value is NaN */
} lfd_progress;

/** Called periodically during long calls on the calling thread. Return 0 to
 *  continue; LFD_PROGRESS_PAUSE to stop lfd_learner_train at its next resume
 *  point; any other value to stop at once. Either way the call returns
 *  LFD_E_CANCELLED and the handle stays usable. Stopped at once, a learner
 *  may be mid-iteration, and a checkpoint saved then need not resume bit for
 *  bit; paused, it is at an iteration boundary (offline learners finish the
 *  current epoch or stage chunk, online ones the current rollout and
 *  update), where saving a checkpoint and training on from it gives bit for
 *  bit what not stopping would have. Other calls (lfd_record, lfd_eval)
 *  treat LFD_PROGRESS_PAUSE as any other non-zero value. */
typedef int32_t (*lfd_progress_fn)(const lfd_progress* progress, void* user);

/** The progress callback's "stop at the next resume point" (since lfd 1.2;
 *  earlier versions stop at once on it, as on any non-zero value). */
#define LFD_PROGRESS_PAUSE 2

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
  uint32_t max_attempts;  /* give up after this many episodes (0 = 100 *
                             episodes): attempts are repeated when an episode
                             is discarded, for lacking success (with
                             only_successful) or for ending in a simulation
                             failure (LFD_END_SIM_FAILURE episodes are never
                             kept) */
  /* ---- version 1.1: read only when struct_size covers it (a caller built
     against 1.0 passes the shorter size and gets random_prob = 0) ---- */
  float random_prob;      /* epsilon in [0, 1]: probability per step of
                             taking a uniform random action instead of the
                             (noisy) policy action (box: uniform in
                             [low, high] per coordinate, so the box must be
                             bounded; discrete: uniform choice); at 1 the
                             policy is never called and may be NULL even if
                             the env has no scripted expert */
  /* ---- version 1.2: read only when struct_size covers it ---- */
  uint64_t max_steps;     /* stop once the recorded episodes hold this many
                             steps in all (0 = no limit): the episode that
                             reaches it is cut there and ends with
                             LFD_END_TRUNCATED, and recording ends even if
                             fewer than `episodes` were kept */
} lfd_record_options;
#define LFD_RECORD_OPTIONS_INIT {sizeof(lfd_record_options), 10, 0, 0, 0, 0.0f, 0, 0.0f, 0}

/** Writes the defaults of LFD_RECORD_OPTIONS_INIT into the first `size`
 *  bytes of *options (size = sizeof(lfd_record_options) of the caller's
 *  header) and sets struct_size = size. Since lfd 1.2. Errors:
 *  LFD_E_INVALID_ARGUMENT (options NULL, size below the 1.0 size). */
LFD_API lfd_status lfd_record_options_init(lfd_record_options* options, size_t size);

/** Rolls out `policy` (or, if NULL, the env's scripted expert) with noise,
 *  appending the episodes to `ds`. The dataset must match the env's spaces;
 *  what it does not know yet it takes from the env: the fields, the action
 *  bounds and the env spec (since 1.2). On error or
 *  cancellation the episodes recorded so far stay in ds.
 *  Errors: LFD_E_INVALID_HANDLE, LFD_E_DIMENSION (other spaces, or action
 *  bounds that differ from the env's), LFD_E_INVALID_ARGUMENT
 *  (noise or random_prob out of range), LFD_E_UNSUPPORTED (no policy, no
 *  expert and random_prob < 1), LFD_E_STATE (ds has an open episode), LFD_E_CALLBACK,
 *  LFD_E_CANCELLED, LFD_E_NOT_FOUND (max_attempts episodes used up before
 *  enough were kept: the message counts those discarded for a simulation
 *  failure and those without success). */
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
 *  (like lfd_config_get). Errors: LFD_E_INVALID_ARGUMENT. 
 *  Kept for 1.0 and 1.1 callers; new code uses lfd_learner_algorithm_at. */
LFD_API lfd_status lfd_learner_list(char* buf, size_t capacity,
                                    size_t* length_out);

/** The index-th registered algorithm, in lfd_learner_list's order (see
 *  "Lists"). Since lfd 1.2. Errors: LFD_E_BUFFER_TOO_SMALL; LFD_LIST_END
 *  past the last algorithm. */
LFD_API lfd_status lfd_learner_algorithm_at(uint32_t index, char* buf, size_t capacity,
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
 *  online; 0 = the learner's configured default, or what is left of it for
 *  a learner that has trained, e.g. one loaded from a checkpoint) are done
 *  or the learner finishes. cb (may be NULL) is called about every 100 ms
 *  of work; its LFD_PROGRESS_PAUSE answer stops at the next resume point
 *  (see lfd_progress_fn).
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

/* The policy runtime. Hosts that only run trained policies may link
 * liblfd_runtime.so (SONAME liblfd_runtime.so.1) instead of liblfd.so: it has
 * no learners, datasets or environments, and serves exactly these calls of
 * this header, with the same behaviour and the same actions bit for bit:
 *   runtime: lfd_version lfd_abi_version lfd_status_name lfd_last_error
 *   runtime: lfd_set_error lfd_set_log_callback
 *   runtime: lfd_policy_load lfd_policy_load_memory lfd_policy_act
 *   runtime: lfd_policy_act_batch lfd_policy_info lfd_policy_get_metadata
 *   runtime: lfd_policy_metadata_key lfd_policy_metadata
 *   runtime: lfd_policy_metadata_key_at lfd_policy_destroy
 * It has no function table (lfd_get_api): a dlopen host resolves these by
 * name with dlsym. Since lfd 1.2. */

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
 *  Errors: LFD_E_INVALID_HANDLE, LFD_E_INVALID_ARGUMENT (too small). 
 *  Kept for 1.0 and 1.1 callers; new code uses lfd_policy_serialize. */
LFD_API lfd_status lfd_policy_save_memory(const lfd_policy* policy, void* buf,
                                          size_t capacity, size_t* size_out);

/** Deterministic action for one observation (obs_dim floats in, act_dim
 *  floats out). Does not allocate after the first call on a thread.
 *  Thread-safe on one policy. Errors: LFD_E_INVALID_HANDLE,
 *  LFD_E_INVALID_ARGUMENT (NULL), LFD_E_NUMERIC (NaN/Inf in obs). */
LFD_API lfd_status lfd_policy_act(const lfd_policy* policy, const float* obs,
                                  float* act_out);

/** Actions for n observations stored row after row (n*obs_dim floats in,
 *  n*act_dim out). Batched arithmetic: an action may differ from
 *  lfd_policy_act's for the same observation in the last bits (it is the same
 *  from call to call). Thread-safe on one policy. Errors: as lfd_policy_act. */
LFD_API lfd_status lfd_policy_act_batch(const lfd_policy* policy, uint32_t n,
                                        const float* obs, float* act_out);

/** Fills *out. Errors: LFD_E_INVALID_HANDLE, LFD_E_INVALID_ARGUMENT. */
LFD_API lfd_status lfd_policy_info(const lfd_policy* policy,
                                   struct lfd_policy_info* out);

/** Copies a metadata value of the snapshot (e.g. "config", "dataset_digest",
 *  "sdk_version") like lfd_config_get. Errors: LFD_E_INVALID_HANDLE,
 *  LFD_E_NOT_FOUND, LFD_E_INVALID_ARGUMENT. 
 *  Kept for 1.0 and 1.1 callers; new code uses lfd_policy_metadata. */
LFD_API lfd_status lfd_policy_get_metadata(const lfd_policy* policy,
                                           const char* key, char* buf,
                                           size_t capacity, size_t* length_out);

/** Copies the index-th metadata key of the snapshot (ascending order) like
 *  lfd_config_get; LFD_E_NOT_FOUND past the last key. 
 *  Kept for 1.0 and 1.1 callers; new code uses lfd_policy_metadata_key_at. */
LFD_API lfd_status lfd_policy_metadata_key(const lfd_policy* policy,
                                           uint32_t index, char* buf,
                                           size_t capacity, size_t* length_out);

/** Serializes the policy (a whole .lfdp image) into buf with the 1.2 buffer
 *  protocol: *size_out receives the size either way, and buf = NULL,
 *  capacity = 0 asks for it. Since lfd 1.2. Errors: LFD_E_INVALID_HANDLE,
 *  LFD_E_INVALID_ARGUMENT (size_out NULL), LFD_E_BUFFER_TOO_SMALL. */
LFD_API lfd_status lfd_policy_serialize(const lfd_policy* policy, void* buf, size_t capacity,
                                        size_t* size_out);

/** Copies a metadata value of the snapshot with the 1.2 buffer protocol.
 *  Since lfd 1.2. Errors: LFD_E_INVALID_HANDLE, LFD_E_INVALID_ARGUMENT (key
 *  NULL), LFD_E_NOT_FOUND (key not set), LFD_E_BUFFER_TOO_SMALL. */
LFD_API lfd_status lfd_policy_metadata(const lfd_policy* policy, const char* key, char* buf,
                                       size_t capacity, size_t* length_out);

/** The index-th metadata key of the snapshot, ascending byte order (see
 *  "Lists"). Since lfd 1.2. Errors: LFD_E_INVALID_HANDLE,
 *  LFD_E_BUFFER_TOO_SMALL; LFD_LIST_END past the last key. */
LFD_API lfd_status lfd_policy_metadata_key_at(const lfd_policy* policy, uint32_t index,
                                              char* buf, size_t capacity,
                                              size_t* length_out);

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

/** lfd_evaluate with a progress callback (phase "eval", units episodes). 
 *  Kept for 1.0 and 1.1 callers; new code uses lfd_eval. */
LFD_API lfd_status lfd_evaluate_with_progress(const lfd_policy* policy,
                                              lfd_env* env, uint32_t episodes,
                                              uint64_t seed,
                                              lfd_eval_result* out,
                                              lfd_progress_fn cb, void* user);

/** Options of lfd_eval. */
typedef struct lfd_eval_options {
  uint32_t struct_size;     /* sizeof(lfd_eval_options) */
  uint32_t episodes;        /* episodes to run (default 10) */
  uint64_t seed;            /* episode i is reset with seed + i (default 0) */
  lfd_progress_fn progress; /* called about every 100 ms, also within an
                               episode (phase "eval"); may be NULL */
  void* user;               /* passed to progress */
} lfd_eval_options;
#define LFD_EVAL_OPTIONS_INIT {sizeof(lfd_eval_options), 10, 0, NULL, NULL}

/** Writes the defaults of LFD_EVAL_OPTIONS_INIT into the first `size` bytes
 *  of *options and sets struct_size = size. Since lfd 1.2. Errors:
 *  LFD_E_INVALID_ARGUMENT (options NULL, size below the 1.2 size). */
LFD_API lfd_status lfd_eval_options_init(lfd_eval_options* options, size_t size);

/** lfd_evaluate with its settings and progress callback in an options
 *  struct; options may be NULL for the defaults. Since lfd 1.2. Errors: as
 *  lfd_evaluate, and LFD_E_CANCELLED when the callback asks to stop. */
LFD_API lfd_status lfd_eval(const lfd_policy* policy, lfd_env* env,
                            const lfd_eval_options* options, lfd_eval_result* out);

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
  const char* (*status_name)(lfd_status status);
  const char* (*last_error)(void);
  lfd_status (*set_log_callback)(lfd_log_fn fn, int32_t max_level, void* user);
  lfd_status (*config_create)(lfd_config** out);
  lfd_status (*config_set)(lfd_config* cfg, const char* key, const char* value);
  lfd_status (*config_get)(const lfd_config* cfg, const char* key, char* buf, size_t capacity, size_t* length_out);
  lfd_status (*config_parse)(lfd_config* cfg, const char* text);
  lfd_status (*config_destroy)(lfd_config* cfg);
  lfd_status (*dataset_create)(uint32_t obs_dim, uint32_t act_dim, lfd_dataset** out);
  lfd_status (*dataset_create_discrete)(uint32_t obs_dim, uint32_t n_actions, lfd_dataset** out);
  lfd_status (*dataset_set_field)(lfd_dataset* ds, const char* name, uint32_t offset, uint32_t size);
  lfd_status (*dataset_set_metadata)(lfd_dataset* ds, const char* key, const char* value);
  lfd_status (*dataset_get_metadata)(const lfd_dataset* ds, const char* key, char* buf, size_t capacity, size_t* length_out);
  lfd_status (*dataset_begin_episode)(lfd_dataset* ds, int32_t quality_level);
  lfd_status (*dataset_add_step)(lfd_dataset* ds, const float* obs, const float* act, float reward);
  lfd_status (*dataset_end_episode)(lfd_dataset* ds, const float* final_obs, uint32_t end_flags);
  lfd_status (*dataset_discard_episode)(lfd_dataset* ds);
  lfd_status (*dataset_append)(lfd_dataset* dst, const lfd_dataset* src);
  lfd_status (*dataset_save)(const lfd_dataset* ds, const char* path);
  lfd_status (*dataset_load)(const char* path, lfd_dataset** out);
  lfd_status (*dataset_load_memory)(const void* bytes, size_t size, lfd_dataset** out);
  lfd_status (*dataset_info)(const lfd_dataset* ds, struct lfd_dataset_info* out);
  lfd_status (*dataset_level_info)(const lfd_dataset* ds, uint32_t index, lfd_level_info* out);
  lfd_status (*dataset_episode_info)(const lfd_dataset* ds, uint64_t index, lfd_episode_info* out);
  lfd_status (*dataset_episode_data)(const lfd_dataset* ds, uint64_t index, float* obs_out, float* act_out, float* reward_out);
  lfd_status (*dataset_destroy)(lfd_dataset* ds);
  lfd_status (*env_create)(const char* spec, const lfd_config* cfg, lfd_env** out);
  lfd_status (*env_create_callbacks)(const lfd_env_callbacks* cb, void* user, lfd_env** out);
  lfd_status (*env_reset)(lfd_env* env, uint64_t seed, float* obs_out);
  lfd_status (*env_step)(lfd_env* env, const float* act, float* obs_out, float* reward_out, uint32_t* end_flags_out);
  lfd_status (*env_info)(const lfd_env* env, struct lfd_env_info* out);
  lfd_status (*env_action_bounds)(const lfd_env* env, float* low_out, float* high_out);
  lfd_status (*env_field)(const lfd_env* env, uint32_t index, char* name_out, uint32_t* offset_out, uint32_t* size_out);
  lfd_status (*env_expert_act)(lfd_env* env, const float* obs, float* act_out);
  lfd_status (*env_get_state)(lfd_env* env, double* state_out);
  lfd_status (*env_set_state)(lfd_env* env, const double* state, float* obs_out);
  lfd_status (*env_destroy)(lfd_env* env);
  lfd_status (*record)(lfd_env* env, const lfd_policy* policy, const lfd_record_options* options, lfd_dataset* ds, lfd_progress_fn cb, void* user);
  lfd_status (*learner_create)(const char* algorithm, const lfd_config* cfg, lfd_learner** out);
  lfd_status (*learner_list)(char* buf, size_t capacity, size_t* length_out);
  lfd_status (*learner_add_demonstrations)(lfd_learner* learner, const lfd_dataset* ds);
  lfd_status (*learner_set_env)(lfd_learner* learner, lfd_env* env);
  lfd_status (*learner_train)(lfd_learner* learner, uint64_t budget, lfd_progress_fn cb, void* user);
  lfd_status (*learner_iterate)(lfd_learner* learner, lfd_train_report* out);
  lfd_status (*learner_export_policy)(const lfd_learner* learner, lfd_policy** out);
  lfd_status (*learner_save_checkpoint)(const lfd_learner* learner, const char* path);
  lfd_status (*learner_load_checkpoint)(const char* path, lfd_learner** out);
  lfd_status (*learner_destroy)(lfd_learner* learner);
  lfd_status (*policy_load)(const char* path, lfd_policy** out);
  lfd_status (*policy_load_memory)(const void* bytes, size_t size, lfd_policy** out);
  lfd_status (*policy_save)(const lfd_policy* policy, const char* path);
  lfd_status (*policy_save_memory)(const lfd_policy* policy, void* buf, size_t capacity, size_t* size_out);
  lfd_status (*policy_act)(const lfd_policy* policy, const float* obs, float* act_out);
  lfd_status (*policy_act_batch)(const lfd_policy* policy, uint32_t n, const float* obs, float* act_out);
  lfd_status (*policy_info)(const lfd_policy* policy, struct lfd_policy_info* out);
  lfd_status (*policy_get_metadata)(const lfd_policy* policy, const char* key, char* buf, size_t capacity, size_t* length_out);
  lfd_status (*policy_destroy)(lfd_policy* policy);
  lfd_status (*evaluate)(const lfd_policy* policy, lfd_env* env, uint32_t episodes, uint64_t seed, lfd_eval_result* out);
  lfd_status (*evaluate_with_progress)(const lfd_policy* policy, lfd_env* env, uint32_t episodes, uint64_t seed, lfd_eval_result* out, lfd_progress_fn cb, void* user);
  lfd_status (*dataset_field)(const lfd_dataset* ds, uint32_t index, char* name_out, uint32_t* offset_out, uint32_t* size_out);
  lfd_status (*dataset_metadata_key)(const lfd_dataset* ds, uint32_t index, char* buf, size_t capacity, size_t* length_out);
  lfd_status (*env_list)(char* buf, size_t capacity, size_t* length_out);
  lfd_status (*policy_metadata_key)(const lfd_policy* policy, uint32_t index, char* buf, size_t capacity, size_t* length_out);
  /* ---- end of version 1 (lfd 1.0) ---- */
  lfd_status (*config_key)(const lfd_config* cfg, uint32_t index, char* buf, size_t capacity, size_t* length_out);
  lfd_status (*env_describe)(const char* spec, char* buf, size_t capacity, size_t* length_out);
  lfd_status (*vec_env_create)(const char* spec, const lfd_config* cfg, uint32_t num_envs, uint32_t num_threads, lfd_vec_env** out);
  lfd_status (*vec_env_reset)(lfd_vec_env* venv, uint64_t seed, float* obs_out);
  lfd_status (*vec_env_step)(lfd_vec_env* venv, const float* act, float* obs_out, float* reward_out, uint32_t* end_flags_out, float* final_obs_out);
  lfd_status (*vec_env_info)(const lfd_vec_env* venv, struct lfd_env_info* out, uint32_t* num_envs_out);
  lfd_status (*vec_env_destroy)(lfd_vec_env* venv);
  lfd_status (*set_error)(lfd_status status, const char* message);
  /* ---- end of version 2 (lfd 1.1) ---- */
  lfd_status (*dataset_create_for_env)(const lfd_env* env, lfd_dataset** out);
  lfd_status (*dataset_set_action_bounds)(lfd_dataset* ds, const float* low, const float* high);
  lfd_status (*dataset_action_bounds)(const lfd_dataset* ds, float* low_out, float* high_out);
  lfd_status (*dataset_set_observation_bounds)(lfd_dataset* ds, const float* low, const float* high);
  lfd_status (*dataset_observation_bounds)(const lfd_dataset* ds, float* low_out, float* high_out);
  lfd_status (*config_value)(const lfd_config* cfg, const char* key, char* buf, size_t capacity, size_t* length_out);
  lfd_status (*config_key_at)(const lfd_config* cfg, uint32_t index, char* buf, size_t capacity, size_t* length_out);
  lfd_status (*dataset_metadata)(const lfd_dataset* ds, const char* key, char* buf, size_t capacity, size_t* length_out);
  lfd_status (*dataset_metadata_key_at)(const lfd_dataset* ds, uint32_t index, char* buf, size_t capacity, size_t* length_out);
  lfd_status (*dataset_field_at)(const lfd_dataset* ds, uint32_t index, char* name, size_t capacity, size_t* length_out, uint32_t* offset_out, uint32_t* size_out);
  lfd_status (*dataset_level_at)(const lfd_dataset* ds, uint32_t index, lfd_level_info* out);
  lfd_status (*dataset_episode_at)(const lfd_dataset* ds, uint64_t index, lfd_episode_info* out);
  lfd_status (*env_field_at)(const lfd_env* env, uint32_t index, char* name, size_t capacity, size_t* length_out, uint32_t* offset_out, uint32_t* size_out);
  lfd_status (*env_spec_at)(uint32_t index, char* buf, size_t capacity, size_t* length_out);
  lfd_status (*env_description)(const char* spec, char* buf, size_t capacity, size_t* length_out);
  lfd_status (*record_options_init)(lfd_record_options* options, size_t size);
  lfd_status (*learner_algorithm_at)(uint32_t index, char* buf, size_t capacity, size_t* length_out);
  lfd_status (*policy_serialize)(const lfd_policy* policy, void* buf, size_t capacity, size_t* size_out);
  lfd_status (*policy_metadata)(const lfd_policy* policy, const char* key, char* buf, size_t capacity, size_t* length_out);
  lfd_status (*policy_metadata_key_at)(const lfd_policy* policy, uint32_t index, char* buf, size_t capacity, size_t* length_out);
  lfd_status (*eval_options_init)(lfd_eval_options* options, size_t size);
  lfd_status (*eval)(const lfd_policy* policy, lfd_env* env, const lfd_eval_options* options, lfd_eval_result* out);
  /* ---- end of version 3 (lfd 1.2) ---- */
} lfd_api;

/** Returns the function table of version `abi_version` (1 ..
 *  lfd_abi_version()), or NULL for a version this library does not serve.
 *  The table is static and valid for the life of the library.
 *  Thread-safe. The only symbol a dlopen host needs. */
LFD_API const lfd_api* lfd_get_api(uint32_t abi_version);

/** Signature of lfd_get_api, for dlsym. */
typedef const lfd_api* (*lfd_get_api_fn)(uint32_t abi_version);

/* ------------------------------------------------------------------------ */
/* Experimental                                                             */
/* ------------------------------------------------------------------------ */

/* Not frozen: these calls may change or go away in any minor version. They
 * are exported under the symbol version LFD_EXPERIMENTAL (the frozen calls
 * are under LFD_1), have no slot in the lfd_api table, and are declared only
 * when the host defines LFD_EXPERIMENTAL_API before including this header. */
#ifdef LFD_EXPERIMENTAL_API

/** Records which env the episodes come from (an env spec such as
 *  "mujoco:push"; "" = unknown). lfd_record and lfd_dataset_create_for_env
 *  set it; policies trained on the dataset carry it as metadata "env".
 *  Experimental until env specs from other ecosystems (Gymnasium ids,
 *  Minari datasets) have their form. Errors: LFD_E_INVALID_HANDLE,
 *  LFD_E_INVALID_ARGUMENT (NULL or above 4096 bytes). */
LFD_API lfd_status lfd_dataset_set_env_spec(lfd_dataset* ds, const char* spec);

/** Copies the env spec ("" when unknown) with the 1.2 buffer protocol.
 *  Errors: LFD_E_INVALID_HANDLE, LFD_E_BUFFER_TOO_SMALL. */
LFD_API lfd_status lfd_dataset_env_spec(const lfd_dataset* ds, char* buf, size_t capacity,
                                        size_t* length_out);

/** Appends one whole episode of `steps` transitions in one call, with the
 *  checks of lfd_dataset_add_step and lfd_dataset_end_episode. `obs` holds
 *  steps rows of obs_dim values (row t seen before action t) and, when
 *  `final_obs` is NULL, one more row: the final observation (the layout
 *  Minari and lfd_dataset_episode_data use). `act` holds steps rows of
 *  act_dim values (discrete: one integer index per row), `rewards` steps
 *  values (NULL: all zero). The dataset is unchanged unless every value
 *  passed. The read-out counterpart is lfd_dataset_episode_at (sizes) then
 *  lfd_dataset_episode_data. Experimental until the next ABI version.
 *  Errors: LFD_E_INVALID_HANDLE, LFD_E_STATE (an episode is open),
 *  LFD_E_INVALID_ARGUMENT (steps 0, NULL obs or act, level outside
 *  -1..1000, unknown end flag bits, a discrete index out of range),
 *  LFD_E_NUMERIC (NaN/Inf, naming the row). */
LFD_API lfd_status lfd_dataset_add_episode(lfd_dataset* ds, int32_t quality_level,
                                           uint32_t steps, const float* obs, const float* act,
                                           const float* rewards, const float* final_obs,
                                           uint32_t end_flags);

/* Dataset file formats of other ecosystems (docs/interop.md has each
 * format's mapping). Import and export live in liblfd_interop.so, loaded
 * on first use from the directories adapters are found in, so a host that
 * never imports needs no libhdf5. */
#define LFD_FORMAT_AUTO 0      /* import: from the path (directory = Minari, .npz, .csv, HDF5 keys) */
#define LFD_FORMAT_MINARI 1    /* a Minari dataset directory (data/main_data.hdf5) */
#define LFD_FORMAT_D4RL 2      /* flat HDF5: observations, actions, rewards, terminals, timeouts */
#define LFD_FORMAT_ROBOMIMIC 3 /* HDF5 data/demo_N groups with obs/<key>; import only */
#define LFD_FORMAT_NPZ 4       /* numpy .npz with D4RL's key names */
#define LFD_FORMAT_CSV 5       /* one row per step (docs/interop.md "CSV") */

/** Options of lfd_dataset_import. */
typedef struct lfd_import_options {
  uint32_t struct_size;         /* sizeof(lfd_import_options) */
  uint32_t format;              /* LFD_FORMAT_*; AUTO decides per file */
  const char* levels_from_mask; /* robomimic: "better,okay,worse" gives the demos of mask i
                                   level i (demos in none are left out); NULL or "" = every
                                   demo at `level` */
  const char* obs_keys;         /* robomimic and Minari dict observations: the keys joined, in
                                   this order ("a,b"); NULL or "" = every key, sorted by name */
  int32_t level;                /* quality level of episodes the file does not rank (0..1000,
                                   -1 unknown); with several files file i gives level i */
  uint32_t reserved;            /* 0 */
} lfd_import_options;
#define LFD_IMPORT_OPTIONS_INIT {sizeof(lfd_import_options), LFD_FORMAT_AUTO, NULL, NULL, 0, 0}

/** Reads demonstrations in another format into a new dataset. With several
 *  paths (n_paths > 1) they form one ranked dataset: the episodes of the
 *  i-th file get quality level i (the way ranked-dataset papers keep one
 *  file per level); they must share their spaces. Every value is checked as
 *  lfd_dataset_add_episode does; nothing is returned unless every file was
 *  read whole. `options` may be NULL (LFD_IMPORT_OPTIONS_INIT's defaults).
 *  Experimental until the next ABI version.
 *  Errors: LFD_E_INVALID_ARGUMENT (NULL paths or out, n_paths 0, an unknown
 *  format, a level outside -1..1000, masks given for a non-robomimic file),
 *  LFD_E_IO (a path cannot be read), LFD_E_FORMAT (a malformed file, a missing
 *  or ragged key: the message names the file and the key), LFD_E_NUMERIC
 *  (NaN/Inf), LFD_E_DIMENSION (files that disagree), LFD_E_UNSUPPORTED
 *  (liblfd_interop.so not found, or a format it cannot read). */
LFD_API lfd_status lfd_dataset_import(const char* const* paths, uint32_t n_paths,
                                      const lfd_import_options* options, lfd_dataset** out);

/** Writes the dataset's complete episodes in `format` (not AUTO, not
 *  ROBOMIMIC) at `path`: a file, or for Minari a new directory. Everything
 *  the dataset holds (levels, end flags, fields, bounds, env spec,
 *  metadata) is kept, in the format's own keys where it has them and in an
 *  "lfd" JSON record otherwise, so lfd_dataset_import gives back the same
 *  dataset bit for bit. Atomic: a temporary beside `path`, then a rename;
 *  an existing non-empty Minari directory is refused. Experimental.
 *  Errors: LFD_E_INVALID_HANDLE, LFD_E_INVALID_ARGUMENT, LFD_E_IO,
 *  LFD_E_UNSUPPORTED (as lfd_dataset_import, or a discrete dataset in a
 *  format that has no place for it). */
LFD_API lfd_status lfd_dataset_export(const lfd_dataset* ds, uint32_t format, const char* path);

/* Boosting indicators and scopes (lfd_boost_options). */
#define LFD_BOOST_BY_LENGTH 0     /* success first, then shorter, then higher return */
#define LFD_BOOST_BY_RETURN 1     /* higher return */
#define LFD_BOOST_BY_SMOOTHNESS 2 /* success first, then smaller action changes, then return */
#define LFD_BOOST_BY_NONE 3       /* every rollout replaces */
#define LFD_BOOST_SCOPE_KEY 0     /* compete within the same goal / start (key) */
#define LFD_BOOST_SCOPE_GLOBAL 1  /* compete with the worst of the dataset */

/** Options of lfd_dataset_boost. */
typedef struct lfd_boost_options {
  uint32_t struct_size; /* sizeof(lfd_boost_options) */
  uint32_t by;          /* LFD_BOOST_BY_* */
  uint32_t scope;       /* LFD_BOOST_SCOPE_* */
  uint32_t episodes;    /* rollouts of the policy; 0 = as many as the dataset holds */
  uint64_t seed;        /* rollout i is reset with seed + i */
  double cell;          /* key grid in observation units (> 0) */
} lfd_boost_options;
#define LFD_BOOST_OPTIONS_INIT \
  {sizeof(lfd_boost_options), LFD_BOOST_BY_LENGTH, LFD_BOOST_SCOPE_KEY, 0, 0, 0.05}

/** What lfd_dataset_boost did. */
typedef struct lfd_boost_result {
  uint32_t struct_size; /* sizeof(lfd_boost_result) */
  uint32_t reserved;
  uint64_t candidates;  /* rollouts recorded */
  uint64_t replaced;    /* demonstrations replaced by a better rollout */
  uint64_t added;       /* rollouts of a key no demonstration had */
  uint64_t rejected;    /* rollouts not better than what they competed with */
} lfd_boost_result;

/** IRPO's boosting operator (docs/learners/irpo.md "Boosting"): rolls
 *  `policy` (NULL: the env's scripted expert) out deterministically for
 *  options->episodes episodes and lets each rollout replace the worst
 *  demonstration it competes with when it is better by options->by (or
 *  join the dataset when its key has none). The dataset is changed only
 *  when everything succeeded. Experimental until the ABI version that also
 *  brings the bulk dataset calls. Errors: LFD_E_INVALID_HANDLE,
 *  LFD_E_INVALID_ARGUMENT (NULL options, an unknown by or scope, cell <= 0),
 *  LFD_E_DIMENSION (the dataset does not fit the env), LFD_E_STATE (an open
 *  episode), LFD_E_UNSUPPORTED (no policy and no expert), LFD_E_CALLBACK,
 *  LFD_E_CANCELLED. */
LFD_API lfd_status lfd_dataset_boost(lfd_dataset* ds, const lfd_policy* policy, lfd_env* env,
                                     const lfd_boost_options* options, lfd_boost_result* out,
                                     lfd_progress_fn cb, void* user);

/** Writes `policy` as an ONNX model (docs/onnx.md) to `path`, atomically
 *  like every save: one graph, opset 13 (IR version 7), input "obs"
 *  [N, obs_dim] float32 (raw observations), output "action" [N, act_dim]
 *  float32, exactly what lfd_policy_act returns (a discrete policy's index
 *  as a float). The observation normalizer, the network "pi", a Gaussian
 *  head's mean, the tanh squash and the clip to the action bounds, and the
 *  categorical argmax are nodes of the graph. Policies that act by a
 *  procedure (LFD_ACT_PROCEDURE, e.g. VINS's shooting) are refused: their
 *  candidates come from a generator seeded by a hash of the observation,
 *  which no ONNX graph computes. Experimental until the interchange calls
 *  of the next ABI version settle. Thread-safe with lfd_policy_act* on the
 *  same policy. Errors: LFD_E_INVALID_HANDLE, LFD_E_INVALID_ARGUMENT (NULL
 *  or empty path), LFD_E_UNSUPPORTED (a procedure policy, naming it),
 *  LFD_E_IO (the file could not be written; it is left as it was). */
LFD_API lfd_status lfd_policy_export_onnx(const lfd_policy* policy, const char* path);

/** The same ONNX model as bytes, with the 1.2 buffer protocol (buf = NULL,
 *  capacity = 0 is a size query; LFD_E_BUFFER_TOO_SMALL with the size in
 *  *size_out). Errors: LFD_E_INVALID_HANDLE, LFD_E_INVALID_ARGUMENT (NULL
 *  size_out), LFD_E_UNSUPPORTED, LFD_E_BUFFER_TOO_SMALL. */
LFD_API lfd_status lfd_policy_export_onnx_memory(const lfd_policy* policy, void* buf,
                                                 size_t capacity, size_t* size_out);

/** The policy's networks as a JSON array, with the 1.2 buffer protocol: one
 *  object per network in the snapshot's order, e.g.
 *    [{"name":"pi","widths":[11,256,256,3],
 *      "activations":["relu","relu","identity"],"layer_norm":false,
 *      "parameters":69891}]
 *  where widths are the input and every layer's output size, activations
 *  one per layer ("identity", "tanh", "relu") and layer_norm true when any
 *  layer normalizes. `lfd info` prints it. Experimental until a structured
 *  form settles. Errors: LFD_E_INVALID_HANDLE, LFD_E_BUFFER_TOO_SMALL. */
LFD_API lfd_status lfd_policy_networks_json(const lfd_policy* policy, char* buf,
                                            size_t capacity, size_t* length_out);

/** Largest width or height lfd_env_render accepts. */
#define LFD_RENDER_MAX_SIZE 8192

/** Draws the current state of `env` as an RGB image: width x height pixels,
 *  3 bytes each (red, green, blue), rows from the top, written to rgb_out
 *  (width * height * 3 bytes). `camera` is NULL (or "") for the env's
 *  default view, or the name of a camera of the env. The env may be drawn
 *  before its first reset (its initial state) and after an episode ended
 *  (the final state); rendering never changes what the env does next.
 *  Which envs render: MuJoCo envs (mujoco:* tasks,
 *  lfd_mujoco_env_create_from_file, lfd_mujoco_env_attach), drawn by
 *  MuJoCo's own renderer on an offscreen OpenGL context that the env
 *  creates on its first render and frees with itself (EGL: Mesa's
 *  surfaceless platform, then EGL devices, then the default display; see
 *  docs/envs/mujoco.md "Rendering"); and host envs whose
 *  lfd_env_callbacks.render is set. Built-in and Bullet envs do not.
 *  Like the other env calls, one thread at a time per env; the GL context
 *  is made current on the calling thread for the length of the call, and
 *  the EGL context that was current before is restored.
 *  Experimental until the next ABI version.
 *  Errors: LFD_E_INVALID_HANDLE, LFD_E_BUSY, LFD_E_INVALID_ARGUMENT (NULL
 *  rgb_out, width or height 0 or above LFD_RENDER_MAX_SIZE),
 *  LFD_E_UNSUPPORTED (an env that does not render, naming those that do;
 *  no OpenGL context could be made, naming each way tried and why),
 *  LFD_E_NOT_FOUND (no such camera, listing the env's cameras),
 *  LFD_E_OUT_OF_MEMORY, LFD_E_CALLBACK (a host render callback failed). */
LFD_API lfd_status lfd_env_render(lfd_env* env, uint32_t width, uint32_t height,
                                  const char* camera, uint8_t* rgb_out);

/* ---- Scale-out: data-parallel training across processes (docs/scaleout.md) */

/** The collective operations of a data-parallel job, filled by the host
 *  (liblfd_mpi's lfd_mpi_collective_world fills it from MPI_COMM_WORLD; a
 *  host with its own communication — a job system, NCCL, Gloo, threads —
 *  fills it with its own). A learner given one becomes replica `rank` of
 *  `size`: every rank must make the same calls with the same config, and
 *  every operation is called by all ranks in the same order. Each callback
 *  returns LFD_OK or a non-zero status (it may leave its reason with
 *  lfd_set_error first); a failure makes the lfd call fail with
 *  LFD_E_CALLBACK naming the operation. Callbacks are called on the thread
 *  of the training call, never concurrently for one learner. They must
 *  not block forever when a peer is gone: time out or report the failure
 *  (MPI: the error handler MPI_ERRORS_RETURN). */
typedef struct lfd_collective {
  uint32_t struct_size; /* sizeof(lfd_collective) */
  uint32_t rank;        /* this replica, 0 .. size - 1; rank 0 is the one that writes */
  uint32_t size;        /* number of replicas, 1 .. LFD_COLLECTIVE_MAX_SIZE */
  uint32_t reserved;    /* 0 */
  void* user;           /* passed last to every callback */
  /* values[0..n) <- their sum over all ranks, in place; every rank must get
     the same bits (reduce to one rank, then broadcast, guarantees it) */
  lfd_status (*allreduce_sum_f32)(float* values, size_t n, void* user);
  lfd_status (*allreduce_sum_f64)(double* values, size_t n, void* user);
  /* bytes[0..n) of rank `root` copied to every rank, in place */
  lfd_status (*broadcast)(void* bytes, size_t n, uint32_t root, void* user);
  /* returns once every rank has called it */
  lfd_status (*barrier)(void* user);
} lfd_collective;
#define LFD_COLLECTIVE_INIT {sizeof(lfd_collective), 0, 1, 0, NULL, NULL, NULL, NULL, NULL}

/** Largest lfd_collective.size accepted. */
#define LFD_COLLECTIVE_MAX_SIZE 65536

/** Makes `learner` one replica of a data-parallel job over `collective`
 *  (copied in; `user` must stay valid while the learner trains). NULL, or
 *  size 1, is a single process again (bit for bit; nothing is called).
 *  Learners that can be replicated: "ppo", "trpo" and "bc"
 *  (docs/scaleout.md lists what the replicas share); any other refuses
 *  size > 1. Call it before training; a started learner (one loaded from a
 *  checkpoint) accepts only the rank and size it was trained with, and its
 *  first iteration then checks that every rank holds the same parameters.
 *  During training every rank starts from rank 0's parameters, averages
 *  gradients (trpo: also Fisher-vector products and line-search values)
 *  before each step, merges normalizer statistics exactly, and compares a
 *  parameter checksum after every iteration (a divergence is LFD_E_STATE
 *  on every rank). A failure on one rank (an env error, a cancel) reaches
 *  the others at the next collective: every rank's call fails, the others'
 *  with the failing rank's status and a message naming it; a pause on any
 *  rank pauses all after the same iteration. Steps count over all ranks
 *  (ppo's and trpo's total_steps are the job's env steps). Only rank 0
 *  writes the learning curve. Errors: LFD_E_INVALID_HANDLE, LFD_E_BUSY,
 *  LFD_E_INVALID_ARGUMENT (struct_size too small, size 0 or above
 *  LFD_COLLECTIVE_MAX_SIZE, rank not below size, reserved not 0, a NULL
 *  callback with size > 1), LFD_E_UNSUPPORTED (a learner that cannot be
 *  replicated), LFD_E_STATE (a started learner given another rank or
 *  size). */
LFD_API lfd_status lfd_learner_set_collective(lfd_learner* learner,
                                              const lfd_collective* collective);

#endif /* LFD_EXPERIMENTAL_API */

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* LFD_LFD_H_ */
