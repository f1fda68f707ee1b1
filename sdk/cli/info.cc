// `lfd info FILE`: summary of a dataset (.lfdd) or policy (.lfdp). The kind
// is found by loading: a file of the other kind fails with LFD_E_FORMAT.
#define LFD_EXPERIMENTAL_API  // lfd_policy_networks_json
#include <cstdio>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "handles.h"
#include "table.h"

namespace lfd::cli {

namespace {

// Every metadata key of an object, read with a lfd_*_metadata_key_at call.
template <typename H>
std::vector<std::string> metadata_keys(
    H* h, lfd_status (*key_at)(H*, uint32_t, char*, size_t, size_t*)) {
  return lfd::cpp::read_list(
      [&](uint32_t i, char* buf, size_t cap, size_t* len) { return key_at(h, i, buf, cap, len); });
}

const char* act_kind_name(uint32_t kind) {
  switch (kind) {
    case LFD_ACT_MEAN:
      return "mean";
    case LFD_ACT_ARGMAX:
      return "argmax";
    case LFD_ACT_PROCEDURE:
      return "procedure";
    default:
      return "unknown";
  }
}

int print_dataset(const std::string& path, const lfd_dataset* ds, bool json) {
  const struct lfd_dataset_info info = dataset_info(ds);
  std::vector<lfd_level_info> levels(info.num_levels);
  for (uint32_t i = 0; i < info.num_levels; ++i) {
    levels[i] = LFD_LEVEL_INFO_INIT;
    check(lfd_dataset_level_at(ds, i, &levels[i]));
  }
  std::vector<std::pair<std::string, std::string>> meta;
  for (const std::string& key : metadata_keys(ds, &lfd_dataset_metadata_key_at)) {
    if (auto value = dataset_metadata(ds, key)) meta.emplace_back(key, *value);
  }
  if (json) {
    nlohmann::json j = {
        {"file", path},
        {"kind", "dataset"},
        {"obs_dim", info.obs_dim},
        {"act_dim", info.act_dim},
        {"action_kind", info.action_kind == LFD_SPACE_DISCRETE ? "discrete" : "box"},
        {"n_actions", info.n_actions},
        {"episodes", info.episodes},
        {"steps", info.steps},
        {"num_fields", info.num_fields},
        {"mean_return", info.mean_return},
        {"success_rate", info.success_rate}};
    j["levels"] = nlohmann::json::array();
    for (const lfd_level_info& li : levels) {
      j["levels"].push_back({{"level", li.level},
                             {"episodes", li.episodes},
                             {"steps", li.steps},
                             {"mean_return", li.mean_return},
                             {"std_return", li.std_return},
                             {"success_rate", li.success_rate},
                             {"mean_length", li.mean_length}});
    }
    j["metadata"] = nlohmann::json::object();
    for (const auto& [key, value] : meta) j["metadata"][key] = value;
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }
  std::printf("%s: lfd dataset\n", path.c_str());
  std::printf("  observation  %u values, %u named field(s)\n", info.obs_dim, info.num_fields);
  std::printf("  action       %s\n",
              space_name(info.action_kind, info.act_dim, info.n_actions).c_str());
  std::printf("  episodes     %llu (%llu steps)\n", static_cast<unsigned long long>(info.episodes),
              static_cast<unsigned long long>(info.steps));
  std::printf("  return       %.2f mean, success %s\n", info.mean_return,
              percent(info.success_rate).c_str());
  if (!levels.empty()) {
    Table table({"level", "episodes", "steps", "success", "return (mean \u00b1 std)", "length"});
    for (const lfd_level_info& li : levels) {
      table.add_row({li.level < 0 ? "unknown" : std::to_string(li.level),
                     std::to_string(li.episodes), std::to_string(li.steps),
                     percent(li.success_rate), mean_std(li.mean_return, li.std_return),
                     format("%.1f", li.mean_length)});
    }
    std::printf("  quality levels (0 = best):\n%s", table.render("    ").c_str());
  }
  if (!meta.empty()) {
    std::printf("  metadata:\n");
    for (const auto& [key, value] : meta) std::printf("    %s = %s\n", key.c_str(), value.c_str());
  }
  return 0;
}

// The networks' shapes, as lfd_policy_networks_json gives them.
nlohmann::json networks_of(const lfd_policy* policy) {
  const std::string text = *lfd::cpp::read_string(
      [&](char* b, size_t c, size_t* n) { return lfd_policy_networks_json(policy, b, c, n); });
  return nlohmann::json::parse(text);
}

// "11 -> 256 -> 256 -> 3, relu relu identity, layer norm".
std::string network_line(const nlohmann::json& n) {
  std::string widths, acts;
  for (const auto& w : n["widths"]) widths += (widths.empty() ? "" : " -> ") + w.dump();
  for (const auto& a : n["activations"])
    acts += (acts.empty() ? "" : " ") + a.get<std::string>();
  return widths + " (" + acts + (n["layer_norm"].get<bool>() ? "; layer norm" : "") + "), " +
         n["parameters"].dump() + " parameters";
}

int print_policy(const std::string& path, const lfd_policy* policy, bool json) {
  const struct lfd_policy_info info = policy_info(policy);
  const nlohmann::json networks = networks_of(policy);
  std::vector<std::pair<std::string, std::string>> meta;
  for (const std::string& key : metadata_keys(policy, &lfd_policy_metadata_key_at)) {
    if (auto value = policy_metadata(policy, key)) meta.emplace_back(key, *value);
  }
  if (json) {
    nlohmann::json j = {
        {"file", path},
        {"kind", "policy"},
        {"algorithm", info.algorithm},
        {"obs_dim", info.obs_dim},
        {"act_dim", info.act_dim},
        {"action_kind", info.action_kind == LFD_SPACE_DISCRETE ? "discrete" : "box"},
        {"n_actions", info.n_actions},
        {"act_kind", act_kind_name(info.act_kind)},
        {"num_networks", info.num_networks},
        {"num_parameters", info.num_parameters},
        {"networks", networks}};
    j["metadata"] = nlohmann::json::object();
    for (const auto& [key, value] : meta) j["metadata"][key] = value;
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }
  std::printf("%s: lfd policy\n", path.c_str());
  std::printf("  algorithm    %s\n", info.algorithm);
  std::printf("  observation  %u values\n", info.obs_dim);
  std::printf("  action       %s, chosen by %s\n",
              space_name(info.action_kind, info.act_dim, info.n_actions).c_str(),
              act_kind_name(info.act_kind));
  std::printf("  networks     %u (%llu parameters)\n", info.num_networks,
              static_cast<unsigned long long>(info.num_parameters));
  for (const auto& n : networks)
    std::printf("    %-10s %s\n", n["name"].get<std::string>().c_str(), network_line(n).c_str());
  // What it was trained on, when the learner recorded it.
  const auto meta_value = [&](const std::string& key) -> std::string {
    for (const auto& [k, v] : meta)
      if (k == key) return v;
    return "";
  };
  if (!meta_value("train_data").empty())
    std::printf("  trained on   %s\n", meta_value("train_data").c_str());
  if (!meta_value("env").empty()) std::printf("  env          %s\n", meta_value("env").c_str());
  if (!meta.empty()) {
    std::printf("  metadata:\n");
    for (const auto& [key, value] : meta) std::printf("    %s = %s\n", key.c_str(), value.c_str());
  }
  return 0;
}

}  // namespace

int run_info(const InfoOptions& o) {
  const bool policy_first =
      o.file.size() >= 5 && o.file.compare(o.file.size() - 5, 5, ".lfdp") == 0;
  lfd_dataset* ds = nullptr;
  lfd_policy* policy = nullptr;
  std::string first_error;
  for (int attempt = 0; attempt < 2; ++attempt) {
    const bool as_policy = (attempt == 0) == policy_first;
    const lfd_status status = as_policy ? lfd_policy_load(o.file.c_str(), &policy)
                                        : lfd_dataset_load(o.file.c_str(), &ds);
    if (status == LFD_OK) {
      if (as_policy) return print_policy(o.file, Policy(policy).get(), o.json);
      return print_dataset(o.file, Dataset(ds).get(), o.json);
    }
    // Only a format mismatch means "maybe the other kind"; a missing or
    // unreadable file is reported as it is.
    if (status != LFD_E_FORMAT) check(status);
    const std::string message = lfd_last_error();
    if (!first_error.empty()) first_error += "; ";
    first_error += std::string(as_policy ? "as a policy: " : "as a dataset: ") + message;
  }
  // Neither: maybe a learner checkpoint, which the API can load but not describe.
  lfd_learner* learner = nullptr;
  const lfd_status status = lfd_learner_load_checkpoint(o.file.c_str(), &learner);
  if (status == LFD_OK) {
    Learner owned(learner);
    if (o.json) {
      const nlohmann::json j = {{"file", o.file}, {"kind", "checkpoint"}};
      std::printf("%s\n", j.dump(2).c_str());
    } else {
      std::printf("%s: lfd learner checkpoint (resume with: lfd train --resume %s -o OUT.lfdp)\n",
                  o.file.c_str(), o.file.c_str());
    }
    return 0;
  }
  throw Failure(
      LFD_E_FORMAT,
      "'" + o.file + "' is not a valid lfd dataset, policy or checkpoint (" + first_error + ")");
}

}  // namespace lfd::cli
