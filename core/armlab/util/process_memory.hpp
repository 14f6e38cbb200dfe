#pragma once
// Heap policy for processes that run many simulations (the CLI, the workbench, the benchmarks).

#include <cstddef>

namespace armlab {

/// Keeps memory freed by one run in the process for the next instead of handing it back to the kernel.
///
/// A 10 s, 1 kHz recording is ~1.4 MB in 17 columns of 80 kB. With glibc's defaults, freeing them at the end of a run
/// trims the heap top, so the next run takes a fresh page fault for every 4 KiB page it records; on this project's
/// (virtualised) machine a fault costs ~10 µs, which made the faults, not the simulation, half of a CTC run
/// (bench/core back to back: 7.6 ms per 10 s run and 144 k faults over the benchmark → 3.7 ms and 0.5 k faults).
/// Sets glibc's trim threshold to 256 MiB (freed memory below that stays mapped) and a fixed mmap threshold of
/// 32 MiB (smaller blocks come from the reusable heap).
/// Call once, early in main(). A no-op on other C libraries.
void keepFreedMemoryForReuse();

/// Maps and touches about `bytes` of heap for the allocations that follow, in 2 MiB pages where the kernel allows
/// it (transparent huge pages on request, MADV_HUGEPAGE), so that a process's first runs do not fault their
/// recordings in 4 KiB at a time. A process that keeps its runs' recordings (armlab-cli writes them after the last
/// run) needs fresh memory for every run, so the first run was not the only one that paid: on this project's
/// virtualised machine a 10 s, 1 kHz 2-link recording (1.4 MB, ~340 pages) took 3–7 ms of faults against a 2.3 ms
/// simulation, and one 2 MiB page costs ~0.1 ms. Call once, after keepFreedMemoryForReuse(), with what the process
/// is about to record; it does nothing without that policy (freed memory would go back to the kernel), on other C
/// libraries, or for more than 30 MiB (glibc would then map the block on its own and unmap it when freed).
void prefaultHeap(std::size_t bytes);

}  // namespace armlab
