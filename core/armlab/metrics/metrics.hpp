#pragma once
// Performance indices computed from a Recording (never from the live run).
#include <string>
#include <vector>

#include "armlab/sim/recording.hpp"

namespace armlab {

struct MetricsOptions {
  double settlingTime = 1.0;     ///< max |e| is taken over t ≥ settlingTime (s)
  double errorTolerance = 1e-3;  ///< "converged" when |e| stays below this (rad) for the rest of the run
};

struct JointMetrics {
  double iae = 0;              ///< ∫|e| dt, eq. (4.102) (rad·s), trapezoidal
  double ise = 0;              ///< ∫e² dt (rad²·s)
  double maxErrorAfterSettling = 0;  ///< max |e| for t ≥ settlingTime (rad)
  double rmsTorque = 0;        ///< N·m
  /// RMS τ over t ≥ settlingTime (N·m): the effort once the start's transient is over, e.g. §4.14's "efforts almost
  /// equal except a short duration of time at the beginning". |τ| of the last sample if no interval lies there.
  double rmsTorqueAfterSettling = 0;
  double peakTorque = 0;       ///< max |τ| (N·m)
  double chattering = 0;       ///< RMS of τ(t_k+1) − τ(t_k) (N·m)
  double convergenceTime = 0;  ///< first time after which |e| < tolerance to the end (s); NaN if never
  double finalPosition = 0;    ///< q(t_f)
  double finalVelocity = 0;    ///< q̇(t_f)
  double finalError = 0;       ///< e(t_f)
};

struct RunMetrics {
  std::vector<JointMetrics> joints;
  double duration = 0;
};

/// Throws InputError if the recording is empty.
RunMetrics computeMetrics(const Recording& recording, const MetricsOptions& options = {});

/// The metric names in table order with units, and a getter, for tables and JSON.
struct MetricDescriptor {
  const char* key;
  const char* label;
  const char* unit;
  double JointMetrics::*member;
};
const std::vector<MetricDescriptor>& metricDescriptors();

}  // namespace armlab
