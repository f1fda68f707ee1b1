#include "learners/learner.h"

#include "core/error.h"

namespace lfd {

void Learner::add_demonstrations(const Dataset& ds) {
  if (started_)
    fail(LFD_E_STATE, "learner '%s' has started training; add demonstrations before",
         algorithm().c_str());
  if (ds.episodes().empty())
    fail(LFD_E_INVALID_ARGUMENT, "dataset has no complete episode");
  if (!demos_.empty()) {
    const Dataset& first = demos_.front();
    if (first.obs_dim() != ds.obs_dim())
      fail(LFD_E_DIMENSION, "dataset has %u observation values, earlier demonstrations have %u",
           ds.obs_dim(), first.obs_dim());
    if (!first.action_space().compatible(ds.action_space()))
      fail(LFD_E_DIMENSION, "dataset holds %s actions, earlier demonstrations hold %s",
           ds.action_space().describe().c_str(), first.action_space().describe().c_str());
    for (const Dataset& d : demos_) {
      const ActionSpace &a = d.action_space(), &b = ds.action_space();
      if (!a.low.empty() && !b.low.empty() && (a.low != b.low || a.high != b.high))
        fail(LFD_E_DIMENSION,
             "dataset has other action bounds than earlier demonstrations (recorded on '%s' "
             "and '%s'?)", ds.env().c_str(), d.env().c_str());
    }
  }
  if (env_) {
    if (env_->spec().obs_dim != ds.obs_dim())
      fail(LFD_E_DIMENSION, "dataset has %u observation values, env '%s' gives %u", ds.obs_dim(),
           env_->spec().name.c_str(), env_->spec().obs_dim);
  }
  Dataset copy = ds;
  copy.discard_episode();
  demos_.push_back(std::move(copy));
}

LearnerState Learner::save_state() const {
  LearnerState st;
  st.algorithm = algorithm();
  st.config = resolved_;
  StateArchive ar = StateArchive::saving(&st);
  // Saving only reads the members describe_state names.
  const_cast<Learner*>(this)->describe_state(ar);
  if (replica_size_ > 1) {
    uint32_t rank = replica_rank_, size = replica_size_;
    ar.pack("replica", rank, size);
  }
  return st;
}

void Learner::check_replica_config() const {
  Config c = resolved_;
  c.erase("curve_file");
  coll_->check_identical(algorithm() + "\n" + config_to_text(c),
                         "the learner's algorithm and config (every rank needs the same)");
}

void Learner::set_collective(std::shared_ptr<const Collective> c) {
  if (!c) c = single_process_collective();
  const uint32_t rank = c->rank(), size = c->size();
  if (size > 1 && !replicable())
    fail(LFD_E_UNSUPPORTED,
         "learner '%s' cannot be one replica of a data-parallel job (size %u); the learners "
         "that can are ppo, trpo and bc (docs/scaleout.md)",
         algorithm().c_str(), size);
  if (started_ && (rank != replica_rank_ || size != replica_size_))
    fail(LFD_E_STATE,
         "learner '%s' was trained as rank %u of %u and has started; a started learner stays "
         "the replica it was (resume a checkpoint with the same number of ranks, each rank its "
         "own checkpoint); this collective is rank %u of %u",
         algorithm().c_str(), replica_rank_, replica_size_, rank, size);
  coll_ = std::move(c);
  replicas_synced_ = false;
  if (!started_) {
    replica_rank_ = rank;
    replica_size_ = size;
    on_replica_set();
  }
}

void Learner::train(uint64_t budget, lfd_progress_fn fn, void* user, double report_interval) {
  const uint64_t start = steps_done();
  // 0 = the configured budget: what is left of it when the learner has
  // already trained (a resumed checkpoint), so the progress total is true.
  if (budget == 0) budget = default_budget() > start ? default_budget() - start : default_budget();
  ProgressReporter progress(fn, user, "train", budget, report_interval);
  progress.set_offset(start);
  progress.set_pausable(true);
  while (!finished()) {
    const uint64_t spent = steps_done() - start;
    if (spent >= budget && !unpaid_work_pending()) break;
    iterate(budget - spent, progress);
    // Replicas pause together: any rank's pause is every rank's.
    bool pause = progress.pause_requested();
    if (coll_->distributed()) {
      std::vector<float> any = {pause ? 1.0f : 0.0f};
      coll_->sum_agreed(any, nullptr, "the pause agreement after an iteration");
      pause = any[0] > 0.0f;
    }
    // A pause asked for in the last iteration is no pause: the work is done.
    if (pause && !finished()) {
      progress.notify(steps_done());
      fail(LFD_E_CANCELLED,
           "training paused at a resume point after %llu steps (%llu in this call); save a "
           "checkpoint now to continue from here bit for bit",
           static_cast<unsigned long long>(steps_done()),
           static_cast<unsigned long long>(steps_done() - start));
    }
  }
  // The last numbers the learner reported, under its own names.
  progress.report(steps_done(), progress.last_loss(), progress.last_value(), true);
}

}  // namespace lfd
