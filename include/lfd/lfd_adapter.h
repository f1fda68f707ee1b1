/*
 * lfd_adapter.h -- the entry point of an adapter library (liblfd_<prefix>.so).
 *
 * lfd_env_create("mujoco:hopper", ...) loads liblfd_mujoco.so (from the
 * directories of LFD_ADAPTER_PATH, then beside liblfd), looks up the symbol
 * LFD_ADAPTER_ENTRY_SYMBOL and calls it once. The table it returns lists the
 * adapter's tasks and builds an env's callbacks (lfd_env_callbacks, the same
 * interface a host uses), which liblfd then wraps as an lfd_env. Adapters use
 * only the public headers; a host never calls this entry itself.
 *
 * The library stays loaded for the life of the process.
 */
#ifndef LFD_LFD_ADAPTER_H_
#define LFD_LFD_ADAPTER_H_

#include "lfd/lfd.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Version of the adapter entry table below. */
#define LFD_ADAPTER_ABI_VERSION 1

/** Name of the exported symbol, of type lfd_adapter_entry_fn. */
#define LFD_ADAPTER_ENTRY_SYMBOL "lfd_adapter_entry"

/** Bytes of the error message buffer create/describe receive. */
#define LFD_ADAPTER_ERROR_MAX 1024

typedef struct lfd_adapter_table {
  uint32_t struct_size;   /* sizeof(lfd_adapter_table) */
  uint32_t abi_version;   /* LFD_ADAPTER_ABI_VERSION */
  const char* prefix;     /* "mujoco": the spec prefix and library name */
  const char* tasks;      /* comma-separated task names: "hopper,walker2d,..." */
  /* Writes the task's option description (the lfd_env_describe text,
     NUL-terminated, at most `capacity` bytes) to buf. Returns LFD_OK, or a
     status with a message in err (LFD_ADAPTER_ERROR_MAX bytes). */
  lfd_status (*describe)(const char* task, char* buf, size_t capacity, char* err);
  /* Builds one env of `task` with options keys[i]=values[i] (i < n_options;
     an unknown key or bad value is LFD_E_CONFIG naming the valid keys).
     On LFD_OK fills *cb_out (whose pointers must stay valid until
     cb_out->destroy(*user_out)) and *user_out. Otherwise writes a specific
     message to err and returns LFD_E_NOT_FOUND, LFD_E_CONFIG, LFD_E_FORMAT,
     LFD_E_OUT_OF_MEMORY or LFD_E_INTERNAL, having allocated nothing. */
  lfd_status (*create)(const char* task, uint32_t n_options, const char* const* keys,
                       const char* const* values, lfd_env_callbacks* cb_out, void** user_out,
                       char* err);
} lfd_adapter_table;

/** Returns the adapter's table for liblfd's `lfd_abi_version`, or NULL if the
 *  adapter cannot serve it. Must not fail otherwise, and must be cheap. */
typedef const lfd_adapter_table* (*lfd_adapter_entry_fn)(uint32_t lfd_abi_version);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* LFD_LFD_ADAPTER_H_ */
