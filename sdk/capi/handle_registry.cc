#include "capi/handle_registry.h"

#include <mutex>
#include <new>
#include <vector>

#include "core/error.h"
#include "core/text.h"

namespace lfd::capi {
namespace {

constexpr uint32_t kChunkBits = 10;
constexpr uint32_t kChunkSize = 1u << kChunkBits;
constexpr uint32_t kMaxChunks = 1u << 14;  // 16M handles
constexpr int32_t kExclusive = -1;

struct Slot {
  // generation << 8 | kind; kind 0 = free. Changed only under `users` == -1
  // (or while free), read lock-free by lookups.
  std::atomic<uint64_t> tag{0};
  std::atomic<int32_t> users{0};
  void* object = nullptr;
  Deleter deleter = nullptr;
};

struct Chunk {
  Slot slots[kChunkSize];
};

std::atomic<Chunk*> g_chunks[kMaxChunks];
std::mutex g_mutex;  // guards allocation: free list and chunk creation
std::vector<uint32_t>* g_free = nullptr;
uint32_t g_next = 0;
std::atomic<uint64_t> g_live{0};

Slot* slot_at(uint32_t index) {
  const uint32_t c = index >> kChunkBits;
  if (c >= kMaxChunks) return nullptr;
  Chunk* chunk = g_chunks[c].load(std::memory_order_acquire);
  return chunk ? &chunk->slots[index & (kChunkSize - 1)] : nullptr;
}

uintptr_t encode(uint32_t index, uint32_t gen, Kind kind) {
  return (static_cast<uintptr_t>(gen) << 32) | (static_cast<uintptr_t>(kind) << 24) |
         (static_cast<uintptr_t>(index) + 1);
}

}  // namespace

const char* kind_name(Kind k) {
  switch (k) {
    case Kind::kConfig: return "config";
    case Kind::kDataset: return "dataset";
    case Kind::kEnv: return "env";
    case Kind::kLearner: return "learner";
    case Kind::kPolicy: return "policy";
    case Kind::kVecEnv: return "vector env";
  }
  return "object";
}

uintptr_t register_object(Kind kind, void* object, Deleter deleter) {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (!g_free) g_free = new std::vector<uint32_t>();
  uint32_t index;
  if (!g_free->empty()) {
    index = g_free->back();
    g_free->pop_back();
  } else {
    if (g_next >= kChunkSize * kMaxChunks - 1)
      fail(LFD_E_OUT_OF_MEMORY, "too many live lfd handles (%u)", g_next);
    const uint32_t c = g_next >> kChunkBits;
    if (!g_chunks[c].load(std::memory_order_relaxed))
      g_chunks[c].store(new Chunk(), std::memory_order_release);
    index = g_next++;
  }
  Slot* s = slot_at(index);
  const uint64_t old = s->tag.load(std::memory_order_relaxed);
  uint32_t gen = static_cast<uint32_t>(old >> 8) + 1;
  if (gen == 0) gen = 1;
  s->object = object;
  s->deleter = deleter;
  s->users.store(0, std::memory_order_relaxed);
  s->tag.store((static_cast<uint64_t>(gen) << 8) | static_cast<uint8_t>(kind),
               std::memory_order_release);
  g_live.fetch_add(1, std::memory_order_relaxed);
  return encode(index, gen, kind);
}

void Lease::release() noexcept {
  if (!users_) return;
  if (access_ == Access::kExclusive)
    users_->store(0, std::memory_order_release);
  else
    users_->fetch_sub(1, std::memory_order_release);
  users_ = nullptr;
}

static Slot* check(uintptr_t handle, Kind kind, const char* arg, uint64_t* tag_out) {
  if (handle == 0)
    fail(LFD_E_INVALID_HANDLE, "argument '%s' is NULL; expected %s %s", arg,
         indefinite_article(kind_name(kind)), kind_name(kind));
  const uint64_t h = handle;
  const uint32_t low = static_cast<uint32_t>(h & 0xFFFFFFu);
  const uint8_t hkind = static_cast<uint8_t>((h >> 24) & 0xFF);
  const uint32_t gen = static_cast<uint32_t>(h >> 32);
  Slot* s = low ? slot_at(low - 1) : nullptr;
  if (!s || hkind == 0 || hkind > 6 || gen == 0)
    fail(LFD_E_INVALID_HANDLE, "argument '%s' is not an lfd handle; expected %s %s", arg,
         indefinite_article(kind_name(kind)), kind_name(kind));
  if (hkind != static_cast<uint8_t>(kind))
    fail(LFD_E_INVALID_HANDLE, "argument '%s' is %s %s handle; expected %s %s", arg,
         indefinite_article(kind_name(static_cast<Kind>(hkind))),
         kind_name(static_cast<Kind>(hkind)), indefinite_article(kind_name(kind)),
         kind_name(kind));
  const uint64_t want = (static_cast<uint64_t>(gen) << 8) | hkind;
  if (s->tag.load(std::memory_order_acquire) != want)
    fail(LFD_E_INVALID_HANDLE, "argument '%s' is %s %s handle that was already destroyed", arg,
         indefinite_article(kind_name(kind)), kind_name(kind));
  *tag_out = want;
  return s;
}

Lease acquire(uintptr_t handle, Kind kind, Access access, const char* arg) {
  uint64_t want;
  Slot* s = check(handle, kind, arg, &want);
  if (access == Access::kExclusive) {
    int32_t expected = 0;
    if (!s->users.compare_exchange_strong(expected, kExclusive, std::memory_order_acquire))
      fail(LFD_E_BUSY, "%s '%s' is in use by another call (one thread at a time per handle)",
           kind_name(kind), arg);
  } else {
    int32_t n = s->users.load(std::memory_order_relaxed);
    do {
      if (n < 0)
        fail(LFD_E_BUSY, "%s '%s' is being modified by another call", kind_name(kind), arg);
    } while (!s->users.compare_exchange_weak(n, n + 1, std::memory_order_acquire));
  }
  // Re-check after taking the slot: a destroy may have finished in between.
  if (s->tag.load(std::memory_order_acquire) != want) {
    if (access == Access::kExclusive)
      s->users.store(0, std::memory_order_release);
    else
      s->users.fetch_sub(1, std::memory_order_release);
    fail(LFD_E_INVALID_HANDLE, "argument '%s' is %s %s handle that was already destroyed", arg,
         indefinite_article(kind_name(kind)), kind_name(kind));
  }
  Lease l;
  l.obj_ = s->object;
  l.users_ = &s->users;
  l.access_ = access;
  return l;
}

void destroy(uintptr_t handle, Kind kind, const char* arg) {
  if (handle == 0) return;
  uint64_t want;
  Slot* s = check(handle, kind, arg, &want);
  int32_t expected = 0;
  if (!s->users.compare_exchange_strong(expected, kExclusive, std::memory_order_acquire))
    fail(LFD_E_BUSY, "cannot destroy %s '%s' while another call is using it", kind_name(kind),
         arg);
  uint64_t tag = want;
  // Retire the generation (kind 0 = free) so every later lookup fails.
  if (!s->tag.compare_exchange_strong(tag, want & ~uint64_t{0xFF}, std::memory_order_acq_rel)) {
    s->users.store(0, std::memory_order_release);
    fail(LFD_E_INVALID_HANDLE, "argument '%s' is %s %s handle that was already destroyed", arg,
         indefinite_article(kind_name(kind)), kind_name(kind));
  }
  void* obj = s->object;
  Deleter del = s->deleter;
  s->object = nullptr;
  s->deleter = nullptr;
  s->users.store(0, std::memory_order_release);
  {
    std::lock_guard<std::mutex> lock(g_mutex);
    const uint32_t index = static_cast<uint32_t>(handle & 0xFFFFFFu) - 1;
    try {
      g_free->push_back(index);
    } catch (const std::bad_alloc&) {
      // The slot is lost for reuse; harmless.
    }
  }
  g_live.fetch_sub(1, std::memory_order_relaxed);
  if (del) del(obj);
}

uint64_t live_handles() { return g_live.load(std::memory_order_relaxed); }

}  // namespace lfd::capi
