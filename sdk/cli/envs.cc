// `lfd envs` and `lfd version`.
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>
#include <vector>

#include "commands.h"
#include "experts.h"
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

int run_envs(bool verbose, bool json) {
  // The short table fits 100 columns; -v adds the variants, the fields and every option.
  Table table(verbose ? std::vector<std::string>{"spec", "obs", "action", "horizon", "expert",
                                                 "variants", "fields"}
                      : std::vector<std::string>{"spec", "obs", "action", "horizon", "expert"});
  nlohmann::json list = nlohmann::json::array();
  std::string options;
  const std::string experts_dir = default_experts_dir();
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
    nlohmann::json field_list = nlohmann::json::array();
    for (const lfd::cpp::Field& f : env.fields()) {
      if (!fields.empty()) fields += " ";
      fields += format("%s[%u:%u]", f.name.c_str(), f.offset, f.offset + f.size);
      field_list.push_back({{"name", f.name}, {"offset", f.offset}, {"size", f.size}});
    }
    std::string action = space_name(info.action_kind, info.act_dim, info.n_actions);
    nlohmann::json action_json = {
        {"kind", info.action_kind == LFD_SPACE_DISCRETE ? "discrete" : "box"},
        {"dim", info.act_dim}};
    if (info.action_kind == LFD_SPACE_DISCRETE) action_json["n"] = info.n_actions;
    if (info.action_kind == LFD_SPACE_BOX && info.has_bounds) {
      std::vector<float> low(info.act_dim), high(info.act_dim);
      check(lfd_env_action_bounds(env.get(), low.data(), high.data()));
      action += format(" [%g, %g]", low[0], high[0]);
      if (info.act_dim > 1) action += "...";
      action_json["low"] = low;
      action_json["high"] = high;
    }
    // What `lfd demos generate --levels expert` uses: a committed PPO snapshot
    // when there is one, else the task's scripted controller.
    const std::string snapshot = find_expert(experts_dir, spec_text);
    const std::string expert = !snapshot.empty() ? "snapshot" : info.has_expert ? "scripted" : "-";
    const std::string description = describe(spec_text);
    std::vector<std::string> row = {spec, std::to_string(info.obs_dim), action,
                                    info.horizon ? std::to_string(info.horizon) : "none", expert};
    if (verbose) {
      row.push_back(variants(description));
      row.push_back(fields.empty() ? "-" : fields);
      options += spec_text + ": " + description + "\n";
    }
    table.add_row(row);
    list.push_back({{"spec", spec_text},
                    {"obs_dim", info.obs_dim},
                    {"action", action_json},
                    {"horizon", info.horizon},
                    {"expert", expert == "-" ? "none" : expert},
                    {"expert_file", snapshot},
                    {"scripted_expert", info.has_expert != 0},
                    {"variants", variants(description)},
                    {"fields", field_list},
                    {"options", description}});
    ++available;
  }
  if (available == 0) throw Failure(LFD_E_NOT_FOUND, "no environment could be created");
  if (json) {
    std::printf("%s\n", list.dump(2).c_str());
    return 0;
  }
  std::printf("%s", table.render().c_str());
  if (verbose) std::printf("\noptions (key=default):\n%s", options.c_str());
  return 0;
}

int run_version() {
  const uint32_t v = lfd_version();
  std::printf("lfd %d.%d.%d (liblfd %u.%u.%u, ABI %u)\n", LFD_VERSION_MAJOR, LFD_VERSION_MINOR,
              LFD_VERSION_PATCH, v / 1000000, (v / 1000) % 1000, v % 1000, lfd_abi_version());
  return 0;
}

}  // namespace lfd::cli
