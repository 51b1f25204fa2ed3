// The allocator behind the Cholesky factor (core/large_blocks): malloc, calloc, realloc
// and free contracts on both sides of the mapping threshold, and CHOLMOD routed to it.
#include "core/large_blocks.hpp"
#include "pfv/cholesky_factor.hpp"

#include <gtest/gtest.h>

#include <cholmod.h>
#include <cstdint>
#include <cstring>

namespace gouge {
namespace {

// malloc's guarantee on x86-64, which CHOLMOD assumes.
bool aligned16(const void* p) {
  return reinterpret_cast<std::uintptr_t>(p) % 16 == 0;
}

// Both kinds of block must honour calloc's zero fill and be usable over their whole size:
// CHOLMOD relies on calloc'd workspace being zero.
TEST(LargeBlocks, CallocGivesZeroedAlignedWritableBlocksBelowAndAboveTheThreshold) {
  for (std::size_t bytes :
       {std::size_t(24), kLargeBlockBytes - 8, kLargeBlockBytes, 3 * kLargeBlockBytes + 12345}) {
    auto* p = static_cast<unsigned char*>(large_block_calloc(bytes / 8, 8));
    ASSERT_NE(p, nullptr) << bytes;
    EXPECT_TRUE(aligned16(p)) << bytes;
    std::size_t nonzero = 0;
    for (std::size_t q = 0; q < bytes / 8 * 8; ++q)
      nonzero += p[q] != 0;
    EXPECT_EQ(nonzero, 0u) << bytes;
    std::memset(p, 0xab, bytes / 8 * 8);
    large_block_free(p);
  }
  EXPECT_EQ(large_block_calloc(SIZE_MAX / 2, 4), nullptr); // overflow: null, as calloc
}

// realloc keeps the common prefix whichever side of the threshold each size falls on.
TEST(LargeBlocks, ReallocKeepsTheContentAcrossTheThresholdBothWays) {
  const std::size_t sizes[] = {100, kLargeBlockBytes + 100, 2 * kLargeBlockBytes + 4096,
                               kLargeBlockBytes / 2, 64};
  auto* p = static_cast<std::uint32_t*>(large_block_malloc(sizes[0]));
  ASSERT_NE(p, nullptr);
  std::size_t filled = sizes[0] / 4;
  for (std::size_t q = 0; q < filled; ++q)
    p[q] = static_cast<std::uint32_t>(q * 2654435761u);
  for (std::size_t s = 1; s < std::size(sizes); ++s) {
    p = static_cast<std::uint32_t*>(large_block_realloc(p, sizes[s]));
    ASSERT_NE(p, nullptr) << sizes[s];
    EXPECT_TRUE(aligned16(p)) << sizes[s];
    const std::size_t kept = std::min(filled, sizes[s] / 4);
    std::size_t wrong = 0;
    for (std::size_t q = 0; q < kept; ++q)
      wrong += p[q] != static_cast<std::uint32_t>(q * 2654435761u);
    EXPECT_EQ(wrong, 0u) << "after realloc to " << sizes[s];
    for (std::size_t q = kept; q < sizes[s] / 4; ++q)
      p[q] = static_cast<std::uint32_t>(q * 2654435761u);
    filled = sizes[s] / 4;
  }
  large_block_free(p);
  large_block_free(nullptr); // a no-op, as free(nullptr)
}

// The factor is where the large blocks pay: every CHOLMOD allocation must go through
// them once a factor exists, or CHOLMOD would free blocks it did not get from free's pair.
TEST(LargeBlocks, CholmodAllocatesThroughThemOnceAFactorExists) {
  pfv::CholeskyFactor factor;
  EXPECT_EQ(SuiteSparse_config.malloc_func, &large_block_malloc);
  EXPECT_EQ(SuiteSparse_config.calloc_func, &large_block_calloc);
  EXPECT_EQ(SuiteSparse_config.realloc_func, &large_block_realloc);
  EXPECT_EQ(SuiteSparse_config.free_func, &large_block_free);
}

} // namespace
} // namespace gouge
