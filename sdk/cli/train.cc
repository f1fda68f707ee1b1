// `lfd train`: fit a learner to demonstration files and save the policy
// (and optionally a checkpoint to resume from); with --mpi, one rank of a
// data-parallel job under mpirun (docs/scaleout.md).
#define LFD_EXPERIMENTAL_API  // lfd_collective, lfd_learner_set_collective
#include <dlfcn.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "lfd/lfd_mpi.h"

#include "commands.h"
#include "handles.h"
#include "progress_printer.h"
#include "table.h"

namespace lfd::cli {
namespace {

// `--mpi`: this process's rank of the job, from liblfd_mpi.so.1, which is
// loaded only then, so the CLI runs where no MPI is installed.
class MpiJob {
 public:
  MpiJob() {
    // LFD_MPI_LIBRARY: another build of it (or, in tests, none).
    const char* path = std::getenv("LFD_MPI_LIBRARY");
    // RTLD_GLOBAL: Open MPI's own plugins resolve MPI's symbols through it.
    lib_ = dlopen(path != nullptr && *path != '\0' ? path : "liblfd_mpi.so.1",
                  RTLD_NOW | RTLD_GLOBAL);
    if (lib_ == nullptr)
      throw Failure(LFD_E_UNSUPPORTED,
                    std::string("--mpi needs liblfd_mpi.so.1, which is built beside liblfd when "
                                "Open MPI is installed (apt-get install libopenmpi-dev "
                                "openmpi-bin, then rebuild); dlopen: ") + dlerror());
    auto world = reinterpret_cast<lfd_mpi_collective_world_fn>(
        dlsym(lib_, "lfd_mpi_collective_world"));
    finalize_ = reinterpret_cast<lfd_mpi_finalize_fn>(dlsym(lib_, "lfd_mpi_finalize"));
    if (world == nullptr || finalize_ == nullptr)
      throw Failure(LFD_E_UNSUPPORTED, "liblfd_mpi.so.1 lacks lfd_mpi_collective_world or "
                                       "lfd_mpi_finalize");
    check(world(&coll_), "--mpi");
  }
  uint32_t rank() const { return coll_.rank; }
  uint32_t size() const { return coll_.size; }
  const lfd_collective* collective() const { return &coll_; }
  // Every rank calls it after a success (MPI_Finalize synchronizes); a
  // failed rank exits without it and mpirun ends the job.
  void finish() { check(finalize_(), "--mpi"); }
  // Rank r's own file: the path itself on rank 0, PATH.rankR on the others
  // (each rank checkpoints its own state).
  std::string rank_file(const std::string& path) const {
    return rank() == 0 || path.empty() ? path : path + ".rank" + std::to_string(rank());
  }

 private:
  void* lib_ = nullptr;  // kept loaded: MPI stays initialized until exit
  lfd_collective coll_ = LFD_COLLECTIVE_INIT;
  lfd_mpi_finalize_fn finalize_ = nullptr;
};

}  // namespace

int run_train(const TrainOptions& options) {
  std::unique_ptr<MpiJob> mpi;
  TrainOptions o = options;
  if (o.mpi) {
    mpi = std::make_unique<MpiJob>();
    o.checkpoint = mpi->rank_file(o.checkpoint);
    o.resume = mpi->rank_file(o.resume);
    // Rank 0 alone prints and writes the policy; every rank its checkpoint.
    if (mpi->rank() != 0 && std::freopen("/dev/null", "w", stdout) == nullptr)
      throw Failure(LFD_E_IO, "--mpi: cannot silence stdout on rank " +
                                  std::to_string(mpi->rank()));
  }
  const bool writer = !mpi || mpi->rank() == 0;
  if (o.demos.empty() && o.resume.empty() && o.env.empty()) {
    throw UsageError(
        "give --demos FILE (offline learners), --env SPEC (online learners) or --resume "
        "CHECKPOINT");
  }
  if (!o.resume.empty() && !o.config.empty()) {
    throw UsageError("--config does not apply with --resume (the checkpoint holds the config)");
  }
  if (o.checkpoint_every > 0 && o.checkpoint.empty())
    throw UsageError("--checkpoint-every needs --checkpoint FILE (where to save)");
  if (writer) check_can_write(o.out, o.force);
  // Continuing a checkpoint in place (--resume X --checkpoint X) is no overwrite by surprise.
  if (!o.checkpoint.empty() && o.checkpoint != o.resume) check_can_write(o.checkpoint, o.force);

  Learner learner;
  if (o.resume.empty()) {
    // --steps is the whole budget: it becomes the learner's `steps` key, so
    // every schedule that ends there (learning-rate decay, KL annealing,
    // tolerance schedules) ends with it, over the learner's own default.
    std::vector<std::string> items = o.config;
    if (o.steps > 0) {
      for (const std::string& item : items)
        if (item.rfind("steps=", 0) == 0 && item != "steps=" + std::to_string(o.steps))
          throw UsageError("--steps " + std::to_string(o.steps) + " and --config " + item +
                           " disagree; give the budget once");
      items.push_back("steps=" + std::to_string(o.steps));
    }
    Config cfg = make_config(items);
    lfd_learner* raw = nullptr;
    check(lfd_learner_create(o.algo.c_str(), cfg.get(), &raw));
    learner.reset(raw);
  } else {
    lfd_learner* raw = nullptr;
    check(lfd_learner_load_checkpoint(o.resume.c_str(), &raw));
    learner.reset(raw);
  }
  uint64_t episodes = 0, steps = 0;
  for (const std::string& path : o.demos) {
    Dataset ds = load_dataset(path);
    const struct lfd_dataset_info info = dataset_info(ds.get());
    check(lfd_learner_add_demonstrations(learner.get(), ds.get()));
    episodes += info.episodes;
    steps += info.steps;
  }
  Env env;
  if (!o.env.empty()) {
    env = make_env(o.env);
    check(lfd_learner_set_env(learner.get(), env.get()));
  }
  if (mpi) check(lfd_learner_set_collective(learner.get(), mpi->collective()));

  // 0 = the learner's configured budget (what --steps set, or its default;
  // after --resume, what is left of it), so that an interrupted run resumed
  // from its checkpoint ends exactly where the whole run would have. With
  // --resume, --steps N trains N more units instead.
  const uint64_t budget = o.resume.empty() ? 0 : o.steps;
  ProgressPrinter progress("train " + o.algo);
  progress.set_pausable(true);
  const auto start = std::chrono::steady_clock::now();
  uint64_t trained = 0;  // units trained by this command
  uint64_t planned = 0;  // the first call's total: the whole run
  uint64_t next_save = o.checkpoint_every;
  for (bool first = true;; first = false) {
    progress.set_base(trained, planned);
    progress.set_pause_after(o.checkpoint_every > 0 ? next_save - trained : 0);
    const lfd_status st = lfd_learner_train(learner.get(), budget == 0 ? 0 : budget - trained,
                                            &ProgressPrinter::callback, &progress);
    trained += progress.done();
    if (first) planned = progress.total();
    if (st == LFD_OK) break;
    if (st != LFD_E_CANCELLED || !progress.paused()) check(st);  // throws
    if (interrupted() == 0) {
      // --checkpoint-every: a resume point was reached; save and go on.
      check(lfd_learner_save_checkpoint(learner.get(), o.checkpoint.c_str()));
      progress.note(format("saved checkpoint %s at %llu steps", o.checkpoint.c_str(),
                           static_cast<unsigned long long>(trained)));
      while (next_save <= trained) next_save += o.checkpoint_every;
      continue;
    }
    // Ctrl-C: the learner stopped at a resume point.
    progress.finish();
    std::printf("interrupted after %llu of %llu steps\n", static_cast<unsigned long long>(trained),
                static_cast<unsigned long long>(planned));
    lfd_policy* raw_policy = nullptr;
    check(lfd_learner_export_policy(learner.get(), &raw_policy));
    Policy policy(raw_policy);
    if (writer) check(lfd_policy_save(policy.get(), o.out.c_str()));
    std::printf("saved %s (the policy so far)\n", o.out.c_str());
    if (o.checkpoint.empty()) {
      std::printf("no --checkpoint was given, so this run cannot be resumed\n");
    } else {
      check(lfd_learner_save_checkpoint(learner.get(), o.checkpoint.c_str()));
      std::printf("saved %s (checkpoint)\nresume with: lfd train --resume %s%s -o %s --checkpoint "
                  "%s --force\n",
                  o.checkpoint.c_str(), o.checkpoint.c_str(),
                  o.env.empty() ? "" : (" --env '" + o.env + "'").c_str(), o.out.c_str(),
                  o.checkpoint.c_str());
    }
    return kExitInterrupted;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  progress.finish();
  lfd_policy* raw_policy = nullptr;
  check(lfd_learner_export_policy(learner.get(), &raw_policy));
  Policy policy(raw_policy);
  if (writer) check(lfd_policy_save(policy.get(), o.out.c_str()));
  if (!o.checkpoint.empty()) {
    check(lfd_learner_save_checkpoint(learner.get(), o.checkpoint.c_str()));
  }
  if (mpi) {
    std::printf("%u ranks (MPI); each rank checkpoints its own state (rank r > 0: FILE.rankR)\n",
                mpi->size());
    mpi->finish();
    if (!writer) return 0;
  }

  const struct lfd_policy_info pi = policy_info(policy.get());
  if (!o.demos.empty() && env) {
    // Online learners use the demos and the env; offline ones use the env
    // only for the evaluation below.
    std::printf("trained %s on %llu episodes (%llu steps) from %zu file(s) and env %s\n",
                pi.algorithm, static_cast<unsigned long long>(episodes),
                static_cast<unsigned long long>(steps), o.demos.size(), env_info(env.get()).name);
  } else if (!o.demos.empty()) {
    std::printf("trained %s on %llu episodes (%llu steps) from %zu file(s)\n", pi.algorithm,
                static_cast<unsigned long long>(episodes), static_cast<unsigned long long>(steps),
                o.demos.size());
  } else if (!o.resume.empty()) {
    std::printf("resumed %s from %s\n", pi.algorithm, o.resume.c_str());
  } else {
    std::printf("trained %s online in %s\n", pi.algorithm, env_info(env.get()).name);
  }
  // Progress reports are sampled; the snapshot's metadata, if the learner
  // writes it, has the final numbers.
  std::string last;
  if (auto steps = policy_metadata(policy.get(), "train_steps")) {
    last = *steps + " steps in total";
  } else if (trained > 0) {
    last = format("%llu steps", static_cast<unsigned long long>(trained));
  }
  if (!last.empty()) {
    last += format(", %.1f s", seconds);
    // The learner's last reported numbers, under the names it gave them.
    if (std::isfinite(progress.loss()))
      last += format(", %s %.4g",
                     progress.loss_name().empty() ? "loss" : progress.loss_name().c_str(),
                     progress.loss());
    if (auto val = policy_metadata(policy.get(), "validation_loss")) {
      last += ", validation loss " + *val;
    } else if (std::isfinite(progress.value()) && !progress.value_name().empty()) {
      last += format(", %s %.4g", progress.value_name().c_str(), progress.value());
    }
    std::printf("%s\n", last.c_str());
  }
  // Learners of ranked data (sprinql) report what their reference reward made of the levels.
  if (auto w = policy_metadata(policy.get(), "level_weights")) {
    std::printf("level weights (reference reward, levels %s): %s\n",
                policy_metadata(policy.get(), "levels").value_or("?").c_str(), w->c_str());
  }
  std::printf("saved %s (%llu parameters)\n", o.out.c_str(),
              static_cast<unsigned long long>(pi.num_parameters));
  if (!o.checkpoint.empty()) std::printf("saved %s (checkpoint)\n", o.checkpoint.c_str());

  if (env && o.eval_episodes > 0) {
    lfd_eval_result result = LFD_EVAL_RESULT_INIT;
    {
      ProgressPrinter eval_progress("eval");
      result = evaluate(policy.get(), env.get(), o.eval_episodes, o.eval_seed,
                        &ProgressPrinter::callback, &eval_progress);
      eval_progress.complete();
    }
    std::printf("eval on %s, %u episodes: return %s, success %s, length %.1f\n",
                env_info(env.get()).name, result.episodes,
                mean_std(result.mean_return, result.std_return).c_str(),
                percent(result.success_rate).c_str(), result.mean_length);
  }
  return 0;
}

}  // namespace lfd::cli
