// The heap policy of the CLI and the benchmarks (armlab/util/process_memory.hpp): recordings allocated after
// prefaultHeap() find their memory mapped already, so a process's first runs take no page faults for them. Its own
// executable, so that the heap is as fresh as a CLI's; counted, not timed (the speed is docs/models.md's).
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <vector>

#include "armlab/sim/recording.hpp"
#include "armlab/util/process_memory.hpp"

namespace armlab {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kGlibcMalloc = false;  // AddressSanitizer's allocator does not use glibc's heap
#else
constexpr bool kGlibcMalloc = true;
#endif

long minorFaults() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_minflt;
}

// Three recordings of a 10 s, 1 kHz 2-link run (17 columns of 10 002 rows, 1.36 MB each), kept, as armlab-cli keeps
// every run's until it writes the files; the page faults their filling took.
long faultsOfThreeKeptRecordings(std::vector<Recording>& kept) {
  constexpr std::size_t kRows = 10002;
  const std::vector<double> row(17, 0.5);
  const long before = minorFaults();
  for (int r = 0; r < 3; ++r) {
    Recording& recording = kept.emplace_back();
    recording.configure(2, {});
    recording.reserve(kRows);
    for (std::size_t i = 0; i < kRows; ++i) recording.append(row.data());
  }
  return minorFaults() - before;
}

TEST(ProcessMemory, RecordingsAfterPrefaultHeapTakeNoPageFaults) {
  if (!kGlibcMalloc) GTEST_SKIP() << "AddressSanitizer replaces glibc's heap";
  keepFreedMemoryForReuse();
  prefaultHeap(3 * 17 * 10002 * sizeof(double));
  std::vector<Recording> kept;
  kept.reserve(6);
  const long prefaulted = faultsOfThreeKeptRecordings(kept);
  // The control: three more, into memory nobody touched yet (~330 faults each in 4 KiB pages), shows that the
  // count sees the faults that the prefault removed.
  const long fresh = faultsOfThreeKeptRecordings(kept);
  EXPECT_GT(fresh, 500) << "the fresh recordings should have faulted their pages in";
  EXPECT_LT(prefaulted, fresh / 20) << "prefaulted " << prefaulted << " faults, fresh " << fresh;
}

}  // namespace
}  // namespace armlab
