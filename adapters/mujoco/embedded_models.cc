#include "embedded_models.h"

#include <cstring>

#include "adapter_error.h"

namespace lfd_mujoco {

const EmbeddedModel* find_embedded_model(const std::string& file) {
  for (size_t i = 0; i < kNumEmbeddedModels; ++i)
    if (file == kEmbeddedModels[i].name) return &kEmbeddedModels[i];
  return nullptr;
}

std::vector<std::string> embedded_model_names() {
  std::vector<std::string> names;
  for (size_t i = 0; i < kNumEmbeddedModels; ++i) names.emplace_back(kEmbeddedModels[i].name);
  return names;
}

std::string embedded_model_text(const std::string& file) {
  const EmbeddedModel* e = find_embedded_model(file);
  if (e == nullptr) {
    std::string known;
    for (const std::string& n : embedded_model_names()) known += (known.empty() ? "" : ", ") + n;
    lfd_adapter::raise(LFD_E_NOT_FOUND, "no embedded MuJoCo model '%s'; embedded: %s",
                       file.c_str(), known.empty() ? "(none)" : known.c_str());
  }
  return std::string(reinterpret_cast<const char*>(e->data), e->size);
}

}  // namespace lfd_mujoco
