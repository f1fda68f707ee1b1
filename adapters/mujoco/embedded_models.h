// The task suite's MJCF files, embedded in the library at build time
// (embed_models.cmake writes the table from adapters/mujoco/models/*.xml).
#ifndef LFD_ADAPTERS_MUJOCO_EMBEDDED_MODELS_H_
#define LFD_ADAPTERS_MUJOCO_EMBEDDED_MODELS_H_

#include <cstddef>
#include <string>
#include <vector>

namespace lfd_mujoco {

struct EmbeddedModel {
  const char* name;           // file name, e.g. "hopper.xml"
  const unsigned char* data;  // `size` bytes, followed by a NUL
  size_t size;
};

// Generated table; kNumEmbeddedModels entries (the array has at least one
// element, an all-null one when there is no model).
extern const EmbeddedModel kEmbeddedModels[];
extern const size_t kNumEmbeddedModels;

// The entry named `file`, or NULL.
const EmbeddedModel* find_embedded_model(const std::string& file);
// Names of every embedded file, in table order.
std::vector<std::string> embedded_model_names();
// The text of an embedded file (for tools and benchmarks that hand the same
// XML to MuJoCo directly). Throws AdapterError(LFD_E_NOT_FOUND) naming the
// known files.
std::string embedded_model_text(const std::string& file);

}  // namespace lfd_mujoco

#endif  // LFD_ADAPTERS_MUJOCO_EMBEDDED_MODELS_H_
