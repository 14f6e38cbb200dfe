// Cost of one estimator update (one control step: predict with the applied torque, correct with the measured q) —
// issue 15's targets: the EKF under 1 µs on the 2-link arm, under 5 µs on a 6-joint chain. Also the Kalman filters
// and the observer, and a whole 10 s §4.6.2 run (P-SMC) with each estimator against none.
//   ./build/bench/core/armlab_bench_estimator --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// The machine may be shared: read the minimum or the median of the repetitions, and compare rows of one run.
#include <benchmark/benchmark.h>

#include "armlab/estimation/state_estimator.hpp"
#include "armlab/model/robot_library.hpp"
#include "armlab/model/two_link_arm.hpp"
#include "armlab/scenario/presets.hpp"
#include "armlab/scenario/scenario.hpp"

namespace {

void estimatorUpdate(benchmark::State& state, const std::string& robot, const std::string& kind,
                     const std::string& model = "constant_velocity", int jacobianEvery = 1) {
  const std::unique_ptr<armlab::DynamicsModel> arm =
      robot == "two_link" ? std::make_unique<armlab::TwoLinkArm>(armlab::TwoLinkLumpedParameters{}, true)
                          : armlab::makeDynamicRobot(robot, true);
  const int n = arm->dof();
  armlab::EstimatorSpec spec;
  spec.kind = kind;
  spec.model = model;
  spec.jacobianEvery = jacobianEvery;
  const auto estimator = armlab::makeStateEstimator(spec, n);
  estimator->reset(*arm, 1e-3);
  armlab::Vector y = armlab::Vector::LinSpaced(n, 0.3, -0.5), torque = armlab::Vector::LinSpaced(n, 2.0, -1.0);
  estimator->initialize(y);
  double t = 0.0;
  for (auto _ : state) {
    // A moving measurement, so that each update works on a new state (and the compiler cannot hoist anything).
    t += 1e-3;
    y[0] = 0.3 + 0.2 * t;
    estimator->update(y, torque);
    benchmark::DoNotOptimize(estimator->velocity().data());
  }
}

void tenSecondRun(benchmark::State& state, const std::string& preset) {
  const armlab::Scenario scenario = armlab::loadPreset(preset);
  for (auto _ : state) {
    armlab::Simulator simulator(armlab::buildSimulation(scenario, 2));  // P-SMC
    benchmark::DoNotOptimize(simulator.run());
  }
}

const int registered = [] {
  const std::pair<const char*, const char*> kinds[] = {
      {"ekf", "constant_velocity"}, {"kalman", "constant_velocity"}, {"kalman", "constant_acceleration"},
      {"high_gain", "constant_velocity"}, {"sliding_mode", "constant_velocity"}};
  for (const char* robot : {"two_link", "scara", "puma560", "ur5e"}) {
    for (const auto& [kind, model] : kinds) {
      std::string name = std::string("EstimatorUpdate/") + robot + "/" + kind;
      if (std::string(kind) == "kalman") name += std::string("/") + model;
      benchmark::RegisterBenchmark(name.c_str(), [robot = std::string(robot), kind = std::string(kind),
                                                  model = std::string(model)](benchmark::State& s) {
        estimatorUpdate(s, robot, kind, model);
      })->Unit(benchmark::kNanosecond);
    }
  }
  // The EKF re-linearised every 10th update only (estimator.jacobian_every = 10).
  for (const char* robot : {"two_link", "scara", "puma560", "ur5e"}) {
    const std::string name = std::string("EstimatorUpdate/") + robot + "/ekf/jacobian_every_10";
    benchmark::RegisterBenchmark(name.c_str(), [robot = std::string(robot)](benchmark::State& s) {
      estimatorUpdate(s, robot, "ekf", "constant_velocity", 10);
    })->Unit(benchmark::kNanosecond);
  }
  for (const char* preset : {"s4_6_2_noise", "s4_6_2_noise_kalman", "s4_6_2_noise_kalman_ca", "s4_6_2_noise_ekf",
                             "s4_6_2_noise_high_gain", "s4_6_2_noise_sliding_mode"})
    benchmark::RegisterBenchmark((std::string("TenSecondRun/psmc/") + preset).c_str(),
                                 [preset = std::string(preset)](benchmark::State& s) { tenSecondRun(s, preset); })
        ->Unit(benchmark::kMillisecond);
  return 0;
}();

}  // namespace

BENCHMARK_MAIN();
