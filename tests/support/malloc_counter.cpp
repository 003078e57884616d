#include "support/malloc_counter.hpp"

#include <cstddef>

extern "C" {
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
}

namespace {
thread_local bool g_counting = false;
thread_local long g_count = 0;
}  // namespace

// Interposed allocator entry points: count while a MallocCounter is alive, then defer to glibc.
extern "C" void* malloc(size_t n) {
  if (g_counting) ++g_count;
  return __libc_malloc(n);
}
extern "C" void* calloc(size_t a, size_t b) {
  if (g_counting) ++g_count;
  return __libc_calloc(a, b);
}
extern "C" void* realloc(void* p, size_t n) {
  if (g_counting) ++g_count;
  return __libc_realloc(p, n);
}

namespace myofem::test {

MallocCounter::MallocCounter() {
  g_count = 0;
  g_counting = true;
}
MallocCounter::~MallocCounter() { g_counting = false; }
long MallocCounter::count() const { return g_count; }

}  // namespace myofem::test
