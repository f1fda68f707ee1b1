// The handle registry: every handle a host holds is an encoded (slot index,
// generation, kind) triple, never a pointer. Lookups check all three and a
// per-slot busy counter, so NULL, stale, wrong-kind and concurrently used
// handles are refused instead of dereferenced.
#ifndef LFD_SDK_CAPI_HANDLE_REGISTRY_H_
#define LFD_SDK_CAPI_HANDLE_REGISTRY_H_

#include <atomic>
#include <cstdint>

namespace lfd::capi {

enum class Kind : uint8_t { kConfig = 1, kDataset = 2, kEnv = 3, kLearner = 4, kPolicy = 5,
                          kVecEnv = 6 };
const char* kind_name(Kind k);

enum class Access { kShared, kExclusive };

using Deleter = void (*)(void*);

// Registers `object` (owned from now on, freed with `deleter`) and returns
// its handle value. Throws LFD_E_OUT_OF_MEMORY when the registry is full.
uintptr_t register_object(Kind kind, void* object, Deleter deleter);

// A successful lookup: the object and the access held until destruction.
class Lease {
 public:
  Lease() = default;
  Lease(const Lease&) = delete;
  Lease& operator=(const Lease&) = delete;
  Lease(Lease&& o) noexcept : obj_(o.obj_), users_(o.users_), access_(o.access_) {
    o.users_ = nullptr;
  }
  Lease& operator=(Lease&& o) noexcept {
    if (this != &o) {
      release();
      obj_ = o.obj_;
      users_ = o.users_;
      access_ = o.access_;
      o.users_ = nullptr;
    }
    return *this;
  }
  ~Lease() { release(); }
  void release() noexcept;
  void* get() const { return obj_; }

 private:
  friend Lease acquire(uintptr_t, Kind, Access, const char*);
  void* obj_ = nullptr;
  std::atomic<int32_t>* users_ = nullptr;
  Access access_ = Access::kShared;
};

// Looks up a handle for `kind`; `arg` names the argument in error messages.
// Throws LFD_E_INVALID_HANDLE (NULL, unknown, destroyed, wrong kind) or
// LFD_E_BUSY (in use by another thread in a conflicting way).
Lease acquire(uintptr_t handle, Kind kind, Access access, const char* arg);

// Destroys the object behind a handle. handle 0 is a no-op. Throws like
// acquire (exclusive).
void destroy(uintptr_t handle, Kind kind, const char* arg);

// Number of live handles (for tests and leak checks).
uint64_t live_handles();

}  // namespace lfd::capi

#endif  // LFD_SDK_CAPI_HANDLE_REGISTRY_H_
