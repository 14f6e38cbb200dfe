#include "armlab/util/process_memory.hpp"

#include <cstdint>
#include <cstdlib>  // defines __GLIBC__ on glibc

#if defined(__GLIBC__)
#include <malloc.h>
#include <sys/mman.h>
#endif

namespace armlab {

namespace {
bool freedMemoryIsKept = false;
}

void keepFreedMemoryForReuse() {
#if defined(__GLIBC__)
  constexpr int kTrimThreshold = 256 << 20;
  constexpr int kMmapThreshold = 32 << 20;  // glibc's largest accepted value on 64-bit
  mallopt(M_TRIM_THRESHOLD, kTrimThreshold);
  mallopt(M_MMAP_THRESHOLD, kMmapThreshold);
  freedMemoryIsKept = true;
#endif
}

void prefaultHeap(std::size_t bytes) {
#if defined(__GLIBC__)
  constexpr std::size_t kHugePage = std::size_t{2} << 20, kPage = 4096, kLargest = std::size_t{30} << 20;
  if (!freedMemoryIsKept || bytes == 0 || bytes > kLargest) return;
  const std::size_t region = (bytes + kHugePage - 1) / kHugePage * kHugePage;
  // One block from the top of the heap, a 2 MiB-aligned stretch of it asked for in huge pages and touched, then
  // freed: with the trim threshold above it stays mapped, and the allocations that follow are carved from it.
  char* block = static_cast<char*>(std::malloc(region + kHugePage));
  if (!block) return;
  const auto start = reinterpret_cast<std::uintptr_t>(block);
  const std::uintptr_t aligned = (start + kHugePage - 1) & ~(kHugePage - 1);
  madvise(reinterpret_cast<void*>(aligned), region, MADV_HUGEPAGE);  // refused (THP off): 4 KiB pages, still touched
  for (std::size_t offset = 0; offset < region; offset += kPage) reinterpret_cast<volatile char*>(aligned)[offset] = 0;
  std::free(block);
  // glibc carves the next allocations from the start of the freed block, below the aligned stretch: a spacer up to
  // it, kept for the life of the process and never written beyond its header, makes them start in the huge pages.
  // (If glibc placed things otherwise, the only loss is the speed-up.)
  const std::size_t head = aligned - start;
  static void* spacer = nullptr;
  if (!spacer && head > 64) spacer = std::malloc(head - 32);
#else
  (void)bytes;
#endif
}

}  // namespace armlab
