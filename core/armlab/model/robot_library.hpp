#pragma once
// Named dynamic robots built as serial chains (serial_chain_dynamics.hpp) from the DH tables of
// kinematics/models.hpp. Parameters and their sources: docs/serial_chains.md.
#include <memory>
#include <string>
#include <vector>

#include "armlab/model/serial_chain_dynamics.hpp"
#include "armlab/model/two_link_arm.hpp"
#include "armlab/model/urdf_import.hpp"

namespace armlab {

/// The thesis 2-link arm (2.30) rebuilt as a DH chain from physical link parameters (Table 2.1): link i a body of
/// mass m_i with its centre of mass lc_i from joint i and inertia I_i about the vertical, the plane x–y, gravity
/// along −y, angles from the x axis. With thesisEquivalent() it reproduces TwoLinkArm's M, N, G and F.
SerialChainDynamics makePlanarTwoLinkChain(
    const TwoLinkPhysicalParameters& parameters = TwoLinkPhysicalParameters::thesisEquivalent(), bool gravity = true);

/// The 4-DOF SCARA of Table 3.2 (θ1, θ2, d3, θ4; makeScara()) with uniform-body inertial parameters: links 1 and 2
/// solid bars 10 kg and 6 kg, a 2 kg quill and a 1 kg tool turning with θ4, friction v = p = 1 per joint (as
/// Table 2.2), g = 9.8 m/s² along −z. See docs/serial_chains.md for the derivation.
SerialChainDynamics makeScaraDynamics(bool gravity = true);

/// The PUMA 560 (makePuma560(): Corke's standard DH table) with the link masses, centres of mass and inertias of
/// Corke & Armstrong-Hélouvry (ICRA 1994) as in the Robotics Toolbox's mdl_puma560, g = 9.81 m/s² along −z. With
/// `includeDrives` (the default, as the toolbox's rne) the motors are referred to the links: armature J_m G²,
/// viscous friction B G², Coulomb friction |G| (|Tc+| + |Tc−|)/2 (our Coulomb model is symmetric). Without it:
/// rigid links only, no friction.
SerialChainDynamics makePuma560Dynamics(bool gravity = true, bool includeDrives = true);

/// One file of resources/robots/ embedded at build time (core/embed_presets.cmake).
struct EmbeddedRobotFile {
  const char* name;  ///< file name without .urdf
  const char* urdf;
};
const std::vector<EmbeddedRobotFile>& embeddedRobotFiles();
/// The robot kinds shipped as URDF (resources/robots/): the file name, with "_urdf" appended where it would
/// clash with a DH-coded robot ("puma560_urdf", "scara_urdf", "ur5e", "panda_like"). Sources: each file's comment.
std::vector<std::string> shippedUrdfRobotNames();
/// The URDF text of a shipped robot kind; throws InputError listing the names if unknown.
std::string shippedUrdfRobot(const std::string& kind);
/// A shipped robot imported (gravity −9.81 m/s² along the root's z, tip: the file's single chain).
UrdfRobot importShippedUrdfRobot(const std::string& kind, bool gravity = true);

/// Names for menus and scenarios: "planar_2link_chain", "scara", "puma560", then shippedUrdfRobotNames().
std::vector<std::string> dynamicRobotNames();
/// The robot of that name, with gravity on or off (C13). Throws InputError listing the names if unknown.
std::unique_ptr<DynamicsModel> makeDynamicRobot(const std::string& name, bool gravity = true);

}  // namespace armlab
