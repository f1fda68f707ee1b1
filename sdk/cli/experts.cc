#include "experts.h"

#include <unistd.h>

#include <cstdlib>

#include "table.h"

namespace lfd::cli {

std::string default_experts_dir() {
  if (const char* env = std::getenv("LFD_EXPERTS_DIR"); env != nullptr && *env != '\0') {
    return env;
  }
  // Relative to this executable, so a moved install keeps its experts: an
  // install has bin/lfd and share/lfd/experts; a build tree has bin/lfd and
  // share/lfd/experts too (a link the build makes to the checkout's experts/).
  // No path of the build or the checkout is compiled in.
  char self[4096];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) return "share/lfd/experts";
  std::string exe(self, static_cast<size_t>(n));
  const size_t slash = exe.rfind('/');
  const std::string bin = slash == std::string::npos ? "." : exe.substr(0, slash);
  return bin + "/../share/lfd/experts";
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
