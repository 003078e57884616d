#include "fem/sparse/recycling_allocator.hpp"

#include <SuiteSparse_config.h>

#include <cstdlib>
#include <cstring>

namespace myofem {
namespace {

// Each block carries its size in a 16-byte header (keeps the payload 16-byte aligned).
constexpr size_t kHeader = 16;
constexpr int kSlots = 64;

struct FreeList {
  void* block[kSlots] = {};
  size_t size[kSlots] = {};
  int count = 0;
  ~FreeList() {
    for (int i = 0; i < count; ++i) std::free(block[i]);
  }
};
thread_local FreeList free_list;

size_t& size_of(void* block) { return *static_cast<size_t*>(block); }
void* payload(void* block) { return static_cast<char*>(block) + kHeader; }
void* block_of(void* p) { return static_cast<char*>(p) - kHeader; }

void* recycle_malloc(size_t n) {
  FreeList& fl = free_list;
  for (int i = fl.count - 1; i >= 0; --i) {
    if (fl.size[i] == n) {
      void* b = fl.block[i];
      fl.block[i] = fl.block[fl.count - 1];
      fl.size[i] = fl.size[fl.count - 1];
      --fl.count;
      return payload(b);
    }
  }
  void* b = std::malloc(n + kHeader);
  if (b == nullptr) return nullptr;
  size_of(b) = n;
  return payload(b);
}

void recycle_free(void* p) {
  if (p == nullptr) return;
  void* b = block_of(p);
  FreeList& fl = free_list;
  if (fl.count == kSlots) {
    // Full of blocks of sizes no longer asked for (an earlier muscle's factor, in a process
    // that built several): give back the oldest, so that the current factor's blocks are kept
    // and its next factorisation recycles them.
    std::free(fl.block[0]);
    std::memmove(fl.block, fl.block + 1, sizeof(void*) * (kSlots - 1));
    std::memmove(fl.size, fl.size + 1, sizeof(size_t) * (kSlots - 1));
    --fl.count;
  }
  fl.block[fl.count] = b;
  fl.size[fl.count] = size_of(b);
  ++fl.count;
}

void* recycle_calloc(size_t count, size_t each) {
  const size_t n = count * each;
  if (each != 0 && n / each != count) return nullptr;  // overflow
  void* p = recycle_malloc(n);
  if (p != nullptr) std::memset(p, 0, n);
  return p;
}

void* recycle_realloc(void* p, size_t n) {
  if (p == nullptr) return recycle_malloc(n);
  const size_t old = size_of(block_of(p));
  if (old == n) return p;
  void* q = recycle_malloc(n);
  if (q == nullptr) return nullptr;
  std::memcpy(q, p, old < n ? old : n);
  recycle_free(p);
  return q;
}

}  // namespace

void install_recycling_allocator() {
  static const bool installed = [] {
    SuiteSparse_config.malloc_func = recycle_malloc;
    SuiteSparse_config.calloc_func = recycle_calloc;
    SuiteSparse_config.realloc_func = recycle_realloc;
    SuiteSparse_config.free_func = recycle_free;
    return true;
  }();
  (void)installed;
}

}  // namespace myofem
