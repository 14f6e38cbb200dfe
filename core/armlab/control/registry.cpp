#include "armlab/control/registry.hpp"

#include "armlab/control/classical_controllers.hpp"
#include "armlab/control/neural_controllers.hpp"
#include "armlab/util/error.hpp"

namespace armlab {

const std::vector<ControllerInfo>& controllerKinds() {
  static const std::vector<ControllerInfo> kinds = [] {
    std::vector<ControllerInfo> list = {
        {"pid", "PID", "(2.34), E3", [](int n) { return std::make_unique<PidController>(n); }},
        {"ctc", "CTC", "(2.35)-(2.45), C3", [](int n) { return std::make_unique<ComputedTorqueController>(n); }},
        {"smc_sign", "SMC (sign)", "(2.46)-(2.56), C3",
         [](int n) { return std::make_unique<SlidingModeController>(n, false); }},
        {"smc_sat", "SMC (sat)", "(2.46)-(2.56) with sat(s/phi), C3",
         [](int n) { return std::make_unique<SlidingModeController>(n, true); }},
        {"psmc", "P-SMC", "(4.1)-(4.4), (4.58), C7",
         [](int n) { return std::make_unique<ProportionalSlidingModeController>(n); }},
        {"hybrid", "Hybrid CTC-SMC", "(4.74)-(4.79), Table 4.1, C8",
         [](int n) { return std::make_unique<HybridCtcSmcController>(n); }},
        {"adaptive_pdsmc", "Adaptive PD-SMC", "ch. 5, (5.6)-(5.23), E16",
         [](int n) { return std::make_unique<AdaptivePdSmcController>(n); }},
    };
    appendNeuralControllers(list);
    return list;
  }();
  return kinds;
}

std::unique_ptr<Controller> makeController(const std::string& kind, int dof) {
  require(dof > 0, "controller: the robot must have at least one joint");
  std::string known;
  for (const auto& info : controllerKinds()) {
    if (info.kind == kind) return info.create(dof);
    known += (known.empty() ? "" : ", ") + info.kind;
  }
  throw InputError("unknown controller " + quoteInput(kind) + " (known: " + known + ")");
}

const std::vector<RobotInfo>& robotKinds() {
  static const std::vector<RobotInfo> kinds = {
      {"two_link", "2-link planar arm (friction, gravity)", "(2.30), Tables 2.1-2.2"},
      {"planar_2link_chain", "2-link arm as a general serial chain", "(2.30) rebuilt by RNEA/CRBA"},
      {"scara", "4-DOF SCARA (dynamics)", "Table 3.2 geometry; docs/serial_chains.md inertias"},
      {"puma560", "PUMA 560 (6-DOF)", "Corke & Armstrong-Helouvry 1994"},
      // Shipped URDFs (resources/robots/, model/robot_library.hpp); each file's comment cites its numbers.
      {"puma560_urdf", "PUMA 560 from URDF (6-DOF)", "resources/robots/puma560.urdf"},
      {"scara_urdf", "SCARA from URDF (4-DOF)", "resources/robots/scara.urdf"},
      {"ur5e", "UR5e-like (6-DOF, URDF)", "Universal Robots' published DH and dynamics"},
      {"panda_like", "Panda-like (7-DOF, URDF)", "Gaz et al. 2019 identified parameters"},
  };
  return kinds;
}

}  // namespace armlab
