#pragma once
// The kinematic models of the thesis plus a 6-DOF arm, and a factory so the GUI and the CLI share one list.
#include <string>
#include <vector>

#include "armlab/kinematics/kinematic_chain.hpp"

namespace armlab {

/// Planar 2-link arm of (3.10)–(3.11): x = L1 cos q1 + L2 cos(q1 + q2), y = L1 sin q1 + L2 sin(q1 + q2).
/// Limits of §3.2.1: −π ≤ q1 ≤ π, −3π/2 ≤ q2 ≤ 3π/2. Natural task (x, y).
/// Other lengths draw e.g. the dynamic arm of chapter 2 (l1 = 0.8857, l2 = 1.711). Throws InputError unless
/// both lengths are positive and finite.
KinematicChain makePlanarTwoLink(double length1 = 1.0, double length2 = 1.0, const std::string& name = "planar_2link");

/// SCARA DH lengths of Table 3.2 (defaults: §3.3.5).
struct ScaraParameters {
  double l11 = 1.0;  ///< a1 (m)
  double l12 = 0.1;  ///< d1 (m)
  double l2 = 1.0;   ///< a2 (m)
  double l4 = 1.0;   ///< d4 (m)
  double strokeMin = 0.0;   ///< lower limit of d3 (m)
  double strokeMax = 15.0;  ///< upper limit of d3 (m); 15 m so that (3.58) z_d = 1 + 1.1 t stays reachable to 10 s
};
/// 4-DOF SCARA of Table 3.2 (θ1, θ2, d3, θ4). With α3 = π, z3 = −K; the end effector sits at
/// Z = L12 + d3 − L4 (thesis E10: ∂Z/∂d3 = +1) with yaw θ1 + θ2 − θ4 (thesis E9). Natural task (x, y, z, ωz).
KinematicChain makeScara(const ScaraParameters& parameters = {});

/// PUMA 560, standard DH table of Corke's Robotics Toolbox (mdl_puma560: a2 = 0.4318, a3 = 0.0203,
/// d3 = 0.15005, d4 = 0.4318, α = [π/2, 0, −π/2, π/2, −π/2, 0]) with its joint limits (degrees
/// ±160, [−45, 225], [−225, 45], [−110, 170], ±100, ±266). Full 6-D task.
KinematicChain makePuma560();

/// Model names for menus: "planar_2link", "dynamic_arm_2link", "scara", "puma560".
std::vector<std::string> kinematicModelNames();
/// The model of that name; throws InputError listing the names if unknown.
KinematicChain makeKinematicModel(const std::string& name);

}  // namespace armlab
