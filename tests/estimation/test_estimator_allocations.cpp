// The estimators allocate nothing per control step, and a run without one allocates nothing per step either: the
// simulator's inner loop stays allocation-free with the estimator in the feedback path (issue 15).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>

#include "armlab/estimation/state_estimator.hpp"
#include "armlab/model/robot_library.hpp"
#include "armlab/scenario/presets.hpp"
#include "armlab/scenario/scenario.hpp"

// Every heap allocation of this test binary, Eigen's included (Eigen calls malloc, not operator new), counted by
// interposing glibc's malloc. Not under AddressSanitizer, which replaces malloc itself: a block from glibc's
// __libc_malloc then reaches ASan's free, and the executable crashed before its first test (scripts/sanitize with
// every suite); there the counting tests are skipped.
namespace {
std::atomic<long> mallocCount{0};
}
#if defined(__SANITIZE_ADDRESS__)
#define ARMLAB_COUNTS_MALLOC 0
#else
#define ARMLAB_COUNTS_MALLOC 1
extern "C" void* __libc_malloc(std::size_t size);
extern "C" void* malloc(std::size_t size) {
  mallocCount.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
#endif
#define ARMLAB_SKIP_WITHOUT_COUNTER() \
  if (!ARMLAB_COUNTS_MALLOC) GTEST_SKIP() << "AddressSanitizer replaces malloc: allocations are not counted"

namespace armlab {
namespace {

TEST(EstimatorAllocations, TheCounterSeesEigenAllocations) {
  ARMLAB_SKIP_WITHOUT_COUNTER();
  const long before = mallocCount.load();
  Vector v(static_cast<Eigen::Index>(1000 + before % 7));
  v.setZero();
  EXPECT_GE(mallocCount.load() - before, 1);
}

TEST(EstimatorAllocations, SimulatorStepsDoNotAllocateWithOrWithoutAnEstimator) {
  ARMLAB_SKIP_WITHOUT_COUNTER();
  for (const char* name : {"s4_6_2_noise", "s4_6_2_noise_kalman", "s4_6_2_noise_kalman_ca", "s4_6_2_noise_ekf",
                           "s4_6_2_noise_high_gain", "s4_6_2_noise_sliding_mode"}) {
    for (const IntegratorScheme scheme : kIntegratorSchemes) {
      Scenario scenario = loadPreset(name);
      scenario.simulation.scheme = scheme;
      for (int controller = 0; controller < 3; ++controller) {
        Simulator simulator(buildSimulation(scenario, controller));
        for (int i = 0; i < 10; ++i) simulator.step();
        const long before = mallocCount.load();
        for (int i = 0; i < 2000; ++i) simulator.step();
        EXPECT_EQ(mallocCount.load() - before, 0)
            << name << " controller " << controller << " " << integratorKey(scheme);
      }
    }
  }
}

TEST(EstimatorAllocations, EkfOnASixJointChainDoesNotAllocate) {
  ARMLAB_SKIP_WITHOUT_COUNTER();
  const auto puma = makeDynamicRobot("puma560", true);
  EstimatorSpec spec;
  spec.kind = "ekf";
  const auto ekf = makeStateEstimator(spec, 6);
  ekf->reset(*puma, 1e-3);
  const Vector y = Vector::LinSpaced(6, 0.2, -0.4), torque = Vector::LinSpaced(6, 3.0, -2.0);
  ekf->initialize(y);
  ekf->update(y, torque);
  const long before = mallocCount.load();
  for (int i = 0; i < 100; ++i) ekf->update(y, torque);
  EXPECT_EQ(mallocCount.load() - before, 0);
}

}  // namespace
}  // namespace armlab
