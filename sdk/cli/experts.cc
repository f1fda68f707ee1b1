#include "experts.h"

#include <cstdlib>

#include "table.h"

namespace lfd::cli {

std::string default_experts_dir() {
  if (const char* env = std::getenv("LFD_EXPERTS_DIR"); env != nullptr && *env != '\0') {
    return env;
  }
  const std::string source = LFD_CLI_SOURCE_EXPERTS_DIR;
  if (file_exists(source)) return source;
  return LFD_CLI_INSTALLED_EXPERTS_DIR;
}

std::string expert_file_name(const std::string& env_spec, uint64_t at_steps) {
  std::string task = env_spec.substr(0, env_spec.find('?'));
  for (char& c : task) {
    if (c == ':' || c == '/' || c == '\\') c = '_';
  }
  if (at_steps > 0) task += "@" + std::to_string(at_steps);
  return task + ".lfdp";
}

std::string find_expert(const std::string& dir, const std::string& env_spec,
                        uint64_t at_steps) {
  const std::string path = dir + "/" + expert_file_name(env_spec, at_steps);
  return file_exists(path) ? path : std::string();
}

}  // namespace lfd::cli
