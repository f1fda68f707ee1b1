#include <string>

#include "core/error.h"
#include "learners/bc/bc.h"
#include "learners/learner_registry.h"
#include "learners/demodice/demodice.h"
#include "learners/dwbc/dwbc.h"
#include "learners/irpo/irpo.h"
#include "learners/ppo/ppo.h"
#include "learners/softguide/softguide.h"
#include "learners/sprinql/sprinql.h"
#include "learners/trpo/trpo.h"
#include "learners/vins/vins.h"
#include "learners/vins_rl/vins_rl.h"

namespace lfd {

const std::vector<LearnerInfo>& learner_registry() {
  static const std::vector<LearnerInfo> registry = {
      {"bc", "behavior cloning (MSE, Gaussian NLL, or cross-entropy), optionally level-weighted",
       [](const Config& c) { return std::unique_ptr<Learner>(new BcLearner(c)); }},
      {"ppo", "proximal policy optimization (online; Gaussian or categorical policy)",
       [](const Config& c) { return std::unique_ptr<Learner>(new PpoLearner(c)); }},
      {"trpo", "trust region policy optimization (online; natural gradient under a KL bound)",
       [](const Config& c) { return std::unique_ptr<Learner>(new TrpoLearner(c)); }},
      {"irpo", "IRPO: BC, then PPO with a KL penalty towards it, then demonstrations boosted, "
               "iterated (online)",
       [](const Config& c) { return std::unique_ptr<Learner>(new IrpoLearner(c)); }},
      {"softguide", "soft expert guidance: TRPO under a demonstration-discrepancy constraint "
                    "opened over training (online)",
       [](const Config& c) { return std::unique_ptr<Learner>(new SoftguideLearner(c)); }},
      {"vins", "VINS: BC plus value-guided shooting with a negatively sampled value and a model",
       [](const Config& c) { return std::unique_ptr<Learner>(new VinsLearner(c)); }},
      {"vins_rl", "VINS+RL: VINS, then stages of interaction refitting value and model (online)",
       [](const Config& c) { return std::unique_ptr<Learner>(new VinsRlLearner(c)); }},
      {"sprinql", "SPRINQL: offline inverse soft-Q learning from demonstrations ranked by quality",
       [](const Config& c) {
         return std::unique_ptr<Learner>(new SoftQLearner(c, SoftQLearner::Variant::kSprinql));
       }},
      {"iqlearn", "IQ-Learn, offline: inverse soft-Q learning on the selected levels pooled",
       [](const Config& c) {
         return std::unique_ptr<Learner>(new SoftQLearner(c, SoftQLearner::Variant::kIqLearn));
       }},
      {"sqil", "SQIL, offline: soft Q-learning with reward 1 on demonstrations, 0 elsewhere",
       [](const Config& c) {
         return std::unique_ptr<Learner>(new SoftQLearner(c, SoftQLearner::Variant::kSqil));
       }},
      {"dwbc", "DWBC: behavior cloning weighted by a positive-unlabeled discriminator",
       [](const Config& c) { return std::unique_ptr<Learner>(new DwbcLearner(c)); }},
      {"demodice", "DemoDICE: offline imitation from expert and imperfect data by a convex dual",
       [](const Config& c) { return std::unique_ptr<Learner>(new DemoDiceLearner(c)); }},
  };
  return registry;
}

std::unique_ptr<Learner> make_learner(const std::string& name, const Config& cfg) {
  for (const auto& info : learner_registry())
    if (info.name == name) return info.create(cfg);
  std::string names;
  for (const auto& info : learner_registry()) names += (names.empty() ? "" : ", ") + info.name;
  fail(LFD_E_NOT_FOUND, "unknown algorithm '%s'; known: %s", name.c_str(), names.c_str());
}

std::unique_ptr<Learner> restore_learner(const LearnerState& state) {
  for (const auto& info : learner_registry())
    if (info.name == state.algorithm) {
      std::unique_ptr<Learner> l;
      try {
        l = info.create(state.config);
      } catch (const Error& e) {
        if (e.code() == LFD_E_OUT_OF_MEMORY) throw;
        fail(LFD_E_FORMAT, "%s checkpoint: its config is not valid: %s", state.algorithm.c_str(),
             e.what());
      }
      StateArchive ar = StateArchive::loading(state, state.algorithm);
      try {
        // First: a replica's learner prepares its rank's shard (bc).
        if (ar.has("replica")) {
          uint32_t rank = 0, size = 1;
          ar.pack("replica", rank, size);
          if (size < 2 || rank >= size)
            ar.reject("'replica' is rank %u of %u", rank, size);
          l->replica_rank_ = rank;
          l->replica_size_ = size;
        }
        l->describe_state(ar);
        ar.finish();
      } catch (const Error& e) {
        // The file is what does not fit; the learner's own checks (shapes,
        // demonstrations) report with other codes.
        if (e.code() == LFD_E_FORMAT || e.code() == LFD_E_OUT_OF_MEMORY) throw;
        fail(LFD_E_FORMAT, "%s checkpoint does not describe a valid learner: %s",
             state.algorithm.c_str(), e.what());
      }
      return l;
    }
  fail(LFD_E_NOT_FOUND, "checkpoint is for algorithm '%s', which this build does not have",
       state.algorithm.c_str());
}

}  // namespace lfd
