/* fake_adapter.c -- a minimal adapter library (liblfd_fakesim.so) for the loader tests,
 * written against lfd_adapter.h alone: one task "counter" (obs = the step count, reward =
 * the action, ends after `length` steps, option length=N), one task "broken" whose create
 * fails with LFD_E_FORMAT, and fields and an expert through the version-2 callback fields.
 * Built twice more: with FAKE_NO_ENTRY (no entry symbol) and FAKE_WRONG_ABI. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lfd/lfd_adapter.h"

typedef struct counter {
  float t;
  uint32_t length;
} counter;

static const char* const kFieldNames[] = {"count"};
static const uint32_t kFieldOffsets[] = {0};
static const uint32_t kFieldSizes[] = {1};
static const float kLow[] = {-1.0f};
static const float kHigh[] = {1.0f};

static int32_t c_reset(uint64_t seed, float* obs, void* user) {
  counter* c = (counter*)user;
  (void)seed;
  c->t = 0.0f;
  obs[0] = c->t;
  return 0;
}

static int32_t c_step(const float* act, float* obs, float* reward, uint32_t* flags, void* user) {
  counter* c = (counter*)user;
  if (act[0] < -0.99f) return lfd_set_error(LFD_E_INTERNAL, "fakesim: the action -1 breaks me");
  c->t += 1.0f;
  obs[0] = c->t;
  *reward = act[0];
  *flags = c->t >= (float)c->length ? LFD_END_TERMINATED : 0u;
  return 0;
}

static int32_t c_expert(const float* obs, float* act, void* user) {
  (void)obs;
  (void)user;
  act[0] = 0.5f;
  return 0;
}

static void c_destroy(void* user) { free(user); }

static lfd_status fake_describe(const char* task, char* buf, size_t capacity, char* err) {
  const char* text = "length=3 [1..100]: steps per episode";
  if (strcmp(task, "counter") != 0) {
    snprintf(err, LFD_ADAPTER_ERROR_MAX, "fakesim has no task '%s'", task);
    return LFD_E_NOT_FOUND;
  }
  if (strlen(text) + 1 > capacity) return LFD_E_INVALID_ARGUMENT;
  memcpy(buf, text, strlen(text) + 1);
  return LFD_OK;
}

static lfd_status fake_create(const char* task, uint32_t n, const char* const* keys,
                              const char* const* values, lfd_env_callbacks* cb, void** user,
                              char* err) {
  uint32_t length = 3, i;
  counter* c;
  if (strcmp(task, "broken") == 0) {
    snprintf(err, LFD_ADAPTER_ERROR_MAX, "fakesim: model file broken.xml: XML Error at line 2");
    return LFD_E_FORMAT;
  }
  if (strcmp(task, "counter") != 0) {
    snprintf(err, LFD_ADAPTER_ERROR_MAX, "no task 'fakesim:%s'; known tasks: fakesim:counter",
             task);
    return LFD_E_NOT_FOUND;
  }
  for (i = 0; i < n; ++i) {
    if (strcmp(keys[i], "length") == 0) {
      length = (uint32_t)atoi(values[i]);
      if (length < 1 || length > 100) {
        snprintf(err, LFD_ADAPTER_ERROR_MAX, "fakesim:counter: option 'length' is '%s'",
                 values[i]);
        return LFD_E_CONFIG;
      }
    } else {
      snprintf(err, LFD_ADAPTER_ERROR_MAX, "fakesim:counter: unknown option '%s'", keys[i]);
      return LFD_E_CONFIG;
    }
  }
  c = (counter*)calloc(1, sizeof *c);
  if (c == NULL) return LFD_E_OUT_OF_MEMORY;
  c->length = length;
  memset(cb, 0, sizeof *cb);
  cb->struct_size = sizeof *cb;
  cb->obs_dim = 1;
  cb->act_dim = 1;
  cb->action_kind = LFD_SPACE_BOX;
  cb->action_low = kLow;
  cb->action_high = kHigh;
  cb->name = "fakesim:counter";
  cb->reset = c_reset;
  cb->step = c_step;
  cb->destroy = c_destroy;
  cb->num_fields = 1;
  cb->field_names = kFieldNames;
  cb->field_offsets = kFieldOffsets;
  cb->field_sizes = kFieldSizes;
  cb->expert_act = c_expert;
  *user = c;
  return LFD_OK;
}

#ifndef FAKE_NO_ENTRY
__attribute__((visibility("default"))) const lfd_adapter_table* lfd_adapter_entry(uint32_t v) {
  static lfd_adapter_table table;
  if (v < 1) return NULL;
  table.struct_size = sizeof table;
#ifdef FAKE_WRONG_ABI
  table.abi_version = LFD_ADAPTER_ABI_VERSION + 1;
#else
  table.abi_version = LFD_ADAPTER_ABI_VERSION;
#endif
  table.prefix = FAKE_PREFIX;
  table.tasks = "counter,broken";
  table.describe = fake_describe;
  table.create = fake_create;
  return &table;
}
#endif
