#include "env/env_factory.h"

#include "core/error.h"
#include "env/builtin_registry.h"

namespace lfd {

namespace {

// Prefixes and names become library and task names: keep them plain.
bool valid_word(const std::string& s) {
  if (s.empty() || s.size() > 64) return false;
  for (char c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-'))
      return false;
  return true;
}

}  // namespace

ParsedEnvSpec parse_env_spec(const std::string& spec) {
  ParsedEnvSpec p;
  const size_t q = spec.find('?');
  const std::string head = spec.substr(0, q);
  const size_t colon = head.find(':');
  if (colon == std::string::npos)
    fail(LFD_E_INVALID_ARGUMENT,
         "env spec '%s' has no prefix; expected 'prefix:name', e.g. 'builtin:point_reach'",
         spec.c_str());
  p.prefix = head.substr(0, colon);
  p.name = head.substr(colon + 1);
  if (!valid_word(p.prefix))
    fail(LFD_E_INVALID_ARGUMENT,
         "env spec '%s': prefix '%s' must be 1..64 characters of [a-z0-9_-]", spec.c_str(),
         p.prefix.c_str());
  if (!valid_word(p.name))
    fail(LFD_E_INVALID_ARGUMENT,
         "env spec '%s': name '%s' must be 1..64 characters of [a-z0-9_-]", spec.c_str(),
         p.name.c_str());
  if (q != std::string::npos) {
    try {
      parse_config_text(spec.substr(q + 1), p.options);
    } catch (const Error& e) {
      fail(LFD_E_INVALID_ARGUMENT, "env spec '%s': %s", spec.c_str(), e.what());
    }
  }
  return p;
}

std::unique_ptr<Env> make_adapter_env(const std::string& prefix, const std::string& name,
                                      const Config& options) {
  fail(LFD_E_UNSUPPORTED,
       "environment '%s:%s' needs the adapter library liblfd_%s.so, which is not available "
       "in this build",
       prefix.c_str(), name.c_str(), prefix.c_str());
}

std::unique_ptr<Env> make_env(const std::string& spec, const Config& cfg) {
  ParsedEnvSpec p = parse_env_spec(spec);
  Config merged = cfg;
  for (const auto& kv : p.options) merged[kv.first] = kv.second;
  if (p.prefix == "builtin") return make_builtin_env(p.name, merged);
  return make_adapter_env(p.prefix, p.name, merged);
}

std::vector<std::string> builtin_env_names() {
  std::vector<std::string> names;
  for (const auto& t : builtin_tasks()) names.push_back(std::string("builtin:") + t.name);
  return names;
}

}  // namespace lfd
