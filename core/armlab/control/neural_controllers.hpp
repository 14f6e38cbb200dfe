#pragma once
// The neural-network baselines of Table 4.1: RBF-compensated CTC (C10) and the HJI neural controller (C9).
#include <vector>

#include "armlab/control/registry.hpp"

namespace armlab {

/// Appends the neural controllers to the registry list (called once by controllerKinds()).
void appendNeuralControllers(std::vector<ControllerInfo>& kinds);

}  // namespace armlab
