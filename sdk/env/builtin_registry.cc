#include "env/builtin_registry.h"

#include <cmath>
#include <cstdlib>

#include "core/error.h"
#include "env/builtin_mountain_car.h"
#include "env/builtin_pendulum.h"
#include "env/builtin_point_reach.h"

namespace lfd {

const std::vector<BuiltinTask>& builtin_tasks() {
  static const std::vector<BuiltinTask> tasks = {
      {"mountain_car", &make_mountain_car},
      {"pendulum", &make_pendulum},
      {"point_reach", &make_point_reach},
  };
  return tasks;
}

std::unique_ptr<Env> make_builtin_env(const std::string& name, const Config& cfg) {
  for (const auto& t : builtin_tasks())
    if (name == t.name) return t.make(cfg);
  std::string known;
  for (const auto& t : builtin_tasks()) known += (known.empty() ? "builtin:" : ", builtin:") +
                                                 std::string(t.name);
  fail(LFD_E_NOT_FOUND, "no built-in environment 'builtin:%s'; known: %s", name.c_str(),
       known.c_str());
}

std::string builtin_spec_name(const std::string& name, const Config& non_default) {
  std::string s = "builtin:" + name;
  char sep = '?';
  for (const auto& kv : non_default) {
    s += sep + kv.first + "=" + kv.second;
    sep = '&';
  }
  return s;
}

std::string builtin_config_owner(const std::string& name) {
  return "env 'builtin:" + name + "'";
}

double wrap_angle(double theta) {
  const double two_pi = 6.283185307179586476925;
  double w = std::fmod(theta + 3.14159265358979323846, two_pi);
  if (w < 0.0) w += two_pi;
  return w - 3.14159265358979323846;
}

}  // namespace lfd
