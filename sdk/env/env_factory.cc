#include "env/env_factory.h"

#include "core/error.h"
#include "env/adapter_loader.h"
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

std::unique_ptr<Env> make_env(const std::string& spec, const Config& cfg) {
  ParsedEnvSpec p = parse_env_spec(spec);
  Config merged = cfg;
  for (const auto& kv : p.options) merged[kv.first] = kv.second;
  if (p.prefix == "builtin") return make_builtin_env(p.name, merged);
  return make_adapter_env(p.prefix, p.name, merged);
}

std::string describe_env(const std::string& spec) {
  ParsedEnvSpec p = parse_env_spec(spec);
  if (p.prefix != "builtin") return describe_adapter_task(p.prefix, p.name);
  OptionCatalog catalog;
  make_builtin_env(p.name, Config());
  return catalog.text();
}

std::vector<std::string> env_names() {
  std::vector<std::string> names = builtin_env_names();
  for (const std::string& prefix : installed_adapter_prefixes()) {
    try {
      for (const std::string& t : load_adapter(prefix).tasks) names.push_back(prefix + ":" + t);
    } catch (const Error&) {
      // A library that does not load is left out of the list; creating one of
      // its envs reports why.
    }
  }
  return names;
}

std::vector<std::string> builtin_env_names() {
  std::vector<std::string> names;
  for (const auto& t : builtin_tasks()) names.push_back(std::string("builtin:") + t.name);
  return names;
}

}  // namespace lfd
