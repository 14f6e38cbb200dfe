#pragma once
// The thesis's 2-link planar arm, eq. (2.30), Tables 2.1–2.2.
//
//   M = [[α + 2ε cos q2, β + ε cos q2], [β + ε cos q2, β]]
//   N = [[−b q̇2, −b (q̇1 + q̇2)], [b q̇1, 0]],  b = ε sin q2         (thesis E1: Christoffel form)
//   G = [e1 g cos(q1+q2) + e2 g cos q1,  e1 g cos(q1+q2)]            (thesis E2: e1 = m2 lc2, e2 = m1 lc1 + m2 l1)
//   F = [v1 q̇1 + p1 sgn q̇1,  v2 q̇2 + p2 sgn q̇2]                   (thesis C2)
//
// Angles are measured from the horizontal x axis (G has cos q1), gravity acts along −y, so the potential energy is
// U = g (e2 sin q1 + e1 sin(q1 + q2)).
#include <optional>

#include "armlab/model/dynamics_model.hpp"
#include "armlab/model/uncertainty.hpp"

namespace armlab {

/// Lumped parameters of (2.30) (Table 2.2) plus the link lengths, which only geometry and payload use.
struct TwoLinkLumpedParameters {
  double alpha = 22.2;   ///< α (kg·m²)
  double beta = 9.98;    ///< β (kg·m²)
  double epsilon = 7.75; ///< ε (kg·m²)
  double e1 = 8.75;      ///< m2 lc2 (kg·m)
  double e2 = 15.0;      ///< m1 lc1 + m2 l1 (kg·m)
  double g = 9.8;        ///< gravitational acceleration (m/s²); Table 2.2
  double viscous[2] = {1.0, 1.0};  ///< v1, v2 (N·m·s/rad)
  double coulomb[2] = {1.0, 1.0};  ///< p1, p2 (N·m)
  /// l1 is forced by the lumped values: ε / e1 = m2 l1 lc2 / (m2 lc2) = 0.8857 m.
  double length1 = 7.75 / 8.75;
  /// l2 is not fixed by Table 2.2; 3β / (2 e1) = 1.711 m makes link 2 a uniform rod (I2 = m2 l2²/12, lc2 = l2/2).
  double length2 = 3.0 * 9.98 / (2.0 * 8.75);
};

/// Physical link parameters of Table 2.1. The defaults reproduce Table 2.2 exactly (see docs/models.md):
/// link 2 a uniform rod, link 1 with its centre of mass at mid-length and the inertia that α then requires.
struct TwoLinkPhysicalParameters {
  double mass[2] = {0.0, 0.0};             ///< m1, m2 (kg)
  double length[2] = {0.0, 0.0};           ///< l1, l2 (m)
  double centreOfMass[2] = {0.0, 0.0};     ///< lc1, lc2 (m)
  double inertia[2] = {0.0, 0.0};          ///< I1, I2 about the centre of mass (kg·m²)
  double viscous[2] = {1.0, 1.0};          ///< v1, v2
  double coulomb[2] = {1.0, 1.0};          ///< p1, p2
  double g = 9.8;
  static TwoLinkPhysicalParameters thesisEquivalent();
  TwoLinkLumpedParameters toLumped() const;
};

class TwoLinkArm final : public DynamicsModel {
 public:
  explicit TwoLinkArm(const TwoLinkLumpedParameters& parameters = {}, bool gravityOn = true);
  explicit TwoLinkArm(const TwoLinkPhysicalParameters& parameters, bool gravityOn = true);

  int dof() const override { return 2; }
  std::string name() const override { return "two_link"; }
  std::unique_ptr<DynamicsModel> clone() const override { return std::make_unique<TwoLinkArm>(*this); }

  void massMatrix(ConstVectorRef q, MatrixRef mass) const override;
  void coriolisMatrix(ConstVectorRef q, ConstVectorRef qd, MatrixRef coriolis) const override;
  void gravity(ConstVectorRef q, VectorRef gravity) const override;
  void friction(ConstVectorRef qd, VectorRef friction) const override;
  void computeTerms(ConstVectorRef q, ConstVectorRef qd, DynamicsData& data) const override;
  /// τ = M q̈ + N q̇ + G + F from the closed-form terms in registers; `data` is left untouched.
  void inverseDynamics(ConstVectorRef q, ConstVectorRef qd, ConstVectorRef qdd, DynamicsData& data,
                       VectorRef torque) const override;
  /// The same τ with q̈ = (qdd0, qdd1) passed and τ returned in registers, bit for bit the same operations. For the
  /// computed-torque laws (CTC, hybrid), whose servo acceleration is computed just before the call: passed through a
  /// vector it was stored and loaded back on the run's chain of dependent operations at every RK4 stage, and the
  /// torque's Eigen::Ref, copied into the call, was read with one 16-byte load of the two 8-byte stores that had just
  /// made it, which the processor cannot forward (issue 16).
  struct JointPair {
    double first, second;
  };
  JointPair inverseDynamics(ConstVectorRef q, ConstVectorRef qd, double qdd0, double qdd1) const;
  /// referenceTorque likewise, q̇_r and q̈_r passed and τ returned in registers (the sliding-mode laws).
  JointPair referenceTorque(ConstVectorRef q, ConstVectorRef qd, JointPair qdr, JointPair qddr) const;
  /// τ = M q̈_r + N q̇_r + G + F likewise; `data` is left untouched.
  void referenceTorque(ConstVectorRef q, ConstVectorRef qd, ConstVectorRef qdr, ConstVectorRef qddr,
                       DynamicsData& data, VectorRef torque) const override;
  void forwardDynamics(ConstVectorRef q, ConstVectorRef qd, ConstVectorRef torque, DynamicsData& data) const override;
  double potentialEnergy(ConstVectorRef q) const override;
  std::unique_ptr<DynamicsModel> perturbed(const ModelUncertainty& uncertainty) const override;
  std::vector<double> linkLengths() const override { return {lumped_.length1, lumped_.length2}; }

  const TwoLinkLumpedParameters& lumped() const { return lumped_; }
  const std::optional<TwoLinkPhysicalParameters>& physical() const { return physical_; }
  bool gravityOn() const { return gravityOn_; }

 private:
  TwoLinkLumpedParameters lumped_;
  std::optional<TwoLinkPhysicalParameters> physical_;
  bool gravityOn_ = true;
  double gravityScale_ = 9.8;  ///< g if gravity is on, 0 otherwise
};

/// sgn with sgn(0) = 0, as MATLAB's sign().
inline double signum(double x) { return static_cast<double>((x > 0.0) - (x < 0.0)); }

}  // namespace armlab
