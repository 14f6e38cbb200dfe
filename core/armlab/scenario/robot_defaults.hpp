#pragma once
// What a scenario needs to run on a robot other than the one it was written for (issue 11, item 2): picking the
// SCARA or the PUMA in the workbench must give a trajectory and gains that run on it, and every joint's figures
// must carry the units of its joint type (rad, rad/s, N·m for a revolute joint; m, m/s, N for a prismatic one).
#include <map>
#include <string>
#include <vector>

#include "armlab/kinematics/kinematic_chain.hpp"
#include "armlab/model/dynamics_model.hpp"
#include "armlab/scenario/scenario.hpp"

namespace armlab {

/// The joint types of `model`: those of its DH chain for a serial chain, revolute for the 2-link arm (2.30).
std::vector<JointType> jointTypes(const DynamicsModel& model);

/// The joints' names for labels: the DH table's ("θ1", "d3"; "theta" written θ), empty for the 2-link arm (2.30).
std::vector<std::string> jointNames(const DynamicsModel& model);

/// The units of one joint's position, velocity and effort (torque or force).
struct JointUnits {
  std::string position, velocity, effort;
};
JointUnits jointUnits(JointType type);
/// A revolute joint's unit (of a gain, an internal) as it reads on a joint of `type`: on a prismatic joint N·m
/// becomes N and rad becomes m ("N·m/rad" → "N/m", "N·m·s/rad" → "N·s/m", "rad/s" → "m/s"); 1/s² stays.
std::string unitForJoint(const std::string& revoluteUnit, JointType type);

/// The defaults of controller `controllerKind`'s gains on `model` at configuration `q` that differ from the
/// parameters' own (those were chosen for the 2-link arm (2.30), which gets none): group → one value per joint.
/// Those in torque units (N·m per rad, per rad/s, N·m) scaled joint by joint by r = M_jj(q) / M_ref, M_ref the
/// geometric mean of the 2-link arm's M_11, M_22 at q = 0, so the closed loop keeps the 2-link arm's ω² = kp / M (a
/// SCARA wrist of 1.65e-3 kg·m² under the 2-link arm's PID gains diverges at a 1 ms step); the HJI law's γ as r^−½
/// (its feedback gain is 1/(2γ²) + ½). Gains in 1/s², 1/s (CTC-type, which multiply by the model's M), rates and
/// widths keep their defaults.
std::map<std::string, std::vector<double>> robotGains(const std::string& controllerKind, const DynamicsModel& model,
                                                     ConstVectorRef q);

/// `base` moved to robot `kind` with defaults that run on it:
/// - the trajectory: kept if it has the robot's joint count (the thesis trajectories have two), else on a URDF robot
///   urdfJointSines, on the others joint sines
///   q_j = o_j + a_j sin t with o_j = 0 if inside the limits (else their middle) and a_j = min(0.3 rad, a quarter of
///   the range) for a revolute joint; a prismatic joint moves a_j = min(0.1 m, a tenth of its stroke) about
///   lower limit + 3 a_j;
/// - the initial condition: "trajectory" stays; "rest" starts at q_d(0) (no step at t = 0);
/// - per-joint lists (link mass %, disturbance expressions) resized to the joint count; robot parameters dropped
///   (they describe the 2-link arm only);
/// - every controller's gains back to their defaults on this robot: robotGains at q_d(0), or on a URDF robot (a
///   shipped one or kind "urdf") gains from the closed-loop bandwidth kUrdfDefaultBandwidth with ζ = 1
///   (`controllers[i].tuning`);
/// - a controller that cannot run on the robot (the adaptive PD-SMC's regressor is the 2-link arm's) is dropped,
///   its reason appended to `dropped`; if none is left, CTC.
/// Throws InputError if `kind` is unknown.
/// The URDF robots' default trajectory: q_j = o_j + 0.2 sin t, revolute o_j half a radian above the middle of the
/// limits (kept 0.25 rad inside them), prismatic at the middle of the stroke.
TrajectorySpec urdfJointSines(const DynamicsModel& model);

/// ω (rad/s) of the URDF robots' default gains: the bandwidth of their presets (s4_6_1_ur5e, s4_14_ur5e, …).
constexpr double kUrdfDefaultBandwidth = 10.0;

Scenario scenarioForRobot(const Scenario& base, const std::string& kind, std::vector<std::string>* dropped = nullptr);

}  // namespace armlab
