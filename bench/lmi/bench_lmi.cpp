// Solve time of the 2-link LMI problems on DSDP (issue 5 target: under 2 ms each).
#include <benchmark/benchmark.h>

#include "armlab/lmi/gain_lmi.hpp"

namespace {

using armlab::Vector;

void analysis(benchmark::State& state, double kp, double kv) {
  const Vector kpv = Vector::Constant(2, kp), kvv = Vector::Constant(2, kv);
  for (auto _ : state) {
    const armlab::lmi::GainAnalysis result = armlab::lmi::analyzeGain(kpv, kvv);
    if (result.status != armlab::lmi::SdpStatus::Optimal) state.SkipWithError("analysis not optimal");
    benchmark::DoNotOptimize(result.beta);
  }
}
// Table 4.1's RBF gains (kp 25, kv 10) and the likely intended hybrid pair (kp 250, kv 25, C8).
BENCHMARK_CAPTURE(analysis, kp25_kv10, 25.0, 10.0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(analysis, kp250_kv25, 250.0, 25.0)->Unit(benchmark::kMillisecond);

void synthesis(benchmark::State& state) {
  armlab::lmi::SynthesisOptions options;  // 2 joints, bound 5, q_min 0.01
  for (auto _ : state) {
    const armlab::lmi::GainSynthesis result = armlab::lmi::synthesizeGains(options);
    if (result.status != armlab::lmi::SdpStatus::Optimal) state.SkipWithError("synthesis not optimal");
    benchmark::DoNotOptimize(result.gamma);
  }
}
BENCHMARK(synthesis)->Unit(benchmark::kMillisecond);

// The Eigen certificate alone (Hamiltonian iteration), for comparison.
void frequencyCertificate(benchmark::State& state) {
  const armlab::Matrix A = armlab::lmi::pdClosedLoopMatrix(Vector::Constant(2, 25.0), Vector::Constant(2, 10.0));
  for (auto _ : state) benchmark::DoNotOptimize(armlab::lmi::resolventPeak(A).value);
}
BENCHMARK(frequencyCertificate)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
