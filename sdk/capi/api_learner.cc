// lfd_learner_*.
#include "capi/objects.h"
#include "data/checkpoint_io.h"
#include "learners/learner_registry.h"

using namespace lfd;
using namespace lfd::capi;

namespace {

Handle<LearnerObject> learner_rw(lfd_learner* l) {
  return lookup<LearnerObject>(l, Kind::kLearner, Access::kExclusive, "learner");
}
Handle<LearnerObject> learner_ro(const lfd_learner* l) {
  return lookup<LearnerObject>(l, Kind::kLearner, Access::kShared, "learner");
}
lfd_learner* wrap(std::unique_ptr<Learner> l) {
  std::unique_ptr<LearnerObject> o(new LearnerObject{std::move(l), 0});
  lfd_learner* h = reinterpret_cast<lfd_learner*>(register_typed(Kind::kLearner, o.get()));
  o.release();
  return h;
}

// Holds the learner's env (if any) for the duration of a training call, so a
// destroyed env is reported instead of used.
struct EnvBinding {
  Handle<EnvObject> env;
  bool bound = false;
  EnvBinding(LearnerObject& lo) {
    if (!lo.env_handle) {
      lo.learner->set_env(nullptr);
      return;
    }
    env = Handle<EnvObject>{acquire(lo.env_handle, Kind::kEnv, Access::kExclusive,
                                    "env given to lfd_learner_set_env")};
    lo.learner->set_env(env->env.get());
    bound = true;
  }
};

void check_online_ready(const LearnerObject& lo) {
  if (lo.learner->online() && !lo.env_handle)
    fail(LFD_E_STATE, "learner '%s' is online; call lfd_learner_set_env first",
         lo.learner->algorithm().c_str());
}

}  // namespace

extern "C" {

LFD_API lfd_status lfd_learner_create(const char* algorithm, const lfd_config* cfg,
                                      lfd_learner** out) {
  return guard("lfd_learner_create", [&] {
    require_arg(algorithm, "algorithm");
    require_arg(out, "out");
    *out = wrap(make_learner(algorithm, config_of(cfg)));
  });
}

LFD_API lfd_status lfd_learner_list(char* buf, size_t capacity, size_t* length_out) {
  return guard("lfd_learner_list", [&] {
    std::string names;
    for (const auto& info : learner_registry()) names += (names.empty() ? "" : ",") + info.name;
    copy_string_out(names, buf, capacity, length_out, BufferProtocol::kLegacy);
  });
}

LFD_API lfd_status lfd_learner_algorithm_at(uint32_t index, char* buf, size_t capacity,
                                            size_t* length_out) {
  return guard("lfd_learner_algorithm_at", [&] {
    const auto& reg = learner_registry();
    require_list_index(index, reg.size());
    copy_string_out(reg[index].name, buf, capacity, length_out);
  });
}

LFD_API lfd_status lfd_learner_add_demonstrations(lfd_learner* learner, const lfd_dataset* ds) {
  return guard("lfd_learner_add_demonstrations", [&] {
    auto h = learner_rw(learner);
    auto d = lookup<Dataset>(ds, Kind::kDataset, Access::kShared, "ds");
    h->learner->add_demonstrations(*d);
  });
}

LFD_API lfd_status lfd_learner_set_env(lfd_learner* learner, lfd_env* env) {
  return guard("lfd_learner_set_env", [&] {
    auto h = learner_rw(learner);
    if (!env) {
      h->env_handle = 0;
      h->learner->set_env(nullptr);
      return;
    }
    auto e = lookup<EnvObject>(env, Kind::kEnv, Access::kShared, "env");
    const EnvSpec& es = e->env->spec();
    for (const Dataset& d : h->learner->demonstrations()) {
      if (d.obs_dim() != es.obs_dim)
        fail(LFD_E_DIMENSION, "env '%s' gives %u observation values, the demonstrations have %u",
             es.name.c_str(), es.obs_dim, d.obs_dim());
      if (!d.action_space().compatible(es.act_space))
        fail(LFD_E_DIMENSION, "env '%s' expects %s actions, the demonstrations hold %s",
             es.name.c_str(), es.act_space.describe().c_str(),
             d.action_space().describe().c_str());
    }
    h->env_handle = reinterpret_cast<uintptr_t>(env);
    h->learner->set_env(nullptr);  // bound only during training calls
  });
}

LFD_API lfd_status lfd_learner_train(lfd_learner* learner, uint64_t budget, lfd_progress_fn cb,
                                     void* user) {
  return guard("lfd_learner_train", [&] {
    auto h = learner_rw(learner);
    check_online_ready(*h);
    EnvBinding bind(*h);
    try {
      h->learner->train(budget, cb, user);
    } catch (...) {
      h->learner->set_env(nullptr);
      throw;
    }
    h->learner->set_env(nullptr);
  });
}

LFD_API lfd_status lfd_learner_iterate(lfd_learner* learner, lfd_train_report* out) {
  return guard("lfd_learner_iterate", [&] {
    auto h = learner_rw(learner);
    require_out(out, "out");
    check_online_ready(*h);
    EnvBinding bind(*h);
    ProgressReporter none(nullptr, nullptr, "train", 0);
    TrainReport r;
    try {
      r = h->learner->iterate(0, none);
    } catch (...) {
      h->learner->set_env(nullptr);
      throw;
    }
    h->learner->set_env(nullptr);
    lfd_train_report o{};
    o.finished = r.finished ? 1 : 0;
    o.iteration = r.iteration;
    o.steps = r.steps;
    o.loss = r.loss;
    o.validation_loss = r.validation_loss;
    o.train_return = r.train_return;
    o.elapsed_seconds = r.elapsed_seconds;
    write_out(out, o);
  });
}

LFD_API lfd_status lfd_learner_export_policy(const lfd_learner* learner, lfd_policy** out) {
  return guard("lfd_learner_export_policy", [&] {
    auto h = learner_ro(learner);
    require_arg(out, "out");
    *out = wrap_policy(h->learner->export_policy());
  });
}

LFD_API lfd_status lfd_learner_save_checkpoint(const lfd_learner* learner, const char* path) {
  return guard("lfd_learner_save_checkpoint", [&] {
    auto h = learner_ro(learner);
    require_arg(path, "path");
    save_checkpoint(h->learner->save_state(), path);
  });
}

LFD_API lfd_status lfd_learner_load_checkpoint(const char* path, lfd_learner** out) {
  return guard("lfd_learner_load_checkpoint", [&] {
    require_arg(path, "path");
    require_arg(out, "out");
    *out = wrap(restore_learner(load_checkpoint(path)));
  });
}

LFD_API lfd_status lfd_learner_destroy(lfd_learner* learner) {
  return guard("lfd_learner_destroy", [&] {
    destroy(reinterpret_cast<uintptr_t>(learner), Kind::kLearner, "learner");
  });
}

}  // extern "C"
