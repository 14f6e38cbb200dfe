#include "armlab/control/neural_controllers.hpp"

namespace armlab {

void appendNeuralControllers(std::vector<ControllerInfo>& kinds) { (void)kinds; }

}  // namespace armlab
