#include "armlab/metrics/metrics.hpp"

#include <cmath>
#include <limits>

#include "armlab/util/error.hpp"

namespace armlab {

RunMetrics computeMetrics(const Recording& recording, const MetricsOptions& options) {
  require(recording.rowCount() > 0, "metrics: the recording is empty");
  require(std::isfinite(options.settlingTime) && options.settlingTime >= 0.0, "metrics: settling_time must be >= 0");
  require(std::isfinite(options.errorTolerance) && options.errorTolerance > 0.0,
          "metrics: error_tolerance must be > 0");
  const auto& t = recording.column(Recording::kTime).values;
  const std::size_t rows = t.size();
  RunMetrics result;
  result.duration = t.back() - t.front();
  for (int j = 0; j < recording.dof(); ++j) {
    const auto& e = recording.column(recording.errorColumn(j)).values;
    const auto& tau = recording.column(recording.torqueColumn(j)).values;
    JointMetrics m;
    double torqueSquaresTime = 0.0, changeSquares = 0.0, settledSquaresTime = 0.0, settledTime = 0.0;
    for (std::size_t r = 0; r < rows; ++r) {
      m.peakTorque = std::max(m.peakTorque, std::abs(tau[r]));
      if (t[r] >= options.settlingTime) m.maxErrorAfterSettling = std::max(m.maxErrorAfterSettling, std::abs(e[r]));
      if (r == 0) continue;
      const double dt = t[r] - t[r - 1];
      // Trapezoidal integrals over the recorded samples: (4.102) IAE and ISE.
      m.iae += 0.5 * dt * (std::abs(e[r]) + std::abs(e[r - 1]));
      m.ise += 0.5 * dt * (e[r] * e[r] + e[r - 1] * e[r - 1]);
      const double squaresTime = 0.5 * dt * (tau[r] * tau[r] + tau[r - 1] * tau[r - 1]);
      torqueSquaresTime += squaresTime;
      if (t[r - 1] >= options.settlingTime) settledSquaresTime += squaresTime, settledTime += dt;
      const double change = tau[r] - tau[r - 1];
      changeSquares += change * change;
    }
    m.rmsTorque = result.duration > 0.0 ? std::sqrt(torqueSquaresTime / result.duration) : std::abs(tau[0]);
    m.rmsTorqueAfterSettling = settledTime > 0.0 ? std::sqrt(settledSquaresTime / settledTime) : std::abs(tau.back());
    m.chattering = rows > 1 ? std::sqrt(changeSquares / static_cast<double>(rows - 1)) : 0.0;
    // Convergence: the first time after which |e| stays below the tolerance until the end.
    m.convergenceTime = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t r = rows; r-- > 0;) {
      if (std::abs(e[r]) >= options.errorTolerance) {
        if (r + 1 < rows) m.convergenceTime = t[r + 1];
        break;
      }
      if (r == 0) m.convergenceTime = t[0];
    }
    m.finalPosition = recording.column(recording.positionColumn(j)).values.back();
    m.finalVelocity = recording.column(recording.velocityColumn(j)).values.back();
    m.finalError = e.back();
    result.joints.push_back(m);
  }
  return result;
}

const std::vector<MetricDescriptor>& metricDescriptors() {
  static const std::vector<MetricDescriptor> descriptors = {
      {"iae", "IAE", "rad·s", &JointMetrics::iae},
      {"ise", "ISE", "rad²·s", &JointMetrics::ise},
      {"max_error_after_settling", "max |e| (t ≥ t_s)", "rad", &JointMetrics::maxErrorAfterSettling},
      {"rms_torque", "RMS τ", "N·m", &JointMetrics::rmsTorque},
      {"rms_torque_after_settling", "RMS τ (t ≥ t_s)", "N·m", &JointMetrics::rmsTorqueAfterSettling},
      {"peak_torque", "peak |τ|", "N·m", &JointMetrics::peakTorque},
      {"chattering", "chattering (RMS Δτ)", "N·m", &JointMetrics::chattering},
      {"convergence_time", "converged after", "s", &JointMetrics::convergenceTime},
      {"final_position", "final q", "rad", &JointMetrics::finalPosition},
      {"final_velocity", "final q̇", "rad/s", &JointMetrics::finalVelocity},
      {"final_error", "final e", "rad", &JointMetrics::finalError},
  };
  return descriptors;
}

}  // namespace armlab
