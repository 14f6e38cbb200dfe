// Simulated seconds per wall second of a 10 s, 1 kHz run (RK4, continuous control, full recording) of each
// controller on the 2-link arm with gravity tracking (4.103) — the figure issue #2 asks for — and the same with the
// controller sampled at 1 kHz (evaluated once per step instead of at every RK4 stage).
//   ./build/bench/core/armlab_bench_simulator --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// The counter "realtime" is simulated seconds per wall second (e.g. 3000 means 10 s in 3.3 ms), timed by a steady
// clock around the runs: Google Benchmark's kIsRate would divide by CPU time, which on a loaded machine (the thread
// waiting for a core) overstates it (issue 16: 2,444× printed for a wall figure of 1,520×).
#include <benchmark/benchmark.h>

#include <chrono>
#include <vector>

#include "armlab/control/registry.hpp"
#include "armlab/scenario/presets.hpp"
#include "armlab/scenario/scenario.hpp"
#include "armlab/util/process_memory.hpp"

namespace {

// Simulated seconds per wall second over `iterations` runs of `simulatedSeconds` each that took `wall` in all.
double wallClockRealTimeFactor(double simulatedSeconds, benchmark::IterationCount iterations,
                               std::chrono::steady_clock::duration wall) {
  const double wallSeconds = std::chrono::duration<double>(wall).count();
  return wallSeconds > 0.0 ? simulatedSeconds * static_cast<double>(iterations) / wallSeconds : 0.0;
}

void runTenSeconds(benchmark::State& state, const std::string& kind, const std::string& preset,
                   bool sampled = false, int recordEvery = 1) {
  armlab::Scenario scenario = armlab::loadPreset(preset);
  if (sampled) {
    // A digital controller at 1 kHz: the law is evaluated once per step and held (zero-order hold).
    scenario.simulation.controllerMode = armlab::ControllerMode::Sampled;
    scenario.simulation.controlPeriod = 1e-3;
  }
  scenario.controllers = {armlab::ControllerSpec{}};
  scenario.controllers[0].kind = kind;
  scenario.simulation.duration = 10.0;
  scenario.simulation.step = 1e-3;
  scenario.simulation.recordEvery = recordEvery;
  std::chrono::steady_clock::duration wall{};
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    armlab::Simulator simulator(armlab::buildSimulation(scenario));
    const auto status = simulator.run();
    benchmark::DoNotOptimize(simulator.recording().rowCount());
    wall += std::chrono::steady_clock::now() - start;
    if (status != armlab::SimulationStatus::Finished) state.SkipWithError(simulator.message().c_str());
  }
  state.counters["realtime"] = wallClockRealTimeFactor(scenario.simulation.duration, state.iterations(), wall);
}

const int registered = [] {
  for (const auto& info : armlab::controllerKinds()) {
    benchmark::RegisterBenchmark(("TenSecondRun/" + info.kind + "/default").c_str(),
                                 [kind = info.kind](benchmark::State& s) { runTenSeconds(s, kind, "default"); })
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("TenSecondRun/" + info.kind + "/default/sampled_1kHz").c_str(),
                                 [kind = info.kind](benchmark::State& s) { runTenSeconds(s, kind, "default", true); })
        ->Unit(benchmark::kMillisecond);
  }
  // What the recording costs: the same CTC run keeping one row in 1000 (11 rows instead of 10,001).
  benchmark::RegisterBenchmark("TenSecondRun/ctc/default/record_every_1000",
                               [](benchmark::State& s) { runTenSeconds(s, "ctc", "default", false, 1000); })
      ->Unit(benchmark::kMillisecond);
  // The perturbed §4.14 case (plant ≠ model, staged disturbance) for the proposed hybrid controller.
  benchmark::RegisterBenchmark("TenSecondRun/hybrid/s4_14_from_rest",
                               [](benchmark::State& s) { runTenSeconds(s, "hybrid", "s4_14_from_rest"); })
      ->Unit(benchmark::kMillisecond);
  // A control for the machine, not ArmLab code: this shared 2-core VM has slow phases lasting seconds in which the
  // TenSecondRuns take 1.5–1.7× longer, and so does a plain write of 1.4 MB (a 10 s run's recording) interleaved
  // with them in one process, while a CPU-bound loop does not change (docs/models.md, Speed). Read the figures above
  // against this one: ~0.06 ms in a quiet phase, 0.09–0.2 ms in a slow one.
  benchmark::RegisterBenchmark("MachineReference/write_1.4MB", [](benchmark::State& s) {
    std::vector<double> memory(175000);
    for (auto _ : s) {
      for (std::size_t i = 0; i < memory.size(); ++i) memory[i] = 0.5 * static_cast<double>(i);
      benchmark::DoNotOptimize(memory.data());
      benchmark::ClobberMemory();
    }
  })->Unit(benchmark::kMillisecond);
  return 0;
}();

}  // namespace

// The CLI and the workbench run with the same heap policy (armlab/util/process_memory.hpp).
int main(int argc, char** argv) {
  armlab::keepFreedMemoryForReuse();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
