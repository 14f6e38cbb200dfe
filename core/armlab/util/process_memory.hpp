#pragma once
// Heap policy for processes that run many simulations (the CLI, the workbench, the benchmarks).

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

}  // namespace armlab
