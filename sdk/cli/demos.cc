// `lfd demos generate`: one dataset of graded quality, level i recorded from
// the i-th level spec (docs/demos.md has the grammar), and `lfd demos stats`:
// return and success per level, with how each level was made; `lfd demos
// boost`: IRPO's boosting operator (lfd_dataset_boost, experimental).
#define LFD_EXPERIMENTAL_API
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <optional>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "experts.h"
#include "handles.h"
#include "progress_printer.h"
#include "table.h"

namespace lfd::cli {

namespace {

constexpr const char* kGrammar =
    "expected SOURCE[+noise=SIGMA][+eps=EPS], SOURCE one of expert, scripted, expert@STEPS, "
    "random, or a policy file ending in .lfdp (docs/demos.md)";

// Level i's episode j is reset with seed + i * kLevelSeedStride + j: a level
// tries at most 2^32 - 1 episodes (max_attempts is 32-bit), so levels never
// share an episode seed.
constexpr uint64_t kLevelSeedStride = uint64_t{1} << 32;

enum class Source { kExpert, kScripted, kExpertAt, kRandom, kFile };

struct LevelSpec {
  std::string text;
  Source source = Source::kExpert;
  uint64_t at_steps = 0;  // kExpertAt
  std::string path;       // kFile
  float noise = 0.0f;
  float eps = 0.0f;
};

[[noreturn]] void bad_spec(const std::string& spec, const std::string& why) {
  throw UsageError("bad level spec '" + spec + "': " + why + "; " + kGrammar);
}

float parse_fraction(const std::string& spec, const std::string& key, const std::string& value,
                     bool at_most_one) {
  char* end = nullptr;
  const double v = std::strtod(value.c_str(), &end);
  if (value.empty() || end != value.c_str() + value.size() || !std::isfinite(v) || v < 0 ||
      (at_most_one && v > 1))
    bad_spec(spec, key + " is '" + value + "', expected a number " +
                       (at_most_one ? "in [0, 1]" : ">= 0"));
  return static_cast<float>(v);
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Splits at each '+' that starts a modifier ("+noise=", "+eps="), so that a
// file path may itself contain '+'.
LevelSpec parse_level(const std::string& spec) {
  LevelSpec l;
  l.text = spec;
  std::vector<size_t> cuts;
  for (size_t p = spec.find('+'); p != std::string::npos; p = spec.find('+', p + 1)) {
    if (spec.compare(p + 1, 6, "noise=") == 0 || spec.compare(p + 1, 4, "eps=") == 0)
      cuts.push_back(p);
  }
  const std::string source = spec.substr(0, cuts.empty() ? spec.size() : cuts[0]);
  bool has_noise = false, has_eps = false;
  for (size_t k = 0; k < cuts.size(); ++k) {
    const size_t end = k + 1 < cuts.size() ? cuts[k + 1] : spec.size();
    const std::string item = spec.substr(cuts[k] + 1, end - cuts[k] - 1);
    const size_t eq = item.find('=');
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    bool& seen = key == "noise" ? has_noise : has_eps;
    if (seen) bad_spec(spec, key + " is given twice");
    seen = true;
    if (key == "noise")
      l.noise = parse_fraction(spec, key, value, false);
    else
      l.eps = parse_fraction(spec, key, value, true);
  }
  if (source == "expert") {
    l.source = Source::kExpert;
  } else if (source == "scripted") {
    l.source = Source::kScripted;
  } else if (source == "random") {
    if (has_noise || has_eps) bad_spec(spec, "random takes no noise or eps");
    l.source = Source::kRandom;
    l.eps = 1.0f;
  } else if (source.rfind("expert@", 0) == 0) {
    const std::string digits = source.substr(7);
    if (digits.empty() || digits.size() > 19 ||
        !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }) ||
        std::strtoull(digits.c_str(), nullptr, 10) == 0)
      bad_spec(spec, "STEPS in expert@STEPS is '" + digits + "', expected a positive integer");
    l.source = Source::kExpertAt;
    l.at_steps = std::strtoull(digits.c_str(), nullptr, 10);
  } else if (ends_with(source, ".lfdp") && source.size() > 5) {
    l.source = Source::kFile;
    l.path = source;
  } else {
    bad_spec(spec, source.empty() ? std::string("SOURCE is empty")
                                  : "unknown SOURCE '" + source + "'");
  }
  return l;
}

// A level ready to record: its policy (null = scripted expert or random) and
// the one-line description stored as metadata "level.<i>".
struct ResolvedLevel {
  LevelSpec spec;
  Policy policy;
  std::string source;  // resolved file, "scripted expert" or "uniform random"
};

ResolvedLevel resolve(const LevelSpec& spec, const std::string& env_spec,
                      const struct lfd_env_info& ei, const std::string& dir) {
  const bool has_expert = ei.has_expert != 0;
  ResolvedLevel r;
  r.spec = spec;
  switch (spec.source) {
    case Source::kExpert:
      r.source = find_expert(dir, env_spec);
      if (r.source.empty()) {
        if (!has_expert)
          throw Failure(LFD_E_NOT_FOUND,
                        "level '" + spec.text + "': no expert for '" + env_spec +
                            "': neither the snapshot " + dir + "/" + expert_file_name(env_spec) +
                            " nor a scripted expert exists");
        r.source = "scripted expert";
      }
      break;
    case Source::kScripted:
      if (!has_expert)
        throw Failure(LFD_E_UNSUPPORTED, "level '" + spec.text + "': env '" + env_spec +
                                             "' has no scripted expert");
      r.source = "scripted expert";
      break;
    case Source::kExpertAt:
      r.source = find_expert(dir, env_spec, spec.at_steps);
      if (r.source.empty())
        throw Failure(LFD_E_NOT_FOUND,
                      "level '" + spec.text + "': no earlier expert snapshot " + dir + "/" +
                          expert_file_name(env_spec, spec.at_steps));
      break;
    case Source::kRandom:
      r.source = "uniform random";
      break;
    case Source::kFile:
      if (!file_exists(spec.path))
        throw Failure(LFD_E_NOT_FOUND,
                      "level '" + spec.text + "': policy file " + spec.path + " does not exist");
      r.source = spec.path;
      break;
  }
  if (r.source != "scripted expert" && r.source != "uniform random") {
    r.policy = load_policy(r.source);
    // Checked here too (lfd_record would refuse it) so that a wrong file
    // fails before any level is recorded.
    const struct lfd_policy_info pi = policy_info(r.policy.get());
    if (pi.obs_dim != ei.obs_dim || pi.act_dim != ei.act_dim ||
        pi.action_kind != ei.action_kind)
      throw Failure(LFD_E_DIMENSION,
                    format("level '%s': policy %s maps %u observation values to %s; env '%s' "
                           "has %u and %s",
                           spec.text.c_str(), r.source.c_str(), pi.obs_dim,
                           space_name(pi.action_kind, pi.act_dim, pi.n_actions).c_str(), ei.name,
                           ei.obs_dim,
                           space_name(ei.action_kind, ei.act_dim, ei.n_actions).c_str()));
  }
  return r;
}

std::string describe(const ResolvedLevel& r, bool only_successful) {
  return format("%s: source=%s noise=%g eps=%g only_successful=%s", r.spec.text.c_str(),
                r.source.c_str(), static_cast<double>(r.spec.noise),
                static_cast<double>(r.spec.eps), only_successful ? "true" : "false");
}

struct LevelSummary {
  int32_t level = -1;
  uint64_t episodes = 0, steps = 0;
  double mean = 0, std_dev = 0, min = 0, max = 0, success = 0;
  std::string description;  // metadata "level.<i>", or ""
};

std::vector<LevelSummary> summarize(const lfd_dataset* ds) {
  const struct lfd_dataset_info info = dataset_info(ds);
  std::vector<LevelSummary> out(info.num_levels);
  std::map<int32_t, size_t> index;
  for (uint32_t i = 0; i < info.num_levels; ++i) {
    lfd_level_info li = LFD_LEVEL_INFO_INIT;
    check(lfd_dataset_level_at(ds, i, &li));
    LevelSummary& s = out[i];
    s.level = li.level;
    s.episodes = li.episodes;
    s.steps = li.steps;
    s.mean = li.mean_return;
    s.std_dev = li.std_return;
    s.success = li.success_rate;
    s.min = std::numeric_limits<double>::infinity();
    s.max = -std::numeric_limits<double>::infinity();
    s.description = dataset_metadata(ds, "level." + std::to_string(li.level)).value_or("");
    index[li.level] = i;
  }
  for (uint64_t e = 0; e < info.episodes; ++e) {
    lfd_episode_info ei = LFD_EPISODE_INFO_INIT;
    check(lfd_dataset_episode_at(ds, e, &ei));
    auto it = index.find(ei.quality_level);
    if (it == index.end()) continue;
    LevelSummary& s = out[it->second];
    s.min = std::min(s.min, ei.episode_return);
    s.max = std::max(s.max, ei.episode_return);
  }
  for (LevelSummary& s : out) {
    if (s.episodes == 0) s.min = s.max = 0;
  }
  return out;
}

// The per-level table of both `demos generate` and `demos stats`, followed
// by how each level was made (its metadata "level.<i>", when present).
void print_levels(const std::vector<LevelSummary>& levels) {
  Table table({"level", "episodes", "steps", "return (mean \u00b1 std)", "min", "max",
               "success"});
  for (const LevelSummary& s : levels) {
    table.add_row({s.level < 0 ? "unknown" : std::to_string(s.level), std::to_string(s.episodes),
                   std::to_string(s.steps), mean_std(s.mean, s.std_dev), format("%.2f", s.min),
                   format("%.2f", s.max), percent(s.success)});
  }
  std::printf("%s", table.render("  ").c_str());
  for (const LevelSummary& s : levels) {
    if (!s.description.empty())
      std::printf("  level %d = %s\n", s.level, s.description.c_str());
  }
}

}  // namespace

int run_generate(const GenerateOptions& o) {
  if (o.levels.empty()) throw UsageError(std::string("--levels is empty; ") + kGrammar);
  if (o.levels.size() > 1000)
    throw UsageError(format("--levels has %zu specs; at most 1000 levels", o.levels.size()));
  if (o.episodes.size() != 1 && o.episodes.size() != o.levels.size())
    throw UsageError(format("--episodes has %zu counts for %zu levels; give one count or one per "
                            "level",
                            o.episodes.size(), o.levels.size()));
  for (uint32_t n : o.episodes) {
    if (n == 0) throw UsageError("--episodes has a count of 0; expected >= 1");
  }
  if (!o.transitions.empty() && o.transitions.size() != 1 && o.transitions.size() != o.levels.size())
    throw UsageError(format("--transitions has %zu counts for %zu levels; give one count or one "
                            "per level",
                            o.transitions.size(), o.levels.size()));
  for (uint64_t n : o.transitions) {
    if (n == 0) throw UsageError("--transitions has a count of 0; expected >= 1");
  }
  std::vector<LevelSpec> specs;
  for (const std::string& text : o.levels) specs.push_back(parse_level(text));
  check_can_write(o.out, o.force);

  Env env = make_env(o.env);
  const struct lfd_env_info ei = env_info(env.get());
  const std::string dir = o.experts_dir.empty() ? default_experts_dir() : o.experts_dir;
  for (const LevelSpec& spec : specs) {
    if (ei.action_kind == LFD_SPACE_DISCRETE && spec.noise > 1.0f)
      bad_spec(spec.text, format("noise is %g but env '%s' has discrete actions, where noise is "
                                 "a probability in [0, 1]",
                                 static_cast<double>(spec.noise), ei.name));
    if (ei.action_kind == LFD_SPACE_BOX && !ei.has_bounds && spec.eps > 0.0f)
      throw Failure(LFD_E_INVALID_ARGUMENT,
                    "level '" + spec.text + "': env '" + ei.name +
                        "' has unbounded box actions; uniform random actions need bounds");
  }
  std::vector<ResolvedLevel> levels;
  for (const LevelSpec& spec : specs) levels.push_back(resolve(spec, o.env, ei, dir));

  Dataset ds = make_dataset_for(env.get());
  check(lfd_dataset_set_metadata(ds.get(), "task", ei.name));
  check(lfd_dataset_set_metadata(ds.get(), "generator", "lfd demos generate"));
  check(lfd_dataset_set_metadata(ds.get(), "seed", std::to_string(o.seed).c_str()));
  for (size_t i = 0; i < levels.size(); ++i) {
    check(lfd_dataset_set_metadata(ds.get(), ("level." + std::to_string(i)).c_str(),
                                   describe(levels[i], o.only_successful).c_str()));
  }

  for (size_t i = 0; i < levels.size(); ++i) {
    const ResolvedLevel& l = levels[i];
    lfd_record_options options = LFD_RECORD_OPTIONS_INIT;
    options.episodes = o.episodes.size() == 1 ? o.episodes[0] : o.episodes[i];
    if (!o.transitions.empty()) {
      // Episodes until the level holds the steps asked for, the last one cut there.
      options.max_steps = o.transitions.size() == 1 ? o.transitions[0] : o.transitions[i];
      options.episodes = UINT32_MAX;
    }
    options.seed = o.seed + static_cast<uint64_t>(i) * kLevelSeedStride;
    options.quality_level = static_cast<int32_t>(i);
    options.only_successful = o.only_successful ? 1 : 0;
    options.noise = l.spec.noise;
    options.max_attempts = o.max_attempts;
    options.random_prob = l.spec.eps;
    ProgressPrinter progress("level " + std::to_string(i), "episodes");
    const lfd_status s =
        lfd_record(env.get(), l.policy.get(), &options, ds.get(), &ProgressPrinter::callback,
                   &progress);
    if (s == LFD_OK) progress.complete();
    progress.finish();
    if (s != LFD_OK) {
      const std::string why = lfd_last_error();
      throw Failure(s, "level " + std::to_string(i) + " ('" + l.spec.text + "'): " + why);
    }
  }
  check(lfd_dataset_save(ds.get(), o.out.c_str()));

  const struct lfd_dataset_info info = dataset_info(ds.get());
  std::printf("generated %zu levels of %s (seed %llu)\n", levels.size(), ei.name,
              static_cast<unsigned long long>(o.seed));
  print_levels(summarize(ds.get()));
  std::printf("saved %s (%llu episodes, %llu steps)\n", o.out.c_str(),
              static_cast<unsigned long long>(info.episodes),
              static_cast<unsigned long long>(info.steps));
  return 0;
}

int run_stats(const StatsOptions& o) {
  Dataset ds = load_dataset(o.file);
  const struct lfd_dataset_info info = dataset_info(ds.get());
  const std::vector<LevelSummary> levels = summarize(ds.get());
  const std::string task = dataset_metadata(ds.get(), "task").value_or("");
  if (o.json) {
    nlohmann::json j = {{"file", o.file},
                        {"task", task},
                        {"episodes", info.episodes},
                        {"steps", info.steps},
                        {"mean_return", info.mean_return},
                        {"success_rate", info.success_rate}};
    j["levels"] = nlohmann::json::array();
    for (const LevelSummary& s : levels) {
      j["levels"].push_back({{"level", s.level},
                             {"episodes", s.episodes},
                             {"steps", s.steps},
                             {"mean_return", s.mean},
                             {"std_return", s.std_dev},
                             {"min_return", s.min},
                             {"max_return", s.max},
                             {"success_rate", s.success},
                             {"description", s.description}});
    }
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }
  std::printf("%s: %s, %llu episodes, %llu steps (level 0 = best)\n", o.file.c_str(),
              task.empty() ? "unknown task" : task.c_str(),
              static_cast<unsigned long long>(info.episodes),
              static_cast<unsigned long long>(info.steps));
  print_levels(levels);
  return 0;
}

int run_boost(const BoostCliOptions& o) {
  check_can_write(o.out, o.force);
  Dataset ds = load_dataset(o.file);
  Policy policy = load_policy(o.policy);
  Env env = make_env(o.env);
  const struct lfd_dataset_info before = dataset_info(ds.get());
  lfd_boost_options options = LFD_BOOST_OPTIONS_INIT;
  const std::vector<std::string> bys = {"length", "return", "smoothness", "none"};
  options.by = static_cast<uint32_t>(std::find(bys.begin(), bys.end(), o.by) - bys.begin());
  options.scope = o.scope == "global" ? LFD_BOOST_SCOPE_GLOBAL : LFD_BOOST_SCOPE_KEY;
  options.episodes = o.episodes;
  options.seed = o.seed;
  options.cell = o.cell;
  lfd_boost_result r{};
  r.struct_size = sizeof r;
  ProgressPrinter progress("boost", "episodes");
  const lfd_status s = lfd_dataset_boost(ds.get(), policy.get(), env.get(), &options, &r,
                                         &ProgressPrinter::callback, &progress);
  if (s == LFD_OK) progress.complete();
  progress.finish();
  check(s);
  check(lfd_dataset_save(ds.get(), o.out.c_str()));
  const struct lfd_dataset_info after = dataset_info(ds.get());
  std::printf("boosted by %s (%s): %llu rollouts, %llu replaced, %llu added, %llu rejected\n",
              o.by.c_str(), o.scope.c_str(), static_cast<unsigned long long>(r.candidates),
              static_cast<unsigned long long>(r.replaced),
              static_cast<unsigned long long>(r.added),
              static_cast<unsigned long long>(r.rejected));
  std::printf("before: %llu episodes, return %.2f, success %.1f%%\n",
              static_cast<unsigned long long>(before.episodes), before.mean_return,
              100.0 * before.success_rate);
  std::printf("after:  %llu episodes, return %.2f, success %.1f%%\n",
              static_cast<unsigned long long>(after.episodes), after.mean_return,
              100.0 * after.success_rate);
  std::printf("saved %s\n", o.out.c_str());
  return 0;
}

uint32_t format_code(const std::string& name) {
  static const std::vector<std::string> kNames = {"auto", "minari", "d4rl", "robomimic", "npz",
                                                  "csv"};
  const auto it = std::find(kNames.begin(), kNames.end(), name);
  if (it == kNames.end()) throw Failure(LFD_E_INVALID_ARGUMENT, "unknown format '" + name + "'");
  return static_cast<uint32_t>(it - kNames.begin());
}

int run_demos_import(const DemosImportOptions& o) {
  check_can_write(o.out, o.force);
  std::vector<const char*> paths;
  for (const std::string& p : o.inputs) paths.push_back(p.c_str());
  lfd_import_options options = LFD_IMPORT_OPTIONS_INIT;
  options.format = format_code(o.format);
  options.levels_from_mask = o.levels_from_mask.c_str();
  options.obs_keys = o.obs_keys.c_str();
  options.level = o.level;
  lfd_dataset* raw = nullptr;
  check(lfd_dataset_import(paths.data(), static_cast<uint32_t>(paths.size()), &options, &raw));
  Dataset ds(raw);
  check(lfd_dataset_save(ds.get(), o.out.c_str()));
  const struct lfd_dataset_info info = dataset_info(ds.get());
  std::printf("imported %zu file%s: %llu episodes, %llu steps, obs %u, act %u%s\n",
              o.inputs.size(), o.inputs.size() == 1 ? "" : "s",
              static_cast<unsigned long long>(info.episodes),
              static_cast<unsigned long long>(info.steps), info.obs_dim, info.act_dim,
              info.action_kind == LFD_SPACE_DISCRETE ? " (discrete)" : "");
  print_levels(summarize(ds.get()));
  std::printf("saved %s\n", o.out.c_str());
  return 0;
}

int run_demos_export(const DemosExportOptions& o) {
  const uint32_t format = format_code(o.format);
  // --force replaces a file; a Minari directory is never replaced (the export
  // refuses a non-empty one and deletes nothing).
  if (format != LFD_FORMAT_MINARI) check_can_write(o.out, o.force);
  Dataset ds = load_dataset(o.file);
  check(lfd_dataset_export(ds.get(), format, o.out.c_str()));
  const struct lfd_dataset_info info = dataset_info(ds.get());
  std::printf("exported %llu episodes, %llu steps as %s: %s\n",
              static_cast<unsigned long long>(info.episodes),
              static_cast<unsigned long long>(info.steps), o.format.c_str(), o.out.c_str());
  return 0;
}

}  // namespace lfd::cli
