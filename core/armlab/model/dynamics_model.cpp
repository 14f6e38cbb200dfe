#include "armlab/model/dynamics_model.hpp"

namespace armlab {

void DynamicsModel::computeTerms(ConstVectorRef q, ConstVectorRef qd, DynamicsData& data) const {
  massMatrix(q, data.mass);
  coriolisMatrix(q, qd, data.coriolis);
  gravity(q, data.gravity);
  friction(qd, data.friction);
  data.bias.noalias() = data.coriolis * qd;
  data.bias += data.gravity + data.friction;
}

void DynamicsModel::inverseDynamics(ConstVectorRef q, ConstVectorRef qd, ConstVectorRef qdd, DynamicsData& data,
                                    VectorRef torque) const {
  computeTerms(q, qd, data);
  torque.noalias() = data.mass * qdd;
  torque += data.bias;
}

void DynamicsModel::forwardDynamics(ConstVectorRef q, ConstVectorRef qd, ConstVectorRef torque,
                                    DynamicsData& data) const {
  computeTerms(q, qd, data);
  // M is SPD (property 2.1), so a Cholesky factorisation is the stable and cheap solve.
  data.acceleration = data.mass.llt().solve(torque - data.bias);
}

double DynamicsModel::kineticEnergy(ConstVectorRef q, ConstVectorRef qd) const {
  Matrix mass(dof(), dof());
  massMatrix(q, mass);
  return 0.5 * qd.dot(mass * qd);
}

}  // namespace armlab
