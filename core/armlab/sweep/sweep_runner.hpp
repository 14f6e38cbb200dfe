#pragma once
// Runs a sweep's draws and writes its outputs (issue 12). One row per (draw, controller), in draw order, streamed
// to a shard file as draws finish, so memory stays flat in the number of draws and an interrupted sweep keeps every
// finished row. A local run is shard 0 of 1; MPI ranks and batch-scheduler tasks run shards K of M; finishing joins
// the shards in order into rows.csv, rows.mat and the summary, so every partition gives the same bytes.
//
// Folder layout (docs/sweeps.md):
//   DIR/sweep.json                 the canonical spec (base resolved): a folder holds one sweep
//   DIR/shards/shard-K-of-M.csv    rows of draws [N·K/M, N·(K+1)/M), no header; ".partial" while running
//   DIR/rows.csv, DIR/rows.mat     all rows, header first (written atomically)
//   DIR/summary.json, DIR/summary.csv, DIR/pairs.csv
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "armlab/sweep/sweep_spec.hpp"

namespace armlab::sweep {

/// The first draw of shard `shard` of `shards` (the end of the last is drawCount()).
std::uint64_t shardBegin(std::uint64_t draws, std::uint64_t shard, std::uint64_t shards);

/// CSV header: draw, controller, label, the factor paths, status, diverged_time, diverged_joint, then every metric
/// per joint (iae_1, ise_1, …).
std::vector<std::string> columnNames(const SweepSpec& spec);

/// The CSV lines of one draw (one per controller, each ending in '\n'): runs every controller on the draw's
/// scenario. A draw whose scenario is rejected gives rows with status "failed"; a run that diverges gives
/// status "diverged" with the time and joint from the simulator's message, and its metrics left empty (nan).
std::string drawRows(const SweepSpec& spec, std::uint64_t draw);

struct ShardOptions {
  std::uint64_t shard = 0, shards = 1;
  int threads = 0;      ///< 0: all cores
  bool resume = false;  ///< continue the shard's partial file instead of refusing to overwrite it
  const std::atomic<bool>* stop = nullptr;  ///< set (e.g. by SIGINT): no new draw starts; finished ones are kept
  /// Called from the writing thread after each draw: (draws of this shard done, draws of this shard).
  std::function<void(std::uint64_t, std::uint64_t)> progress;
};

struct ShardResult {
  std::uint64_t firstDraw = 0, endDraw = 0;
  std::uint64_t resumedDraws = 0;  ///< found finished in the partial file
  std::uint64_t doneDraws = 0;     ///< finished now, resumed included
  bool complete = false;
};

/// Writes DIR/sweep.json (or checks that the one there is this sweep's) and creates DIR/shards.
void prepareFolder(const SweepSpec& spec, const std::string& folder);
/// Runs one shard (threads through oneTBB; rows in draw order whatever the thread count).
ShardResult runShard(const SweepSpec& spec, const std::string& folder, const ShardOptions& options);

/// Counts the shards found in DIR/shards (M of shard-K-of-M), 0 if none; throws if they disagree.
std::uint64_t shardCountInFolder(const std::string& folder);
/// Joins shards 0..M−1 (all must be complete) into rows.csv, then writes rows.mat and the summary.
void finishSweep(const SweepSpec& spec, const std::string& folder, std::uint64_t shards);

/// Reads the canonical spec kept in DIR/sweep.json.
SweepSpec loadFolderSpec(const std::string& folder);

/// Splits one CSV record of the sweep's files (RFC 4180 quoting: labels may hold commas).
std::vector<std::string> splitCsvRecord(const std::string& line);

/// Summary settings: bootstrap resamples and the fixed seed they use.
constexpr int kBootstrapResamples = 2000;
std::uint64_t bootstrapSeed(const SweepSpec& spec);

}  // namespace armlab::sweep
