#include "linalg/suitesparse_memory.h"

#include <algorithm>
#include <array>
#include <cstdlib>
#include <cstring>
#include <mutex>

#include <SuiteSparse_config.h>

namespace flexmbd::suitesparse_memory {

namespace {

// Every block carries its capacity in a header of 16 bytes, which keeps malloc's alignment.
struct alignas(16) Header {
  std::size_t capacity;
  std::size_t reserved;
};

constexpr std::size_t kCachedBlocks = 256;

struct Cache {
  std::mutex mutex;
  // Free blocks (their headers); a fixed array, so that the cache itself never allocates.
  std::array<Header*, kCachedBlocks> blocks{};
  std::size_t count = 0;
  std::size_t bytes = 0;
};

// Never destroyed: SuiteSparse may free memory during static destruction.
Cache& cache() {
  static Cache* c = new Cache;
  return *c;
}

// At most this much waits in the cache; a freed block beyond it goes back to the system.
constexpr std::size_t kMaxCachedBytes = std::size_t(2) << 30;

void* fromHeader(Header* h) { return h + 1; }
Header* toHeader(void* p) { return static_cast<Header*>(p) - 1; }

void* allocate(std::size_t n) {
  if (n == 0) n = 1;
  {
    Cache& c = cache();
    std::lock_guard<std::mutex> lock(c.mutex);
    // The smallest cached block that holds n and wastes at most a quarter of n.
    std::size_t best = c.count;
    for (std::size_t i = 0; i < c.count; ++i) {
      const std::size_t cap = c.blocks[i]->capacity;
      if (cap >= n && cap - n <= n / 4 && (best == c.count || cap < c.blocks[best]->capacity))
        best = i;
    }
    if (best != c.count) {
      Header* h = c.blocks[best];
      c.blocks[best] = c.blocks[--c.count];
      c.bytes -= h->capacity;
      return fromHeader(h);
    }
  }
  Header* h = static_cast<Header*>(std::malloc(sizeof(Header) + n));
  if (!h) return nullptr;
  h->capacity = n;
  return fromHeader(h);
}

void release(void* p) {
  if (!p) return;
  Header* h = toHeader(p);
  {
    Cache& c = cache();
    std::lock_guard<std::mutex> lock(c.mutex);
    if (c.count < c.blocks.size() && c.bytes + h->capacity <= kMaxCachedBytes) {
      c.blocks[c.count++] = h;
      c.bytes += h->capacity;
      return;
    }
  }
  std::free(h);
}

void* allocateZeroed(std::size_t n, std::size_t size) {
  if (size != 0 && n > static_cast<std::size_t>(-1) / size) return nullptr;
  void* p = allocate(n * size);
  if (p) std::memset(p, 0, n * size);
  return p;
}

void* reallocate(void* p, std::size_t n) {
  if (!p) return allocate(n);
  Header* h = toHeader(p);
  if (h->capacity >= n) return p;
  void* q = allocate(n);
  if (!q) return nullptr;  // p stays valid, as realloc's contract says
  std::memcpy(q, p, h->capacity);
  release(p);
  return q;
}

}  // namespace

void install() {
  static std::once_flag once;
  std::call_once(once, [] {
    SuiteSparse_config.malloc_func = allocate;
    SuiteSparse_config.calloc_func = allocateZeroed;
    SuiteSparse_config.realloc_func = reallocate;
    SuiteSparse_config.free_func = release;
  });
}

namespace {
// Before main: no SuiteSparse block of this program is allocated by another allocator.
const bool installed_at_start = (install(), true);
}  // namespace

void trim() {
  Cache& c = cache();
  std::array<Header*, kCachedBlocks> blocks;
  std::size_t count;
  {
    std::lock_guard<std::mutex> lock(c.mutex);
    blocks = c.blocks;
    count = c.count;
    c.count = 0;
    c.bytes = 0;
  }
  for (std::size_t i = 0; i < count; ++i) std::free(blocks[i]);
}

std::size_t cachedBytes() {
  Cache& c = cache();
  std::lock_guard<std::mutex> lock(c.mutex);
  return c.bytes;
}

}  // namespace flexmbd::suitesparse_memory
