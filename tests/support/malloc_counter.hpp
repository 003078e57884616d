#pragma once
// Counts heap allocations (malloc, calloc, realloc, operator new: all go through malloc in glibc)
// made by this thread (or, with kAllThreads, by every thread of the process: a step's worker
// thread too) while a MallocCounter is alive. Link tests/support/malloc_counter.cpp into a
// test executable to interpose malloc; C libraries (CHOLMOD, BLAS) are seen too.

namespace myofem::test {

class MallocCounter {
 public:
  enum Scope { kThisThread, kAllThreads };
  explicit MallocCounter(Scope scope = kThisThread);
  ~MallocCounter();
  MallocCounter(const MallocCounter&) = delete;
  MallocCounter& operator=(const MallocCounter&) = delete;
  /// Allocations counted so far.
  long count() const;

 private:
  Scope scope_;
};

}  // namespace myofem::test
