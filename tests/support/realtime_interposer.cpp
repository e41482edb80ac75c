// Test-only probes for the real-time harness (runtime/rt/realtime_scope.h): every allocation,
// free and lock acquisition made by a thread inside a RealtimeScope is counted.
//
// * Allocations. Plain builds replace malloc, calloc, realloc, free and the aligned variants
//   for the whole process (a definition in the executable wins over libc's) and forward to
//   glibc's __libc_* entry points, so no dlsym is needed on the allocation path. operator
//   new/delete in libstdc++ call malloc/free, so they are covered too (also inside shared
//   libraries: PortAudio, RtAudio, libjack). Under AddressSanitizer or ThreadSanitizer the
//   sanitizer owns malloc, so we use its documented hook instead
//   (__sanitizer_install_malloc_and_free_hooks, compiler-rt allocator_interface.h), which sees
//   the same calls.
// * Locks. pthread_mutex_lock/trylock/timedlock, rwlock read/write (incl. try) and
//   pthread_cond_wait/timedwait are replaced by counting wrappers that forward to the next
//   definition (dlsym RTLD_NEXT: glibc's, or the sanitizer's interceptor). std::mutex and
//   std::shared_mutex go through these. Not seen: spin locks built on atomics, futex() used
//   directly, and glibc-internal locking (e.g. inside malloc itself, already counted as an
//   allocation).
#include <dlfcn.h>
#include <pthread.h>

#include <atomic>
#include <cerrno>
#include <cstddef>

#include "runtime/rt/realtime_scope.h"

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define JALI_SANITIZER_ALLOCATOR 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define JALI_SANITIZER_ALLOCATOR 1
#endif
#endif

using jali::rt::count_allocation;
using jali::rt::count_free;
using jali::rt::count_lock;

#ifdef JALI_SANITIZER_ALLOCATOR

extern "C" int __sanitizer_install_malloc_and_free_hooks(
    void (*malloc_hook)(const volatile void*, std::size_t), void (*free_hook)(const volatile void*));

namespace {
void on_malloc(const volatile void*, std::size_t) { count_allocation(); }
void on_free(const volatile void* p) {
  if (p != nullptr) count_free();
}
[[maybe_unused]] const bool g_hooks_installed = [] {
  __sanitizer_install_malloc_and_free_hooks(&on_malloc, &on_free);
  jali::rt::mark_probe_installed(jali::rt::kAllocationProbe);
  return true;
}();
}  // namespace

#else

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void __libc_free(void*);
void* __libc_memalign(std::size_t, std::size_t);
void* __libc_valloc(std::size_t);
void* __libc_pvalloc(std::size_t);

void* malloc(std::size_t n) {
  count_allocation();
  return __libc_malloc(n);
}
void* calloc(std::size_t count, std::size_t n) {
  count_allocation();
  return __libc_calloc(count, n);
}
void* realloc(void* p, std::size_t n) {
  count_allocation();
  return __libc_realloc(p, n);
}
void free(void* p) {
  if (p != nullptr) count_free();
  __libc_free(p);
}
void* memalign(std::size_t alignment, std::size_t n) {
  count_allocation();
  return __libc_memalign(alignment, n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) {
  count_allocation();
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) {
  if (alignment < sizeof(void*) || (alignment & (alignment - 1)) != 0) return EINVAL;
  count_allocation();
  void* p = __libc_memalign(alignment, n);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
void* valloc(std::size_t n) {
  count_allocation();
  return __libc_valloc(n);
}
void* pvalloc(std::size_t n) {
  count_allocation();
  return __libc_pvalloc(n);
}
}  // extern "C"

namespace {
[[maybe_unused]] const bool g_malloc_installed = [] {
  jali::rt::mark_probe_installed(jali::rt::kAllocationProbe);
  return true;
}();
}  // namespace

#endif

namespace {

// Resolves the next definition of `name` once; thread-safe (a benign race stores the same value).
template <typename Fn>
Fn next_symbol(std::atomic<Fn>& slot, const char* name) {
  Fn f = slot.load(std::memory_order_acquire);
  if (f == nullptr) {
    f = reinterpret_cast<Fn>(dlsym(RTLD_NEXT, name));
    slot.store(f, std::memory_order_release);
  }
  return f;
}

std::atomic<int (*)(pthread_mutex_t*)> g_mutex_lock{nullptr};
std::atomic<int (*)(pthread_mutex_t*)> g_mutex_trylock{nullptr};
std::atomic<int (*)(pthread_mutex_t*, const struct timespec*)> g_mutex_timedlock{nullptr};
std::atomic<int (*)(pthread_rwlock_t*)> g_rw_rdlock{nullptr};
std::atomic<int (*)(pthread_rwlock_t*)> g_rw_wrlock{nullptr};
std::atomic<int (*)(pthread_rwlock_t*)> g_rw_tryrdlock{nullptr};
std::atomic<int (*)(pthread_rwlock_t*)> g_rw_trywrlock{nullptr};
std::atomic<int (*)(pthread_cond_t*, pthread_mutex_t*)> g_cond_wait{nullptr};
std::atomic<int (*)(pthread_cond_t*, pthread_mutex_t*, const struct timespec*)> g_cond_timedwait{nullptr};

[[maybe_unused]] const bool g_locks_installed = [] {
  // Resolve eagerly at start-up (single-threaded), so the wrappers never call dlsym later.
  next_symbol(g_mutex_lock, "pthread_mutex_lock");
  next_symbol(g_mutex_trylock, "pthread_mutex_trylock");
  next_symbol(g_mutex_timedlock, "pthread_mutex_timedlock");
  next_symbol(g_rw_rdlock, "pthread_rwlock_rdlock");
  next_symbol(g_rw_wrlock, "pthread_rwlock_wrlock");
  next_symbol(g_rw_tryrdlock, "pthread_rwlock_tryrdlock");
  next_symbol(g_rw_trywrlock, "pthread_rwlock_trywrlock");
  next_symbol(g_cond_wait, "pthread_cond_wait");
  next_symbol(g_cond_timedwait, "pthread_cond_timedwait");
  jali::rt::mark_probe_installed(jali::rt::kLockProbe);
  return true;
}();

}  // namespace

extern "C" {

int pthread_mutex_lock(pthread_mutex_t* m) {
  count_lock();
  return next_symbol(g_mutex_lock, "pthread_mutex_lock")(m);
}
int pthread_mutex_trylock(pthread_mutex_t* m) {
  count_lock();
  return next_symbol(g_mutex_trylock, "pthread_mutex_trylock")(m);
}
int pthread_mutex_timedlock(pthread_mutex_t* m, const struct timespec* t) {
  count_lock();
  return next_symbol(g_mutex_timedlock, "pthread_mutex_timedlock")(m, t);
}
int pthread_rwlock_rdlock(pthread_rwlock_t* l) {
  count_lock();
  return next_symbol(g_rw_rdlock, "pthread_rwlock_rdlock")(l);
}
int pthread_rwlock_wrlock(pthread_rwlock_t* l) {
  count_lock();
  return next_symbol(g_rw_wrlock, "pthread_rwlock_wrlock")(l);
}
int pthread_rwlock_tryrdlock(pthread_rwlock_t* l) {
  count_lock();
  return next_symbol(g_rw_tryrdlock, "pthread_rwlock_tryrdlock")(l);
}
int pthread_rwlock_trywrlock(pthread_rwlock_t* l) {
  count_lock();
  return next_symbol(g_rw_trywrlock, "pthread_rwlock_trywrlock")(l);
}
int pthread_cond_wait(pthread_cond_t* c, pthread_mutex_t* m) {
  count_lock();
  return next_symbol(g_cond_wait, "pthread_cond_wait")(c, m);
}
int pthread_cond_timedwait(pthread_cond_t* c, pthread_mutex_t* m, const struct timespec* t) {
  count_lock();
  return next_symbol(g_cond_timedwait, "pthread_cond_timedwait")(c, m, t);
}

}  // extern "C"
