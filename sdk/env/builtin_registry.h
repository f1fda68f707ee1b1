// The table of built-in tasks (pure C++, no simulator) behind the "builtin:"
// prefix of make_env, and small helpers the tasks share.
#ifndef LFD_SDK_ENV_BUILTIN_REGISTRY_H_
#define LFD_SDK_ENV_BUILTIN_REGISTRY_H_

#include <memory>
#include <string>
#include <vector>

#include "core/config.h"
#include "env/env.h"

namespace lfd {

struct BuiltinTask {
  const char* name;  // without the prefix: "point_reach"
  std::unique_ptr<Env> (*make)(const Config& cfg);
};

// Every built-in task, sorted by name.
const std::vector<BuiltinTask>& builtin_tasks();

// Creates builtin task `name` (no prefix) with options `cfg`. Throws
// LFD_E_NOT_FOUND listing the known tasks, LFD_E_CONFIG for bad options.
std::unique_ptr<Env> make_builtin_env(const std::string& name, const Config& cfg);

// "builtin:NAME" followed by "?k=v&k2=v2" for the options in `non_default`
// (key order), or nothing when it is empty: the canonical EnvSpec::name.
std::string builtin_spec_name(const std::string& name, const Config& non_default);


// The owner string tasks give their ConfigReader: "env 'builtin:NAME'".
std::string builtin_config_owner(const std::string& name);

// theta wrapped into [-pi, pi).
double wrap_angle(double theta);

}  // namespace lfd

#endif  // LFD_SDK_ENV_BUILTIN_REGISTRY_H_
