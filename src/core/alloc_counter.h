#pragma once
/// \file
/// Counting allocation hook for tests and the benchmark (non-negotiable 1: prove the frame path
/// allocates nothing).
///
/// Linking the `gw_alloc_counter` target replaces global operator new/delete (all forms) and,
/// where the C library allows it (glibc, no AddressSanitizer), malloc/calloc/realloc/free, with
/// versions that count every allocation in a relaxed atomic. Nothing else changes.
/// Memory: none. Complexity: O(1) extra per allocation.

#include <cstdint>

namespace gw::alloc {

/// Allocations (operator new + malloc family, where hooked) since process start.
std::uint64_t Count();
/// Allocations made by the calling thread (the frame path's own, while another thread, e.g.
/// the drift check's, allocates beside it).
std::uint64_t ThreadCount();
/// True if malloc/calloc/realloc are counted too (false under ASan, which owns malloc).
bool CountsMalloc();

/// Counts the allocations made during its lifetime.
class Scope {
 public:
  Scope() : start_(Count()) {}
  [[nodiscard]] std::uint64_t allocations() const { return Count() - start_; }

 private:
  std::uint64_t start_;
};

/// Counts the calling thread's allocations during its lifetime.
class ThreadScope {
 public:
  ThreadScope() : start_(ThreadCount()) {}
  [[nodiscard]] std::uint64_t allocations() const { return ThreadCount() - start_; }

 private:
  std::uint64_t start_;
};

}  // namespace gw::alloc
