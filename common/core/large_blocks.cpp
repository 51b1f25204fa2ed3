#include "core/large_blocks.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <sys/mman.h>

namespace gouge {

namespace {
constexpr std::size_t kHugePage = std::size_t(2) << 20;
constexpr std::size_t kHeader = 64; // a mapped block 64-byte aligned, a heap block as malloc
constexpr std::uint64_t kMapped = 0x6d61707065646231ULL, kHeap = 0x6865617020626c31ULL;

struct Header {
  std::uint64_t kind;  ///< kMapped or kHeap
  std::size_t bytes;   ///< what the caller asked for
  std::size_t mapping; ///< bytes mapped (kMapped only)
};
static_assert(sizeof(Header) <= kHeader);

Header* header_of(void* block) {
  return reinterpret_cast<Header*>(static_cast<char*>(block) - kHeader);
}

/// A mapping of a multiple of 2 MiB starting on a 2 MiB boundary (so that every page of it
/// can be a huge page), zero-filled by the kernel.
void* map_block(std::size_t bytes) {
  const std::size_t mapping = (bytes + kHeader + kHugePage - 1) / kHugePage * kHugePage;
  void* raw = mmap(nullptr, mapping + kHugePage, PROT_READ | PROT_WRITE,
                   MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) return nullptr;
  const auto start = reinterpret_cast<std::uintptr_t>(raw);
  const std::uintptr_t aligned = (start + kHugePage - 1) / kHugePage * kHugePage;
  if (aligned > start) munmap(raw, aligned - start);
  const std::uintptr_t end = start + mapping + kHugePage;
  if (end > aligned + mapping)
    munmap(reinterpret_cast<void*>(aligned + mapping), end - aligned - mapping);
  auto* base = reinterpret_cast<char*>(aligned);
#ifdef MADV_HUGEPAGE
  madvise(base, mapping, MADV_HUGEPAGE); // a hint: failure leaves ordinary pages
#endif
  *reinterpret_cast<Header*>(base) = {kMapped, bytes, mapping};
  return base + kHeader;
}

void* heap_block(std::size_t bytes, bool zero) {
  void* raw = zero ? std::calloc(1, bytes + kHeader) : std::malloc(bytes + kHeader);
  if (!raw) return nullptr;
  *static_cast<Header*>(raw) = {kHeap, bytes, 0};
  return static_cast<char*>(raw) + kHeader;
}
} // namespace

void* large_block_malloc(std::size_t bytes) {
  return bytes >= kLargeBlockBytes ? map_block(bytes) : heap_block(bytes, false);
}

void* large_block_calloc(std::size_t count, std::size_t size) {
  if (size && count > SIZE_MAX / size) return nullptr;
  const std::size_t bytes = count * size;
  return bytes >= kLargeBlockBytes ? map_block(bytes) : heap_block(bytes, true);
}

void large_block_free(void* block) {
  if (!block) return;
  Header* h = header_of(block);
  if (h->kind == kMapped)
    munmap(h, h->mapping);
  else
    std::free(h);
}

void* large_block_realloc(void* block, std::size_t bytes) {
  if (!block) return large_block_malloc(bytes);
  Header* h = header_of(block);
  if (h->kind == kHeap && bytes < kLargeBlockBytes) {
    void* raw = std::realloc(h, bytes + kHeader);
    if (!raw) return nullptr;
    static_cast<Header*>(raw)->bytes = bytes;
    return static_cast<char*>(raw) + kHeader;
  }
  void* moved = large_block_malloc(bytes);
  if (!moved) return nullptr; // the old block stays valid, as with realloc
  std::memcpy(moved, block, std::min(bytes, h->bytes));
  large_block_free(block);
  return moved;
}

} // namespace gouge
