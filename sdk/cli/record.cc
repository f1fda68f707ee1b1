// `lfd demos record`: roll out the scripted expert (or a saved policy) with
// noise and save the episodes, tagged with one quality level, to an .lfdd.
#include <cstdio>

#include "commands.h"
#include "handles.h"
#include "progress_printer.h"
#include "table.h"

namespace lfd::cli {

void check_can_write(const std::string& path, bool force) {
  if (!force && file_exists(path)) {
    throw Failure(LFD_E_IO, "'" + path + "' exists; pass --force to overwrite it");
  }
}

int run_record(const RecordOptions& o) {
  if (o.append && o.force) throw UsageError("--append and --force exclude each other");
  if (!o.append) check_can_write(o.out, o.force);
  Env env = make_env(o.env);
  const struct lfd_env_info ei = env_info(env.get());
  Policy policy;
  if (!o.policy.empty()) policy = load_policy(o.policy);

  Dataset ds;
  uint64_t before = 0;
  if (o.append && file_exists(o.out)) {
    ds = load_dataset(o.out);
    before = dataset_info(ds.get()).episodes;
  } else {
    ds = make_dataset_for(env.get());
    check(lfd_dataset_set_metadata(ds.get(), "task", ei.name));
    check(lfd_dataset_set_metadata(
        ds.get(), "generator",
        o.policy.empty() ? "lfd demos record (scripted expert)" : "lfd demos record (policy)"));
    check(lfd_dataset_set_metadata(ds.get(), "seed", std::to_string(o.seed).c_str()));
    check(lfd_dataset_set_metadata(ds.get(), "noise", format("%g", o.noise).c_str()));
  }

  lfd_record_options options = LFD_RECORD_OPTIONS_INIT;
  options.episodes = o.episodes;
  options.seed = o.seed;
  options.quality_level = o.level;
  options.only_successful = o.only_successful ? 1 : 0;
  options.noise = o.noise;
  options.max_attempts = o.max_attempts;
  {
    ProgressPrinter progress("record");
    check(lfd_record(env.get(), policy.get(), &options, ds.get(), &ProgressPrinter::callback,
                     &progress));
    progress.complete();
  }
  check(lfd_dataset_save(ds.get(), o.out.c_str()));

  const struct lfd_dataset_info info = dataset_info(ds.get());
  lfd_level_info li = LFD_LEVEL_INFO_INIT;
  for (uint32_t i = 0; i < info.num_levels; ++i) {
    check(lfd_dataset_level_at(ds.get(), i, &li));
    if (li.level == o.level) break;
  }
  std::printf("recorded %llu episodes of %s (noise %g, seed %llu)\n",
              static_cast<unsigned long long>(info.episodes - before), ei.name, o.noise,
              static_cast<unsigned long long>(o.seed));
  std::printf("level %d: %llu episodes, success %s, return %s\n", o.level,
              static_cast<unsigned long long>(li.episodes), percent(li.success_rate).c_str(),
              mean_std(li.mean_return, li.std_return).c_str());
  std::printf("saved %s (%llu episodes, %llu steps)\n", o.out.c_str(),
              static_cast<unsigned long long>(info.episodes),
              static_cast<unsigned long long>(info.steps));
  return 0;
}

}  // namespace lfd::cli
