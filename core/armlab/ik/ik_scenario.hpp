#pragma once
// An IK scenario file for `armlab-cli ik --scenario FILE` (issue 15): one closed-loop IK run — model, reference,
// method and every parameter of the methods' options that a user sets — as JSON with strict keys. An unknown key
// or a value outside its range is an InputError naming the key path ("IK scenario: damping.lambda_max = -1 is
// outside (0, 10]").
//
//   {"model": "scara", "method": "dls_fuzzy",
//    "trajectory": {"kind": "scara_3_56" | "scara_3_49" | "point" | "line", "point": [..], "from": [..],
//                   "to": [..], "period": 4},
//    "q0": [..], "start": 0, "duration": 10, "step": 1e-4, "record_interval": 1e-3, "integrator": "rk4",
//    "convergence_tolerance": 1e-3, "gain": 10,
//    "damping": {"lambda": 0.1, "lambda_min": 0, "lambda_max": 0.1, "manipulability_threshold": 0.1,
//                "error_scale": 0.05},
//    "fuzzy": {"ke": 0.3, "kd": 0.2, "kf": 30, "footprint": 0.1, "mapping": "dls" | "transpose",
//              "membership": {"error_peak": 0.5, "rate_peak": 0.5, "output_peak": 0.5}},
//    "smc": {"kp": 500, "kd": 10, "switching_gain": 500, "boundary_layer": 0.01, "beta": 50},
//    "novakovic": {"alpha": 50, "delta": 10, "denominator": "burton_zinober" | "spong", "epsilon": 0.01},
//    "initial_velocity": [..],
//    "noise": {"target": 0, "joints": 0, "seed": 1}}
// with, for the SCARA kinds, "trajectory": {"constants": {"link1_offset", "absolute_offset", "amplitude",
// "frequency", "cosine_amplitude", "z_start", "z_rate"}} over the kind's own (cartesian_trajectory.hpp).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "armlab/ik/closed_loop_ik.hpp"

namespace armlab {

struct IkScenario {
  std::string model;
  std::string trajectory = "point";  ///< scara_3_49, scara_3_56, point, line
  std::vector<double> point, from, to;
  double period = 4.0;  ///< s, for "line"
  /// scara_3_49 / scara_3_56: the kind's constants with the file's overrides; empty: the kind's own.
  std::optional<ScaraTrajectoryConstants> constants;
  std::vector<double> q0;  ///< empty: the reference's own joints at `start` (the SCARA trajectories)
  ClosedLoopOptions options;
  bool manipulabilityThresholdGiven = false;  ///< false: defaultManipulabilityThreshold of the model
};

/// Parses the JSON text (throws InputError naming the key on anything unknown, missing or out of range).
IkScenario parseIkScenario(const std::string& text);

/// The task axes a model's closed loop controls: planar x, y; SCARA x, y, z, yaw; others x, y, z.
std::vector<TaskAxis> defaultTaskAxes(const KinematicChain& chain);

/// Everything a run needs, resolved from a scenario: the reference, q0 and the options (w0 filled in when the
/// scenario left it to the model). Throws InputError if the trajectory does not fit the model.
struct IkRunSetup {
  std::unique_ptr<CartesianTrajectory> reference;
  Vector q0;
  ClosedLoopOptions options;
};
IkRunSetup resolveIkScenario(const IkScenario& scenario, const KinematicChain& chain);

}  // namespace armlab
