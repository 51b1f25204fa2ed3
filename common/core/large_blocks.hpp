// Memory for the few very large, short-lived arrays of a remesh (the Cholesky factor and
// its single-precision copy, 50-150 MB each at 12k spheres), mapped with a transparent
// huge page hint. Each remesh frees the old factor and builds a new one; with 4 KiB pages
// the kernel then takes a page fault for every 4 KiB it hands out again (480,000 faults,
// 0.27 s of system time per remesh on a 12k paper injection in this project's VM). Blocks
// of 2 MiB pages take 512 times fewer. Where the kernel gives no huge pages (THP "never"),
// the hint is ignored and the memory is ordinary. Blocks below the threshold come from
// malloc. No effect on any computed value: only where the bytes live.
#pragma once

#include <cstddef>
#include <new>

namespace gouge {

/// Blocks of at least this many bytes are mapped with the huge page hint.
inline constexpr std::size_t kLargeBlockBytes = std::size_t(4) << 20;

/// Like malloc / calloc / realloc / free (same contracts, 16-byte alignment at least);
/// a block must be freed by large_block_free. Null on failure.
void* large_block_malloc(std::size_t bytes);
void* large_block_calloc(std::size_t count, std::size_t size);
void* large_block_realloc(void* block, std::size_t bytes);
void large_block_free(void* block);

/// std::allocator for vectors that can reach tens of megabytes.
template <class T>
struct LargeBlockAllocator {
  using value_type = T;
  LargeBlockAllocator() = default;
  template <class U>
  LargeBlockAllocator(const LargeBlockAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) {
    if (void* p = large_block_malloc(n * sizeof(T))) return static_cast<T*>(p);
    throw std::bad_alloc();
  }
  void deallocate(T* p, std::size_t) noexcept { large_block_free(p); }
  template <class U>
  bool operator==(const LargeBlockAllocator<U>&) const noexcept {
    return true;
  }
};

} // namespace gouge
