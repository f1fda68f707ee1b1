// lfd_get_api: the append-only function table for dlopen hosts.
#include <cstddef>

#include "lfd/lfd.h"

namespace {

// The whole table (version LFD_ABI_VERSION). Older versions are served by
// copies that differ only in abi_version and struct_size.
const lfd_api kApi = {
    sizeof(lfd_api),
    LFD_ABI_VERSION,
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
    // version 2
    lfd_config_key,
    lfd_env_describe,
    lfd_vec_env_create,
    lfd_vec_env_reset,
    lfd_vec_env_step,
    lfd_vec_env_info,
    lfd_vec_env_destroy,
    lfd_set_error,
    // version 3
    lfd_dataset_create_for_env,
    lfd_dataset_set_action_bounds,
    lfd_dataset_action_bounds,
    lfd_dataset_set_observation_bounds,
    lfd_dataset_observation_bounds,
    lfd_dataset_set_env_spec,
    lfd_dataset_env_spec,
};

// The v1 table never changes: new calls are appended after
// policy_metadata_key, and these offsets stay as they are.
static_assert(offsetof(lfd_api, version) == 8, "lfd_api v1 layout changed");
static_assert(offsetof(lfd_api, policy_metadata_key) == 8 + 64 * sizeof(void*),
              "lfd_api v1 layout changed");
// Version 2 appended eight calls after policy_metadata_key.
constexpr size_t kV1Size = 8 + 65 * sizeof(void*);
static_assert(offsetof(lfd_api, config_key) == kV1Size,
              "lfd_api version 2 members must follow the version 1 ones");
constexpr size_t kV2Size = 8 + 73 * sizeof(void*);
static_assert(offsetof(lfd_api, dataset_create_for_env) == kV2Size,
              "lfd_api version 3 members must follow the version 2 ones");
// Version 3 appended seven calls after set_error.
static_assert(sizeof(lfd_api) == 8 + 80 * sizeof(void*), "lfd_api version 3 size changed");
static_assert(LFD_ABI_VERSION == 3, "add the new version's size here");

lfd_api versioned(uint32_t v, size_t size) {
  lfd_api t = kApi;
  t.abi_version = v;
  t.struct_size = static_cast<uint32_t>(size);
  return t;
}

}  // namespace

extern "C" {

LFD_API const lfd_api* lfd_get_api(uint32_t abi_version) {
  static const lfd_api v1 = versioned(1, kV1Size);
  static const lfd_api v2 = versioned(2, kV2Size);
  if (abi_version == 1) return &v1;
  if (abi_version == 2) return &v2;
  if (abi_version == 3) return &kApi;
  return nullptr;
}

}  // extern "C"
