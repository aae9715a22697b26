#pragma once
// The per-thread heap allocation count and the scope that reads it, shared by the two ways of
// counting: the tests' replacement operator new (allocation_counter.hpp) and the fuzz targets'
// sanitizer malloc hook (fuzz/fuzz_support.hpp), each of which increments heap_allocations.

namespace ampc::test {

/// Allocations per thread, so that another thread's work is not blamed on the code under test.
inline thread_local long heap_allocations = 0;

/// Counts the heap allocations the calling thread makes while it is alive.
class AllocationScope {
 public:
  AllocationScope() noexcept : start_(heap_allocations) {}
  [[nodiscard]] long count() const noexcept { return heap_allocations - start_; }

 private:
  long start_;
};

}  // namespace ampc::test
