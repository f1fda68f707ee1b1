// Parsing of env specs ("prefix:name?key=value&...") and the dispatch behind
// make_env (declared in env/env.h).
#ifndef LFD_SDK_ENV_ENV_FACTORY_H_
#define LFD_SDK_ENV_ENV_FACTORY_H_

#include <memory>
#include <string>

#include "core/config.h"
#include "env/env.h"

namespace lfd {

struct ParsedEnvSpec {
  std::string prefix;  // "builtin", "mujoco", ...
  std::string name;    // "point_reach"
  Config options;      // the query keys, '&' or ';' separated
};

// Splits a spec. Throws LFD_E_INVALID_ARGUMENT naming the problem (no ':',
// empty or malformed prefix/name, a malformed key=value pair).
ParsedEnvSpec parse_env_spec(const std::string& spec);

// The one place adapter libraries (liblfd_PREFIX.so) will be loaded. This
// build has none: always throws LFD_E_UNSUPPORTED naming the library.

}  // namespace lfd

#endif  // LFD_SDK_ENV_ENV_FACTORY_H_
