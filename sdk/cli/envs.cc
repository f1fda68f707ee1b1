// `lfd envs` and `lfd version`.
#include <cstdio>
#include <cstring>

#include "commands.h"
#include "handles.h"
#include "table.h"

namespace lfd::cli {

namespace {

// A task's options with defaults.
std::string describe(const std::string& spec) { return lfd::cpp::describe_env(spec); }

// The choices of the task's "reward" and "actions" options, from
// a task description ("reward=dense (dense|sparse_progress): ...").
std::string variants(const std::string& description) {
  std::string out;
  for (const std::string& raw : split(description, ';')) {
    const size_t start = raw.find_first_not_of(' ');
    if (start == std::string::npos) continue;
    const std::string entry = raw.substr(start);
    for (const char* key : {"reward=", "actions="}) {
      if (entry.compare(0, std::strlen(key), key) != 0) continue;
      const size_t open = entry.find('('), close = entry.find(')');
      if (open == std::string::npos || close == std::string::npos) continue;
      if (!out.empty()) out += " ";
      out += std::string(key) + entry.substr(open + 1, close - open - 1);
    }
  }
  return out.empty() ? "-" : out;
}

}  // namespace

int run_envs(bool verbose) {
  Table table({"spec", "obs", "action", "horizon", "expert", "variants", "fields"});
  std::string options;
  int available = 0;
  for (const std::string& spec_text : task_specs()) {
    const char* spec = spec_text.c_str();
    lfd_env* raw = nullptr;
    const lfd_status status = lfd_env_create(spec, nullptr, &raw);
    if (status != LFD_OK) {
      std::fprintf(stderr, "lfd: warning: %s: %s: %s\n", spec, lfd_status_name(status),
                   lfd_last_error());
      continue;
    }
    Env env(raw);
    const struct lfd_env_info info = env_info(env.get());
    std::string fields;
    for (const lfd::cpp::Field& f : env.fields()) {
      if (!fields.empty()) fields += " ";
      fields += format("%s[%u:%u]", f.name.c_str(), f.offset, f.offset + f.size);
    }
    std::string action = space_name(info.action_kind, info.act_dim, info.n_actions);
    if (info.action_kind == LFD_SPACE_BOX && info.has_bounds) {
      std::vector<float> low(info.act_dim), high(info.act_dim);
      check(lfd_env_action_bounds(env.get(), low.data(), high.data()));
      action += format(" [%g, %g]", low[0], high[0]);
      if (info.act_dim > 1) action += "...";
    }
    const std::string description = describe(spec_text);
    table.add_row({spec, std::to_string(info.obs_dim), action,
                   info.horizon ? std::to_string(info.horizon) : "none",
                   info.has_expert ? "yes" : "no", variants(description),
                   fields.empty() ? "-" : fields});
    if (verbose) options += spec_text + ": " + description + "\n";
    ++available;
  }
  std::printf("%s", table.render().c_str());
  if (verbose) std::printf("\noptions (key=default):\n%s", options.c_str());
  if (available == 0) throw Failure(LFD_E_NOT_FOUND, "no environment could be created");
  return 0;
}

int run_version() {
  const uint32_t v = lfd_version();
  std::printf("lfd %d.%d.%d (liblfd %u.%u.%u, ABI %u)\n", LFD_VERSION_MAJOR, LFD_VERSION_MINOR,
              LFD_VERSION_PATCH, v / 1000000, (v / 1000) % 1000, v % 1000, lfd_abi_version());
  return 0;
}

}  // namespace lfd::cli
