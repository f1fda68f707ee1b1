// The interface every learner implements.
#ifndef LFD_SDK_LEARNERS_LEARNER_H_
#define LFD_SDK_LEARNERS_LEARNER_H_

#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/collective.h"
#include "core/config.h"
#include "core/progress.h"
#include "data/checkpoint.h"
#include "data/dataset.h"
#include "data/policy_snapshot.h"
#include "data/state_archive.h"
#include "env/env.h"

namespace lfd {

struct TrainReport {
  bool finished = false;
  uint64_t iteration = 0;
  uint64_t steps = 0;            // gradient steps (offline) or env steps (online) so far
  double loss = NAN, validation_loss = NAN, train_return = NAN;
  double elapsed_seconds = 0;
};

class Learner {
 public:
  virtual ~Learner() = default;
  virtual std::string algorithm() const = 0;
  // True when the learner needs an env (online). Offline learners may be
  // given one for evaluation and ignore it.
  virtual bool online() const { return false; }

  // Copies the demonstrations (default: checks spaces and keeps a copy in
  // demos_). LFD_E_STATE once training has started.
  virtual void add_demonstrations(const Dataset& ds);
  virtual void set_env(Env* env) { env_ = env; }

  // One iteration; `budget_left` caps the units it may spend (0 = none).
  // Reports progress (rate-limited) through `progress`, which may throw
  // LFD_E_CANCELLED between gradient steps.
  virtual TrainReport iterate(uint64_t budget_left, ProgressReporter& progress) = 0;
  // Units (steps) done so far and whether nothing is left to do.
  virtual uint64_t steps_done() const = 0;
  virtual bool finished() const = 0;
  // Default budget of train(0).
  virtual uint64_t default_budget() const = 0;
  virtual bool trained() const = 0;
  // True when the next iterate() spends no units and finishes work the spent
  // ones paid for (irpo's boost after its RL phase): train() runs it even
  // when the budget is used up.
  virtual bool unpaid_work_pending() const { return false; }

  virtual PolicySnapshot export_policy() const = 0;
  // The whole state: the algorithm, the resolved config and what
  // describe_state describes. The way back is restore_learner
  // (learner_registry.h), which loads into a fresh learner.
  LearnerState save_state() const;

  // Runs iterate() until `budget` more units are spent or finished()
  // (budget 0: what is left of default_budget()). Reports progress at most
  // every `report_interval` seconds (0 = at every report, for tests); a
  // LFD_PROGRESS_PAUSE answer ends the call with LFD_E_CANCELLED once the
  // current iteration is done, a resume point.
  void train(uint64_t budget, lfd_progress_fn fn, void* user, double report_interval = 0.1);

  // Data parallelism (docs/scaleout.md). True for the learners that can be
  // one replica of a job; the others refuse a collective of size > 1.
  virtual bool replicable() const { return false; }
  // Makes this learner replica c.rank() of c.size() (null: one process).
  // LFD_E_UNSUPPORTED for size > 1 on a learner that is not replicable;
  // LFD_E_STATE for a started learner given another rank or size than it
  // was trained (or checkpointed) as.
  void set_collective(std::shared_ptr<const Collective> c);
  const Collective& collective() const { return *coll_; }
  uint32_t replica_rank() const { return replica_rank_; }
  uint32_t replica_size() const { return replica_size_; }

  const std::vector<Dataset>& demonstrations() const { return demos_; }
  // The config as resolved at creation (every key with its value).
  const Config& resolved_config() const { return resolved_; }

 protected:
  // Names every piece of state in order, once for both directions
  // (data/state_archive.h). Loading runs only on a fresh learner made from
  // the checkpoint's config, which is discarded when anything fails.
  virtual void describe_state(StateArchive& ar) = 0;
  // For a learner that holds another (vins holds bc): `inner`'s state under
  // `prefix` of ar.
  static void describe_nested(Learner& inner, const std::string& prefix, StateArchive& ar) {
    ar.nested(prefix, [&](StateArchive& sub) { inner.describe_state(sub); });
  }

  // A replica's first check: every rank has the same algorithm and config
  // (curve_file aside: only rank 0 writes it). Ranks whose configs differ
  // would not even call the same collectives; LFD_E_STATE on every rank.
  void check_replica_config() const;
  // Called by set_collective on a learner that has not started, after the
  // replica was set: the learner derives its rank's seeds.
  virtual void on_replica_set() {}

  Config resolved_;
  std::vector<Dataset> demos_;
  // The job this learner is a replica of: rank and size are part of its
  // state (entry "replica" when size > 1); coll_ is the communication, set
  // again after every load.
  std::shared_ptr<const Collective> coll_ = single_process_collective();
  uint32_t replica_rank_ = 0, replica_size_ = 1;
  // False until this object's first iteration checked (or set, for a
  // fresh job) that every rank holds the same parameters.
  bool replicas_synced_ = false;
  Env* env_ = nullptr;
  bool started_ = false;

  friend std::unique_ptr<Learner> restore_learner(const LearnerState& state);
};

}  // namespace lfd

#endif  // LFD_SDK_LEARNERS_LEARNER_H_
