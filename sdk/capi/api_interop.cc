// lfd_dataset_import / lfd_dataset_export (experimental): the argument
// checks here, the formats in liblfd_interop.so (interop/), loaded on first
// use through the same search as the adapters (core/plugin.h).
#define LFD_EXPERIMENTAL_API

#include <mutex>
#include <string>

#include "capi/objects.h"
#include "core/plugin.h"
#include "core/versioned_struct.h"
#include "lfd/lfd_interop.h"

using namespace lfd;
using namespace lfd::capi;

namespace {

constexpr lfd_import_options kImportDefaults = LFD_IMPORT_OPTIONS_INIT;

const lfd_interop_table& interop() {
  static std::mutex mutex;
  static const lfd_interop_table* table = nullptr;  // the library stays loaded
  std::lock_guard<std::mutex> lock(mutex);
  if (table != nullptr) return *table;
  LoadedPlugin lib = load_plugin("interop", LFD_INTEROP_ENTRY_SYMBOL, "interop",
                                 "importing and exporting datasets");
  const lfd_interop_table* t =
      reinterpret_cast<lfd_interop_entry_fn>(lib.entry)(LFD_ABI_VERSION);
  if (t == nullptr || t->struct_size < sizeof(lfd_interop_table) ||
      t->abi_version != LFD_INTEROP_ABI_VERSION || t->import_files == nullptr ||
      t->export_file == nullptr)
    fail(LFD_E_UNSUPPORTED, "%s does not serve this liblfd (ABI %d, interop table version %d)",
         lib.path.c_str(), LFD_ABI_VERSION, LFD_INTEROP_ABI_VERSION);
  table = t;
  return *t;
}

const char* format_name(uint32_t f) {
  static const char* kNames[] = {"auto", "minari", "d4rl", "robomimic", "npz", "csv"};
  return f <= LFD_FORMAT_CSV ? kNames[f] : "?";
}

// The library's status and message, with the codes this call documents.
void rethrow(lfd_status rc, char* err, const char* what) {
  err[LFD_INTEROP_ERROR_MAX - 1] = '\0';
  const bool known = rc == LFD_E_INVALID_ARGUMENT || rc == LFD_E_IO || rc == LFD_E_FORMAT ||
                     rc == LFD_E_NUMERIC || rc == LFD_E_DIMENSION || rc == LFD_E_UNSUPPORTED ||
                     rc == LFD_E_OUT_OF_MEMORY || rc == LFD_E_INVALID_HANDLE;
  fail(known ? rc : LFD_E_INTERNAL, "%s", err[0] ? err : what);
}

}  // namespace

extern "C" {

LFD_API lfd_status lfd_dataset_import(const char* const* paths, uint32_t n_paths,
                                      const lfd_import_options* options, lfd_dataset** out) {
  return guard("lfd_dataset_import", [&] {
    require_arg(out, "out");
    require_arg(paths, "paths");
    if (n_paths == 0) fail(LFD_E_INVALID_ARGUMENT, "n_paths is 0; give at least one file");
    for (uint32_t i = 0; i < n_paths; ++i)
      if (paths[i] == nullptr || paths[i][0] == '\0')
        fail(LFD_E_INVALID_ARGUMENT, "paths[%u] is %s", i, paths[i] ? "empty" : "NULL");
    const lfd_import_options o =
        options ? read_versioned(*options, sizeof(lfd_import_options), kImportDefaults, "options")
                : kImportDefaults;
    if (o.format > LFD_FORMAT_CSV)
      fail(LFD_E_INVALID_ARGUMENT,
           "options->format is %u; expected LFD_FORMAT_AUTO, _MINARI, _D4RL, _ROBOMIMIC, _NPZ or "
           "_CSV (0..5)", o.format);
    if (o.level < -1 || o.level > 1000)
      fail(LFD_E_INVALID_ARGUMENT, "options->level is %d; expected -1..1000", o.level);
    const lfd_interop_table& t = interop();
    char err[LFD_INTEROP_ERROR_MAX] = {0};
    lfd_dataset* ds = nullptr;
    const lfd_status rc = t.import_files(paths, n_paths, &o, &ds, err);
    if (rc != LFD_OK) {
      lfd_dataset_destroy(ds);
      rethrow(rc, err, "the interop library refused the import without a message");
    }
    *out = ds;
  });
}

LFD_API lfd_status lfd_dataset_export(const lfd_dataset* ds, uint32_t format, const char* path) {
  return guard("lfd_dataset_export", [&] {
    {
      // Checked here, released before the library reads it through lfd.h.
      auto h = lookup<Dataset>(ds, Kind::kDataset, Access::kShared, "ds");
    }
    require_arg(path, "path");
    if (path[0] == '\0') fail(LFD_E_INVALID_ARGUMENT, "path is empty");
    if (format == LFD_FORMAT_AUTO || format == LFD_FORMAT_ROBOMIMIC || format > LFD_FORMAT_CSV)
      fail(format == LFD_FORMAT_ROBOMIMIC ? LFD_E_UNSUPPORTED : LFD_E_INVALID_ARGUMENT,
           "format is %u (%s); export writes LFD_FORMAT_MINARI, _D4RL, _NPZ or _CSV", format,
           format_name(format));
    const lfd_interop_table& t = interop();
    char err[LFD_INTEROP_ERROR_MAX] = {0};
    const lfd_status rc = t.export_file(ds, format, path, err);
    if (rc != LFD_OK) rethrow(rc, err, "the interop library refused the export without a message");
  });
}

}  // extern "C"
