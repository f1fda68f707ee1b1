// lfd_get_api: the append-only function table for dlopen hosts.
#include <cstddef>

#include "lfd/lfd.h"

namespace {

const lfd_api kApiV1 = {
    sizeof(lfd_api),
    1,
    lfd_version,
    lfd_abi_version,
    lfd_status_name,
    lfd_last_error,
    lfd_set_log_callback,
    lfd_config_create,
    lfd_config_set,
    lfd_config_get,
    lfd_config_parse,
    lfd_config_destroy,
    lfd_dataset_create,
    lfd_dataset_create_discrete,
    lfd_dataset_set_field,
    lfd_dataset_set_metadata,
    lfd_dataset_get_metadata,
    lfd_dataset_begin_episode,
    lfd_dataset_add_step,
    lfd_dataset_end_episode,
    lfd_dataset_discard_episode,
    lfd_dataset_append,
    lfd_dataset_save,
    lfd_dataset_load,
    lfd_dataset_load_memory,
    lfd_dataset_info,
    lfd_dataset_level_info,
    lfd_dataset_episode_info,
    lfd_dataset_episode_data,
    lfd_dataset_destroy,
    lfd_env_create,
    lfd_env_create_callbacks,
    lfd_env_reset,
    lfd_env_step,
    lfd_env_info,
    lfd_env_action_bounds,
    lfd_env_field,
    lfd_env_expert_act,
    lfd_env_get_state,
    lfd_env_set_state,
    lfd_env_destroy,
    lfd_record,
    lfd_learner_create,
    lfd_learner_list,
    lfd_learner_add_demonstrations,
    lfd_learner_set_env,
    lfd_learner_train,
    lfd_learner_iterate,
    lfd_learner_export_policy,
    lfd_learner_save_checkpoint,
    lfd_learner_load_checkpoint,
    lfd_learner_destroy,
    lfd_policy_load,
    lfd_policy_load_memory,
    lfd_policy_save,
    lfd_policy_save_memory,
    lfd_policy_act,
    lfd_policy_act_batch,
    lfd_policy_info,
    lfd_policy_get_metadata,
    lfd_policy_destroy,
    lfd_evaluate,
    lfd_evaluate_with_progress,
    lfd_dataset_field,
    lfd_dataset_metadata_key,
    lfd_env_list,
    lfd_policy_metadata_key,
};

// The v1 table never changes: new calls are appended after
// policy_metadata_key, and these offsets stay as they are.
static_assert(offsetof(lfd_api, version) == 8, "lfd_api v1 layout changed");
static_assert(offsetof(lfd_api, policy_metadata_key) == 8 + 64 * sizeof(void*),
              "lfd_api v1 layout changed");
static_assert(sizeof(lfd_api) == 8 + 65 * sizeof(void*), "lfd_api v1 size changed");

}  // namespace

extern "C" {

LFD_API const lfd_api* lfd_get_api(uint32_t abi_version) {
  if (abi_version == 1) return &kApiV1;
  return nullptr;
}

}  // extern "C"
