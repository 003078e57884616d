#include "support/malloc_counter.hpp"

#include <atomic>
#include <cstddef>

extern "C" {
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
}

namespace {
thread_local bool g_counting = false;
thread_local long g_count = 0;
std::atomic<bool> g_counting_all{false};
std::atomic<long> g_count_all{0};

inline void count_one() {
  if (g_counting) ++g_count;
  if (g_counting_all.load(std::memory_order_relaxed))
    g_count_all.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

// Interposed allocator entry points: count while a MallocCounter is alive, then defer to glibc.
extern "C" void* malloc(size_t n) {
  count_one();
  return __libc_malloc(n);
}
extern "C" void* calloc(size_t a, size_t b) {
  count_one();
  return __libc_calloc(a, b);
}
extern "C" void* realloc(void* p, size_t n) {
  count_one();
  return __libc_realloc(p, n);
}

namespace myofem::test {

MallocCounter::MallocCounter(Scope scope) : scope_(scope) {
  if (scope_ == kAllThreads) {
    g_count_all.store(0);
    g_counting_all.store(true);
    return;
  }
  g_count = 0;
  g_counting = true;
}
MallocCounter::~MallocCounter() {
  if (scope_ == kAllThreads)
    g_counting_all.store(false);
  else
    g_counting = false;
}
long MallocCounter::count() const { return scope_ == kAllThreads ? g_count_all.load() : g_count; }

}  // namespace myofem::test
