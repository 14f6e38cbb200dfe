#include "armlab/control/controller.hpp"

#include "armlab/model/two_link_arm.hpp"
#include "armlab/util/error.hpp"

namespace armlab {

void Controller::reset(const DynamicsModel& nominalModel) {
  require(nominalModel.dof() == dof_, displayName() + ": the model has " + std::to_string(nominalModel.dof()) +
                                          " joints but the controller was made for " + std::to_string(dof_));
  nominal_ = &nominalModel;
  nominalTwoLink_ = dynamic_cast<const TwoLinkArm*>(&nominalModel);
  nominalData_.resize(dof_);
}

}  // namespace armlab
