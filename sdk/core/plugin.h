// Finding and loading lfd's on-demand libraries (liblfd_<name>.so: the
// simulator adapters and liblfd_interop): each directory of
// LFD_ADAPTER_PATH (':'-separated), then the directory liblfd itself was
// loaded from. A loaded library stays loaded for the life of the process.
#ifndef LFD_SDK_CORE_PLUGIN_H_
#define LFD_SDK_CORE_PLUGIN_H_

#include <string>
#include <vector>

namespace lfd {

// The directories searched, in order.
std::vector<std::string> plugin_search_dirs();

struct LoadedPlugin {
  std::string path;       // the file that was loaded
  void* entry = nullptr;  // the entry symbol
};

// Loads liblfd_<name>.so(.1) from the first search directory that has one
// and looks up `symbol`. LFD_E_UNSUPPORTED when no directory has it ("<hint>
// needs the <kind> library liblfd_<name>.so, which was not found in <dirs>"),
// when the loader refused every file (with dlerror's words), or when the
// library lacks `symbol`.
LoadedPlugin load_plugin(const std::string& name, const char* symbol, const std::string& kind,
                         const std::string& hint);

// The directory-listing counterpart: <name> of every liblfd_<name>.so(.1)
// in the search directories whose name is plain ([a-z0-9_-]+), sorted.
std::vector<std::string> installed_plugin_names();

}  // namespace lfd

#endif  // LFD_SDK_CORE_PLUGIN_H_
