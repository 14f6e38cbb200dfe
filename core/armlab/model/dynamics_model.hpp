#pragma once
// The rigid-manipulator dynamics of eq. (2.20):  M(q) q̈ + N(q, q̇) q̇ + G(q) + F(q̇) + τ_d = τ.
//
// A DynamicsModel is a *description* (style.md §2): evaluating it never changes it. The number of joints n
// comes from the model, so the 2-link arm, the SCARA and general chains share one interface.
#include <memory>
#include <string>

#include <vector>

#include "armlab/model/uncertainty.hpp"
#include "armlab/util/types.hpp"

namespace armlab {

/// Scratch space for the model-level algorithms, sized once for a model so the integrator never allocates.
struct DynamicsData {
  explicit DynamicsData(int dof = 0) { resize(dof); }
  void resize(int dof) {
    mass.setZero(dof, dof);
    coriolis.setZero(dof, dof);
    gravity.setZero(dof);
    friction.setZero(dof);
    bias.setZero(dof);
    acceleration.setZero(dof);
  }
  Matrix mass;         ///< M(q), n×n
  Matrix coriolis;     ///< N(q, q̇), n×n (Christoffel form, thesis E1)
  Vector gravity;      ///< G(q), n
  Vector friction;     ///< F(q̇), n
  Vector bias;         ///< N q̇ + G + F, n
  Vector acceleration; ///< q̈ from forwardDynamics, n
};

class DynamicsModel {
 public:
  virtual ~DynamicsModel() = default;

  virtual int dof() const = 0;
  virtual std::string name() const = 0;
  virtual std::unique_ptr<DynamicsModel> clone() const = 0;

  /// M(q) into `mass` (n×n, symmetric positive definite).
  virtual void massMatrix(ConstVectorRef q, MatrixRef mass) const = 0;
  /// N(q, q̇) into `coriolis` (n×n) such that Ṁ − 2N is skew-symmetric (property 2.2, thesis E1).
  virtual void coriolisMatrix(ConstVectorRef q, ConstVectorRef qd, MatrixRef coriolis) const = 0;
  /// G(q) into `gravity` (n). Zero when the model's gravity is off (horizontal plane, C13).
  virtual void gravity(ConstVectorRef q, VectorRef gravity) const = 0;
  /// F(q̇) into `friction` (n): viscous v·q̇ plus Coulomb p·sgn(q̇) (thesis C2).
  virtual void friction(ConstVectorRef qd, VectorRef friction) const = 0;

  /// Fills every field of `data` but `acceleration` for state (q, q̇). Overridable for speed.
  virtual void computeTerms(ConstVectorRef q, ConstVectorRef qd, DynamicsData& data) const;

  /// τ = M q̈ + N q̇ + G + F (the left side of (2.20) without τ_d), into `torque`. The computed-torque laws call it
  /// with q̈ = the servo acceleration (2.35), (4.75). The default goes through computeTerms and may fill `data`;
  /// an override (the chain's RNEA) may leave `data` untouched.
  virtual void inverseDynamics(ConstVectorRef q, ConstVectorRef qd, ConstVectorRef qdd, DynamicsData& data,
                               VectorRef torque) const;
  /// τ = M(q) q̈_r + N(q, q̇) q̇_r + G(q) + F(q̇), N the Christoffel matrix (thesis E1): the equivalent control of the
  /// sliding-mode law (2.53) for a reference motion (q̇_r, q̈_r). Equals inverseDynamics when q̇_r = q̇. The default
  /// goes through computeTerms; an override (the chain's recursion) need not build N.
  virtual void referenceTorque(ConstVectorRef q, ConstVectorRef qd, ConstVectorRef qdr, ConstVectorRef qddr,
                               DynamicsData& data, VectorRef torque) const;

  /// q̈ = M⁻¹ (τ − N q̇ − G − F) into `data.acceleration`. `torque` already includes −τ_d where relevant. Only
  /// `acceleration` is guaranteed: an override may skip the other fields (the 2-link arm does, for speed).
  virtual void forwardDynamics(ConstVectorRef q, ConstVectorRef qd, ConstVectorRef torque, DynamicsData& data) const;

  /// Kinetic energy ½ q̇ᵀ M q̇ (J).
  double kineticEnergy(ConstVectorRef q, ConstVectorRef qd) const;
  /// Potential energy with G = ∂U/∂q and U = 0 at the model's reference (J).
  virtual double potentialEnergy(ConstVectorRef q) const = 0;

  /// A copy of this model with `uncertainty` applied (the plant of a perturbed run). Throws InputError when the
  /// model cannot express it (per-link mass without physical parameters).
  virtual std::unique_ptr<DynamicsModel> perturbed(const ModelUncertainty& uncertainty) const = 0;

  /// Link lengths for drawing (m); empty when the model has no planar geometry.
  virtual std::vector<double> linkLengths() const { return {}; }
};

}  // namespace armlab
