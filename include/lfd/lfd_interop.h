/*
 * lfd_interop.h -- the entry point of liblfd_interop.so, the library that
 * reads and writes other ecosystems' demonstration files (Minari, D4RL,
 * robomimic, NPZ, CSV; docs/interop.md).
 *
 * Hosts do not call this library: they call lfd_dataset_import and
 * lfd_dataset_export (lfd.h, experimental section), and liblfd loads
 * liblfd_interop.so on first use -- from the directories of
 * LFD_ADAPTER_PATH, then beside liblfd, as it loads adapters -- looks up
 * LFD_INTEROP_ENTRY_SYMBOL and calls it once. That keeps libhdf5 out of
 * every process that never imports, and gives import errors the same
 * channel as every other call (lfd_last_error). The library uses only
 * lfd.h's calls to build and read datasets.
 *
 * The library stays loaded for the life of the process.
 */
#ifndef LFD_LFD_INTEROP_H_
#define LFD_LFD_INTEROP_H_

#define LFD_EXPERIMENTAL_API
#include "lfd/lfd.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Version of the entry table below. */
#define LFD_INTEROP_ABI_VERSION 1

/** Name of the exported symbol, of type lfd_interop_entry_fn. */
#define LFD_INTEROP_ENTRY_SYMBOL "lfd_interop_entry"

/** Bytes of the error message buffer the calls receive. */
#define LFD_INTEROP_ERROR_MAX 1024

typedef struct lfd_interop_table {
  uint32_t struct_size; /* sizeof(lfd_interop_table) */
  uint32_t abi_version; /* LFD_INTEROP_ABI_VERSION */
  const char* formats;  /* comma-separated names: "minari,d4rl,robomimic,npz,csv" */
  /* lfd_dataset_import's work; the arguments are already checked (paths
     non-NULL, n_paths >= 1, options complete). On failure writes a message
     to err (LFD_INTEROP_ERROR_MAX bytes) and returns the status. */
  lfd_status (*import_files)(const char* const* paths, uint32_t n_paths,
                             const lfd_import_options* options, lfd_dataset** out, char* err);
  /* lfd_dataset_export's work, arguments checked as above. */
  lfd_status (*export_file)(const lfd_dataset* ds, uint32_t format, const char* path, char* err);
} lfd_interop_table;

/** Returns the table for liblfd's `lfd_abi_version`, or NULL if this
 *  library cannot serve it. Never fails otherwise; cheap. */
typedef const lfd_interop_table* (*lfd_interop_entry_fn)(uint32_t lfd_abi_version);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* LFD_LFD_INTEROP_H_ */
