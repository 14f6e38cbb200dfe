// Sweep throughput (issue 12): draws per second per core of 10 s 2-link runs (1 kHz RK4, §4.6 base with its
// perturbations drawn) for each controller, as sweep rows (scenario from the spec, run, metrics, CSV row written)
// against the same draws as plain runs in one process; the speed-up from 1 to 2 threads (oneTBB) and from 1 to 2
// MPI ranks (armlab-cli under mpirun, whole process). Peak memory against the draw count: bench/sweep/memory.sh.
//   ./build/bench/sweep/armlab_bench_sweep --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
// The machine is shared and virtualised: read figures against bench/core's MachineReference and repeat them quiet.
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "armlab/control/registry.hpp"
#include "armlab/sweep/sweep_runner.hpp"
#include "armlab/util/process_memory.hpp"

namespace {

namespace fs = std::filesystem;
using namespace armlab;
using namespace armlab::sweep;

/// §4.6's base with one controller of `kind`, masses ±20 % and noise amplitude drawn per draw.
std::string specText(const std::string& kind, int samples, double duration = 10.0) {
  return R"({"name": "bench", "base": {"preset": "s4_6_2_noise", "set": {"controllers": [{"kind": ")" + kind +
         R"("}], "simulation.duration": )" + std::to_string(duration) + R"(}},
    "design": {"kind": "monte_carlo", "samples": )" + std::to_string(samples) + R"(},
    "factors": [{"path": "perturbations.mass_percent", "distribution": {"kind": "uniform", "min": -20, "max": 20}},
                {"path": "perturbations.noise.position", "distribution": {"kind": "uniform", "min": 0, "max": 0.03}}]})";
}

fs::path scratch(const std::string& name) {
  return fs::temp_directory_path() / ("armlab_bench_sweep_" + std::to_string(::getpid()) + "_" + name);
}

/// A sweep draw as the sweep runs it: the draw's scenario through the parser, the run, metrics, its CSV row.
void sweepRows(benchmark::State& state, const std::string& kind) {
  const SweepSpec spec = parseSweepSpec(specText(kind, 1000000));
  const fs::path file = scratch("rows.csv");
  std::FILE* out = std::fopen(file.c_str(), "wb");
  std::uint64_t draw = 0;
  for (auto _ : state) {
    const std::string rows = drawRows(spec, draw++);
    std::fwrite(rows.data(), 1, rows.size(), out);
    std::fflush(out);
  }
  std::fclose(out);
  fs::remove(file);
  state.counters["draws_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

/// The same draws as plain runs: scenarios built once beforehand, runScenario only.
void plainRuns(benchmark::State& state, const std::string& kind) {
  const SweepSpec spec = parseSweepSpec(specText(kind, 1000000));
  std::vector<Scenario> scenarios;
  for (std::uint64_t i = 0; i < 64; ++i) scenarios.push_back(scenarioForDraw(spec, i));
  std::size_t next = 0;
  for (auto _ : state) {
    const RunResult run = runScenario(scenarios[next++ % scenarios.size()]);
    benchmark::DoNotOptimize(run.metrics.joints.data());
  }
  state.counters["draws_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

/// A whole shard (200 CTC draws) through the oneTBB pipeline at state.range(0) threads.
void shardThreads(benchmark::State& state) {
  constexpr int draws = 200;
  const SweepSpec spec = parseSweepSpec(specText("ctc", draws));
  for (auto _ : state) {
    state.PauseTiming();
    const fs::path folder = scratch("threads");
    fs::remove_all(folder);
    prepareFolder(spec, folder.string());
    ShardOptions options;
    options.threads = static_cast<int>(state.range(0));
    state.ResumeTiming();
    runShard(spec, folder.string(), options);
    state.PauseTiming();
    fs::remove_all(folder);
    state.ResumeTiming();
  }
  state.counters["draws_per_s"] =
      benchmark::Counter(static_cast<double>(draws * state.iterations()), benchmark::Counter::kIsRate);
}

/// armlab-cli sweep of 600 CTC draws under mpirun -np state.range(0), one thread per rank (process start included).
void mpiRanks(benchmark::State& state) {
  const std::string mpirun = ARMLAB_MPIRUN;
  if (mpirun.empty()) {
    state.SkipWithError("mpirun not found");
    return;
  }
  constexpr int draws = 600;
  const fs::path spec = scratch("mpi.json");
  std::ofstream(spec) << specText("ctc", draws);
  for (auto _ : state) {
    const fs::path folder = scratch("mpi");
    fs::remove_all(folder);
    const std::string command = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " + mpirun + " -np " +
                                std::to_string(state.range(0)) + " --oversubscribe " + ARMLAB_CLI_PATH + " sweep " +
                                spec.string() + " --out " + folder.string() + " --threads 1 --quiet";
    if (std::system(command.c_str()) != 0) state.SkipWithError("mpirun failed");
    state.PauseTiming();
    fs::remove_all(folder);
    state.ResumeTiming();
  }
  fs::remove(spec);
  state.counters["draws_per_s"] =
      benchmark::Counter(static_cast<double>(draws * state.iterations()), benchmark::Counter::kIsRate);
}

const int registered = [] {
  armlab::keepFreedMemoryForReuse();  // as armlab-cli does
  for (const auto& info : controllerKinds()) {
    benchmark::RegisterBenchmark(("SweepDraw/" + info.kind + "/rows_written").c_str(),
                                 [kind = info.kind](benchmark::State& s) { sweepRows(s, kind); })
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("SweepDraw/" + info.kind + "/plain_run").c_str(),
                                 [kind = info.kind](benchmark::State& s) { plainRuns(s, kind); })
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::RegisterBenchmark("SweepShard/ctc_200_draws/threads", shardThreads)
      ->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
  benchmark::RegisterBenchmark("SweepMpi/ctc_600_draws/ranks", mpiRanks)
      ->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
  return 0;
}();

}  // namespace

BENCHMARK_MAIN();
