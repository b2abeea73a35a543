#include "cli/heap.h"

#include <cstdint>
#include <cstdlib>  // Also defines __GLIBC__ on glibc systems.

#ifdef __GLIBC__
#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>
#endif

namespace adaptune::cli {

void PrepareHeapForSignalBuffers() {
#ifdef __GLIBC__
  constexpr std::uintptr_t kHugePage = std::uintptr_t{2} << 20;
  constexpr int kGrowth = 64 << 20;
  mallopt(M_ARENA_MAX, 1);
  mallopt(M_MMAP_THRESHOLD, 16 << 20);
  mallopt(M_TRIM_THRESHOLD, 2 * kGrowth);
  mallopt(M_TOP_PAD, kGrowth);
  // Make the heap grow now (address space only: nothing is touched but the block header), then
  // mark its new, aligned part.
  // The probe is larger than any free space at the top of the heap so early in the process, and
  // below the mmap threshold, so the heap itself grows by it plus the top pad.
  const auto before = reinterpret_cast<std::uintptr_t>(sbrk(0));
  void* volatile probe = std::malloc(8 << 20);
  std::free(probe);
  const auto after = reinterpret_cast<std::uintptr_t>(sbrk(0));
  const std::uintptr_t lo = (before + kHugePage - 1) & ~(kHugePage - 1);
  const std::uintptr_t hi = after & ~(kHugePage - 1);
  if (before != static_cast<std::uintptr_t>(-1) && hi > lo) {
    // Advice only: an error (no THP support) leaves the heap as it was.
    (void)madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);
  }
  mallopt(M_TOP_PAD, 128 << 10);  // glibc's default again for later growth
#endif
}

}  // namespace adaptune::cli
