#pragma once
// Name → factory for controllers and robots, so the CLI, scenarios and the GUI share one list.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "armlab/control/controller.hpp"
#include "armlab/model/dynamics_model.hpp"

namespace armlab {

struct ControllerInfo {
  std::string kind;         ///< key used in scenarios
  std::string displayName;  ///< legend name
  std::string reference;    ///< thesis equations, e.g. "(2.46)–(2.56)"
  std::function<std::unique_ptr<Controller>(int dof)> create;
};

/// Every controller kind, in UI order.
const std::vector<ControllerInfo>& controllerKinds();
/// Throws InputError listing the known kinds if `kind` is unknown.
std::unique_ptr<Controller> makeController(const std::string& kind, int dof);

struct RobotInfo {
  std::string kind;
  std::string displayName;
  std::string reference;
};
const std::vector<RobotInfo>& robotKinds();

}  // namespace armlab
