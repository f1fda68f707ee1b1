/* abi_layout.h -- the frozen binary layout of include/lfd/lfd.h on x86_64 (LP64).
 *
 * Every public struct's size, every member's offset and type, every lfd_api slot and
 * every macro value, as X-macro lists. The compile-time checks (header_c.c as C99 and
 * C11, header_cxx17.cc) and the run-time table test (api_table_test.c) expand them.
 * A change to any value here is an ABI change: only append members to structs that the
 * library fills with struct_size checks, only append slots to lfd_api after the
 * "end of version N" marker, and never change a shipped value.
 */
#ifndef LFD_TESTS_ABI_ABI_LAYOUT_H_
#define LFD_TESTS_ABI_ABI_LAYOUT_H_

#include "lfd/lfd.h"

/* The function table's slots and each version's size: generated from lfd.h
   (scripts/gen_api.py). The sizes of released versions never change; the
   ABI tests and abidiff against the release baselines check that. */
#include "abi_slots_generated.h"

/* The released tables' sizes, frozen by hand: the generated sizes must equal them. */
#define LFD_ABI_FROZEN_V1_TABLE_SIZE 528 /* lfd 1.0 */
#define LFD_ABI_FROZEN_V2_TABLE_SIZE 592 /* lfd 1.1 */

/* S(type, size) */
#define LFD_ABI_STRUCT_SIZES(S)  \
  S(struct lfd_dataset_info, 64) \
  S(lfd_level_info, 56)          \
  S(lfd_episode_info, 24)        \
  S(struct lfd_env_info, 168)    \
  S(lfd_env_callbacks, 152)      \
  S(lfd_progress, 80)            \
  S(lfd_record_options, 48)      \
  S(lfd_train_report, 56)        \
  S(struct lfd_policy_info, 168) \
  S(lfd_eval_result, 40)         \
  S(lfd_eval_options, 32)        \
  S(lfd_status, 4)               \
  S(lfd_log_fn, 8)               \
  S(lfd_progress_fn, 8)          \
  S(lfd_get_api_fn, 8)

/* F(type, member, offset, member type). Function-pointer members are listed with the
   member type `lfd_abi_fnptr`; their exact signatures are checked in header_cxx17.cc. */
#define LFD_ABI_STRUCT_FIELDS(F)                          \
  F(struct lfd_dataset_info, struct_size, 0, uint32_t)    \
  F(struct lfd_dataset_info, obs_dim, 4, uint32_t)        \
  F(struct lfd_dataset_info, act_dim, 8, uint32_t)        \
  F(struct lfd_dataset_info, action_kind, 12, uint32_t)   \
  F(struct lfd_dataset_info, n_actions, 16, uint32_t)     \
  F(struct lfd_dataset_info, num_levels, 20, uint32_t)    \
  F(struct lfd_dataset_info, episodes, 24, uint64_t)      \
  F(struct lfd_dataset_info, steps, 32, uint64_t)         \
  F(struct lfd_dataset_info, num_fields, 40, uint32_t)    \
  F(struct lfd_dataset_info, open_episode, 44, uint32_t)  \
  F(struct lfd_dataset_info, mean_return, 48, double)     \
  F(struct lfd_dataset_info, success_rate, 56, double)    \
  F(lfd_level_info, struct_size, 0, uint32_t)             \
  F(lfd_level_info, level, 4, int32_t)                    \
  F(lfd_level_info, episodes, 8, uint64_t)                \
  F(lfd_level_info, steps, 16, uint64_t)                  \
  F(lfd_level_info, mean_return, 24, double)              \
  F(lfd_level_info, std_return, 32, double)               \
  F(lfd_level_info, success_rate, 40, double)             \
  F(lfd_level_info, mean_length, 48, double)              \
  F(lfd_episode_info, struct_size, 0, uint32_t)           \
  F(lfd_episode_info, quality_level, 4, int32_t)          \
  F(lfd_episode_info, steps, 8, uint32_t)                 \
  F(lfd_episode_info, end_flags, 12, uint32_t)            \
  F(lfd_episode_info, episode_return, 16, double)         \
  F(struct lfd_env_info, struct_size, 0, uint32_t)        \
  F(struct lfd_env_info, obs_dim, 4, uint32_t)            \
  F(struct lfd_env_info, act_dim, 8, uint32_t)            \
  F(struct lfd_env_info, action_kind, 12, uint32_t)       \
  F(struct lfd_env_info, n_actions, 16, uint32_t)         \
  F(struct lfd_env_info, horizon, 20, uint32_t)           \
  F(struct lfd_env_info, has_bounds, 24, uint32_t)        \
  F(struct lfd_env_info, has_expert, 28, uint32_t)        \
  F(struct lfd_env_info, state_dim, 32, uint32_t)         \
  F(struct lfd_env_info, num_fields, 36, uint32_t)        \
  F(struct lfd_env_info, name, 40, char[128])             \
  F(lfd_env_callbacks, struct_size, 0, uint32_t)          \
  F(lfd_env_callbacks, obs_dim, 4, uint32_t)              \
  F(lfd_env_callbacks, act_dim, 8, uint32_t)              \
  F(lfd_env_callbacks, action_kind, 12, uint32_t)         \
  F(lfd_env_callbacks, n_actions, 16, uint32_t)           \
  F(lfd_env_callbacks, horizon, 20, uint32_t)             \
  F(lfd_env_callbacks, state_dim, 24, uint32_t)           \
  F(lfd_env_callbacks, action_low, 32, const float*)      \
  F(lfd_env_callbacks, action_high, 40, const float*)     \
  F(lfd_env_callbacks, name, 48, const char*)             \
  F(lfd_env_callbacks, reset, 56, lfd_abi_fnptr)          \
  F(lfd_env_callbacks, step, 64, lfd_abi_fnptr)           \
  F(lfd_env_callbacks, get_state, 72, lfd_abi_fnptr)      \
  F(lfd_env_callbacks, set_state, 80, lfd_abi_fnptr)      \
  F(lfd_env_callbacks, destroy, 88, lfd_abi_fnptr)        \
  F(lfd_env_callbacks, num_fields, 96, uint32_t)          \
  F(lfd_env_callbacks, field_names, 104, const char* const*) \
  F(lfd_env_callbacks, field_offsets, 112, const uint32_t*) \
  F(lfd_env_callbacks, field_sizes, 120, const uint32_t*) \
  F(lfd_env_callbacks, expert_act, 128, lfd_abi_fnptr)    \
  F(lfd_env_callbacks, clone, 136, lfd_abi_fnptr)         \
  F(lfd_env_callbacks, render, 144, lfd_abi_fnptr)        \
  F(lfd_progress, struct_size, 0, uint32_t)               \
  F(lfd_progress, reserved, 4, uint32_t)                  \
  F(lfd_progress, done, 8, uint64_t)                      \
  F(lfd_progress, total, 16, uint64_t)                    \
  F(lfd_progress, elapsed_seconds, 24, double)            \
  F(lfd_progress, loss, 32, double)                       \
  F(lfd_progress, value, 40, double)                      \
  F(lfd_progress, phase, 48, const char*)                 \
  F(lfd_progress, stage, 56, const char*)                 \
  F(lfd_progress, loss_name, 64, const char*)             \
  F(lfd_progress, value_name, 72, const char*)            \
  F(lfd_record_options, struct_size, 0, uint32_t)         \
  F(lfd_record_options, episodes, 4, uint32_t)            \
  F(lfd_record_options, seed, 8, uint64_t)                \
  F(lfd_record_options, quality_level, 16, int32_t)       \
  F(lfd_record_options, only_successful, 20, uint32_t)    \
  F(lfd_record_options, noise, 24, float)                 \
  F(lfd_record_options, max_attempts, 28, uint32_t)       \
  F(lfd_record_options, random_prob, 32, float)           \
  F(lfd_record_options, max_steps, 40, uint64_t)          \
  F(lfd_train_report, struct_size, 0, uint32_t)           \
  F(lfd_train_report, finished, 4, uint32_t)              \
  F(lfd_train_report, iteration, 8, uint64_t)             \
  F(lfd_train_report, steps, 16, uint64_t)                \
  F(lfd_train_report, loss, 24, double)                   \
  F(lfd_train_report, validation_loss, 32, double)        \
  F(lfd_train_report, train_return, 40, double)           \
  F(lfd_train_report, elapsed_seconds, 48, double)        \
  F(struct lfd_policy_info, struct_size, 0, uint32_t)     \
  F(struct lfd_policy_info, obs_dim, 4, uint32_t)         \
  F(struct lfd_policy_info, act_dim, 8, uint32_t)         \
  F(struct lfd_policy_info, action_kind, 12, uint32_t)    \
  F(struct lfd_policy_info, n_actions, 16, uint32_t)      \
  F(struct lfd_policy_info, act_kind, 20, uint32_t)       \
  F(struct lfd_policy_info, num_networks, 24, uint32_t)   \
  F(struct lfd_policy_info, reserved, 28, uint32_t)       \
  F(struct lfd_policy_info, num_parameters, 32, uint64_t) \
  F(struct lfd_policy_info, algorithm, 40, char[128])     \
  F(lfd_eval_result, struct_size, 0, uint32_t)            \
  F(lfd_eval_result, episodes, 4, uint32_t)               \
  F(lfd_eval_result, mean_return, 8, double)              \
  F(lfd_eval_result, std_return, 16, double)              \
  F(lfd_eval_result, success_rate, 24, double)            \
  F(lfd_eval_result, mean_length, 32, double)             \
  F(lfd_eval_options, struct_size, 0, uint32_t)           \
  F(lfd_eval_options, episodes, 4, uint32_t)              \
  F(lfd_eval_options, seed, 8, uint64_t)                  \
  F(lfd_eval_options, progress, 16, lfd_progress_fn)      \
  F(lfd_eval_options, user, 24, void*)                    \
  F(lfd_api, struct_size, 0, uint32_t)                    \
  F(lfd_api, abi_version, 4, uint32_t)

/* M(macro, value): macro values are part of the ABI (they are compiled into hosts). */
#define LFD_ABI_MACROS(M)                                                       \
  M(LFD_VERSION_NUMBER,                                                         \
    LFD_VERSION_MAJOR * 1000000 + LFD_VERSION_MINOR * 1000 + LFD_VERSION_PATCH) \
  M(LFD_OK, 0)                                                                  \
  M(LFD_E_INVALID_ARGUMENT, 1)                                                  \
  M(LFD_E_INVALID_HANDLE, 2)                                                    \
  M(LFD_E_DIMENSION, 3)                                                         \
  M(LFD_E_NUMERIC, 4)                                                           \
  M(LFD_E_FORMAT, 5)                                                            \
  M(LFD_E_IO, 6)                                                                \
  M(LFD_E_CALLBACK, 7)                                                          \
  M(LFD_E_BUSY, 8)                                                              \
  M(LFD_E_CANCELLED, 9)                                                         \
  M(LFD_E_UNSUPPORTED, 10)                                                      \
  M(LFD_E_OUT_OF_MEMORY, 11)                                                    \
  M(LFD_E_STATE, 12)                                                            \
  M(LFD_E_CONFIG, 13)                                                           \
  M(LFD_E_NOT_FOUND, 14)                                                        \
  M(LFD_E_INTERNAL, 15)                                                         \
  M(LFD_E_BUFFER_TOO_SMALL, 16)                                                 \
  M(LFD_LIST_END, 17)                                                           \
  M(LFD_LOG_ERROR, 0)                                                           \
  M(LFD_LOG_WARNING, 1)                                                         \
  M(LFD_LOG_INFO, 2)                                                            \
  M(LFD_LOG_DEBUG, 3)                                                           \
  M(LFD_SPACE_BOX, 0)                                                           \
  M(LFD_SPACE_DISCRETE, 1)                                                      \
  M(LFD_END_TERMINATED, 0x1u)                                                   \
  M(LFD_END_TRUNCATED, 0x2u)                                                    \
  M(LFD_END_SUCCESS, 0x4u)                                                      \
  M(LFD_END_SIM_FAILURE, 0x8u)                                                  \
  M(LFD_NAME_MAX, 128)                                                          \
  M(LFD_ENV_CALLBACKS_V1_SIZE, 96)                                              \
  M(LFD_ACT_MEAN, 0)                                                            \
  M(LFD_ACT_ARGMAX, 1)                                                          \
  M(LFD_ACT_PROCEDURE, 2)                                                       \
  M(LFD_PROGRESS_PAUSE, 2)

/* N(status macro): every status code, for lfd_status_name() round trips. */
#define LFD_ABI_STATUSES(N)                                                               \
  N(LFD_OK)                                                                               \
  N(LFD_E_INVALID_ARGUMENT)                                                               \
  N(LFD_E_INVALID_HANDLE) N(LFD_E_DIMENSION) N(LFD_E_NUMERIC) N(LFD_E_FORMAT) N(LFD_E_IO) \
      N(LFD_E_CALLBACK) N(LFD_E_BUSY) N(LFD_E_CANCELLED) N(LFD_E_UNSUPPORTED)             \
          N(LFD_E_OUT_OF_MEMORY) N(LFD_E_STATE) N(LFD_E_CONFIG) N(LFD_E_NOT_FOUND)        \
              N(LFD_E_INTERNAL) N(LFD_E_BUFFER_TOO_SMALL) N(LFD_LIST_END)

/* I(type, init macro): every *_INIT macro must set struct_size to sizeof(type). */
#define LFD_ABI_INITS(I)                            \
  I(struct lfd_dataset_info, LFD_DATASET_INFO_INIT) \
  I(lfd_level_info, LFD_LEVEL_INFO_INIT)            \
  I(lfd_episode_info, LFD_EPISODE_INFO_INIT)        \
  I(struct lfd_env_info, LFD_ENV_INFO_INIT)         \
  I(lfd_record_options, LFD_RECORD_OPTIONS_INIT)    \
  I(lfd_train_report, LFD_TRAIN_REPORT_INIT)        \
  I(struct lfd_policy_info, LFD_POLICY_INFO_INIT)   \
  I(lfd_eval_result, LFD_EVAL_RESULT_INIT)          \
  I(lfd_eval_options, LFD_EVAL_OPTIONS_INIT)

/* The expected values are those of the x86_64 System V (LP64) ABI. */
#if defined(__x86_64__) && defined(__LP64__)
#define LFD_ABI_LAYOUT_KNOWN 1
#else
#define LFD_ABI_LAYOUT_KNOWN 0
#endif

#endif /* LFD_TESTS_ABI_ABI_LAYOUT_H_ */
