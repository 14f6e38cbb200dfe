#include "armlab/model/dynamics_model.hpp"

#include "armlab/util/small_matrix.hpp"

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
  // bias + M q̈ in the order the computed-torque laws used before they called this (so their results stay bit for
  // bit on models without a recursive override, the 2-link arm), by the small-matrix loop.
  torque = data.bias;
  multiplyAddInto(data.mass, qdd, torque);
}

void DynamicsModel::referenceTorque(ConstVectorRef q, ConstVectorRef qd, ConstVectorRef qdr, ConstVectorRef qddr,
                                    DynamicsData& data, VectorRef torque) const {
  computeTerms(q, qd, data);
  // G + F, then M q̈_r, then N q̇_r: the order of the sliding-mode law (2.53) before it called this.
  torque = data.gravity + data.friction;
  multiplyAddInto(data.mass, qddr, torque);
  multiplyAddInto(data.coriolis, qdr, torque);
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
