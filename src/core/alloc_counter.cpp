// The one file of the core allowed to name the allocator: it is the allocator's witness, linked
// only into tests, the benchmark and the executable, never into the core libraries.
#include "core/alloc_counter.h"

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<std::uint64_t> g_count{0};
// Zero-initialised, no constructor: static TLS, usable from the first malloc of every thread.
thread_local std::uint64_t t_count = 0;
inline void Bump() {
  g_count.fetch_add(1, std::memory_order_relaxed);
  ++t_count;
}
}  // namespace

namespace gw::alloc {
std::uint64_t Count() { return g_count.load(std::memory_order_relaxed); }
std::uint64_t ThreadCount() { return t_count; }
}  // namespace gw::alloc

#if defined(__SANITIZE_ADDRESS__)
#define GW_HOOK_MALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define GW_HOOK_MALLOC 0
#endif
#endif
#if !defined(GW_HOOK_MALLOC) && defined(__GLIBC__)
#define GW_HOOK_MALLOC 1
#endif
#if !defined(GW_HOOK_MALLOC)
#define GW_HOOK_MALLOC 0
#endif

#if GW_HOOK_MALLOC
// glibc exports its implementation under __libc_* names; defining malloc in the program
// interposes it for every library (glibc documents this as "replacing malloc").
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t n) {
  Bump();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t m) {
  Bump();
  return __libc_calloc(n, m);
}
void* realloc(void* p, std::size_t n) {
  Bump();
  return __libc_realloc(p, n);
}
void free(void* p) { __libc_free(p); }
void* aligned_alloc(std::size_t a, std::size_t n) {
  Bump();
  return __libc_memalign(a, n);
}
void* memalign(std::size_t a, std::size_t n) {
  Bump();
  return __libc_memalign(a, n);
}
int posix_memalign(void** out, std::size_t a, std::size_t n) {
  Bump();
  void* p = __libc_memalign(a, n);
  if (p == nullptr) return 12;  // ENOMEM
  *out = p;
  return 0;
}
}
namespace gw::alloc {
bool CountsMalloc() { return true; }
}  // namespace gw::alloc
// operator new goes through our malloc, which counts: do not count twice.
#define GW_NEW_COUNT()
#else
namespace gw::alloc {
bool CountsMalloc() { return false; }
}  // namespace gw::alloc
#define GW_NEW_COUNT() Bump()
#endif

namespace {
void* NewImpl(std::size_t n) {
  GW_NEW_COUNT();
  if (n == 0) n = 1;
  void* p = std::malloc(n);
  if (p == nullptr) std::abort();  // the core is built without exceptions: no bad_alloc
  return p;
}
void* NewAligned(std::size_t n, std::align_val_t a) {
  GW_NEW_COUNT();
  if (n == 0) n = 1;
  const std::size_t al = static_cast<std::size_t>(a);
  void* p = std::aligned_alloc(al, (n + al - 1) / al * al);
  if (p == nullptr) std::abort();
  return p;
}
}  // namespace

void* operator new(std::size_t n) { return NewImpl(n); }
void* operator new[](std::size_t n) { return NewImpl(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return NewImpl(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return NewImpl(n); }
void* operator new(std::size_t n, std::align_val_t a) { return NewAligned(n, a); }
void* operator new[](std::size_t n, std::align_val_t a) { return NewAligned(n, a); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
