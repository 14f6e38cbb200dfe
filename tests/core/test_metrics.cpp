// Metrics against closed-form integrals.
#include <gtest/gtest.h>

#include <cmath>

#include "armlab/metrics/metrics.hpp"
#include "armlab/util/error.hpp"

namespace armlab {
namespace {

Recording syntheticRecording(int rows, double dt, double (*error)(double), double (*torque)(double)) {
  Recording recording;
  recording.configure(1, {});
  std::vector<double> row(recording.columnCount(), 0.0);
  for (int r = 0; r < rows; ++r) {
    const double t = r * dt;
    row[Recording::kTime] = t;
    row[recording.errorColumn(0)] = error(t);
    row[recording.torqueColumn(0)] = torque(t);
    recording.append(row.data());
  }
  return recording;
}

TEST(Metrics, IntegralsOfASine) {
  const auto recording = syntheticRecording(
      20001, 1e-3 * M_PI / 2, [](double t) { return std::sin(t); }, [](double t) { return 2.0 * std::cos(t); });
  // t ∈ [0, 10π]: ∫|sin| = 20, ∫sin² = 5π, RMS of 2 cos = √2, peak 2.
  const RunMetrics m = computeMetrics(recording);
  EXPECT_NEAR(m.joints[0].iae, 20.0, 1e-4);
  EXPECT_NEAR(m.joints[0].ise, 5.0 * M_PI, 1e-4);
  EXPECT_NEAR(m.joints[0].rmsTorque, std::sqrt(2.0), 1e-5);
  EXPECT_NEAR(m.joints[0].peakTorque, 2.0, 1e-9);
  EXPECT_NEAR(m.joints[0].maxErrorAfterSettling, 1.0, 1e-6);
}

TEST(Metrics, ConvergenceTimeAndChattering) {
  const auto recording = syntheticRecording(
      1001, 0.01, [](double t) { return std::exp(-t); },
      [](double t) { return std::fmod(std::round(t * 100.0), 2.0) == 0.0 ? 1.0 : -1.0; });
  MetricsOptions options;
  options.errorTolerance = 1e-2;
  const RunMetrics m = computeMetrics(recording, options);
  EXPECT_NEAR(m.joints[0].convergenceTime, std::log(100.0), 0.011);  // e^{-t} < 0.01 after ln 100
  EXPECT_NEAR(m.joints[0].chattering, 2.0, 1e-12);                   // ±1 alternating: every Δτ is 2
}

TEST(Metrics, RmsTorqueAfterSettlingLeavesTheTransientOut) {
  // τ = 10 e^{-5t} + cos t on t ∈ [0, 10]: from t_s = 4 the transient is below 0.02, so the RMS over [4, 10] is
  // that of cos t there plus a small cross term; computed in closed form below. The whole run's RMS is far larger.
  const auto recording = syntheticRecording(
      100001, 1e-4, [](double) { return 0.0; }, [](double t) { return 10.0 * std::exp(-5.0 * t) + std::cos(t); });
  MetricsOptions options;
  options.settlingTime = 4.0;
  const JointMetrics m = computeMetrics(recording, options).joints[0];
  const auto meanSquareIntegral = [](double t) {  // ∫ (10 e^{-5t} + cos t)² dt
    return -10.0 * std::exp(-10.0 * t) + t / 2.0 + std::sin(2.0 * t) / 4.0 +
           20.0 * std::exp(-5.0 * t) * (std::sin(t) - 5.0 * std::cos(t)) / 26.0;
  };
  const double expected = std::sqrt((meanSquareIntegral(10.0) - meanSquareIntegral(4.0)) / 6.0);
  EXPECT_NEAR(m.rmsTorqueAfterSettling, expected, 1e-7);
  EXPECT_GT(m.rmsTorque, 1.2 * m.rmsTorqueAfterSettling);
  // A window past the end: the last sample's |τ|.
  options.settlingTime = 20.0;
  EXPECT_DOUBLE_EQ(computeMetrics(recording, options).joints[0].rmsTorqueAfterSettling, std::abs(std::cos(10.0) + 10.0 * std::exp(-50.0)));
}

TEST(Metrics, NeverConvergedIsNaN) {
  const auto recording = syntheticRecording(101, 0.01, [](double) { return 1.0; }, [](double) { return 0.0; });
  EXPECT_TRUE(std::isnan(computeMetrics(recording).joints[0].convergenceTime));
}

TEST(Metrics, EmptyRecordingIsAnError) {
  Recording empty;
  empty.configure(2, {});
  EXPECT_THROW(computeMetrics(empty), InputError);
}

}  // namespace
}  // namespace armlab
