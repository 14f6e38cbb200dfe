#pragma once
// Rigid-body dynamics (2.20) of an n-joint serial chain given by a DH table, so that the joint-space controllers
// (all n-generic) run on the SCARA of Table 3.2, the PUMA 560 or any user chain, not only on the 2-link arm (2.30).
//
//   M(q) q̈ + N(q, q̇) q̇ + G(q) + F(q̇) = τ,   F = v q̇ + p sgn(q̇)  (thesis C2), M including a reflected rotor inertia
//
// Algorithms (Featherstone, "Rigid Body Dynamics Algorithms", 2008). The terms M, N, G and the regressor use spatial
// vectors [ω; v_O] in the base frame, v_O the velocity of the body point at the base origin; the recursions that the
// integrator loop calls (RNEA, reference torque, ABA) and the derivatives of the inverse dynamics work in joint
// frames, where each body's inertia is constant and each transform is one rotation and one translation:
// - M: composite rigid bodies, M_jk = S_jᵀ Yc_max(j,k) S_k with Yc_i the inertia of bodies i..n (CRBA);
// - N: thesis E1 requires Ṁ − 2N skew. We build N from the Christoffel symbols without differentiating M, as in
//   Echeandia & Wensing, "Numerical methods to compute the Coriolis matrix and Christoffel symbols for rigid-body
//   systems", J. Comput. Nonlinear Dyn. 16(9), 2021 (Pinocchio's computeCoriolisMatrix):
//   N = Σ_i J_iᵀ (Y_i J̇_i + B_i J_i),  B_i = ½ (v_i×* Y_i − Y_i v_i× + (Y_i v_i)⊼), where f⊼ v = v×* f.
//   Then N q̇ is the true Coriolis/centripetal torque, N + Nᵀ = Ṁ, and N(q, x) y = N(q, y) x: the Christoffel form;
// - G = −Σ_i J_iᵀ Y_i [0; g] from the same composite inertias, U = −Σ m_i gᵀ c_i (so G = ∂U/∂q);
// - inverse dynamics by the recursive Newton–Euler algorithm (RNEA), independent of the composite path; the
//   computed-torque laws call it at q̈ = the servo acceleration; forward dynamics is the articulated-body algorithm;
//   the sliding-mode law's M q̈_r + N q̇_r + G + F has its own recursion: only laws that need the matrix N itself
//   (the HJI and RBF laws, the Lyapunov checks) build it.
//
// A SerialChainDynamics is a description (style.md §2): evaluating it never changes it. The scratch space of the
// DynamicsModel overrides is one SerialChainData per thread, built on the first call and rebuilt only when the joint
// count changes, so computeTerms and forwardDynamics do not allocate in the integrator loop and one model can be
// shared by several threads.
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "armlab/kinematics/kinematic_chain.hpp"
#include "armlab/model/dynamics_model.hpp"

namespace armlab {

using SpatialVector = Eigen::Matrix<double, 6, 1>;
using SpatialMatrix = Eigen::Matrix<double, 6, 6>;

/// Inertial parameters of link i (the body moved by joint i), expressed in its own DH frame i, i.e. the frame that
/// dhTransform places at the end of link i (for the planar arm: at the distal joint, so the centre of mass of a
/// link of length l at lc from its joint sits at (lc − l, 0, 0)). Same convention as Corke's Robotics Toolbox.
struct LinkInertia {
  double mass = 0.0;                                         ///< kg, ≥ 0
  Eigen::Vector3d centreOfMass = Eigen::Vector3d::Zero();    ///< in DH frame i (m)
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();         ///< about the centre of mass, frame-i axes (kg·m²)
};

/// The body made of `a` and `b` rigidly joined (both in the same frame): masses add, centres of mass average,
/// inertias move to the common centre of mass by the parallel-axis theorem.
LinkInertia combineInertias(const LinkInertia& a, const LinkInertia& b);

/// Everything but the geometry. Vectors have one entry per joint, or are empty (all zeros).
struct SerialChainInertialParameters {
  std::vector<LinkInertia> links;  ///< one per joint
  Vector viscous;                  ///< v_i (N·m·s/rad, N·s/m for a prismatic joint), thesis C2
  Vector coulomb;                  ///< p_i (N·m or N), thesis C2
  Vector armature;                 ///< reflected rotor inertia J_m G² added to M_ii (kg·m² or kg); not scaled by C1
  Eigen::Vector3d gravity = Eigen::Vector3d(0.0, 0.0, -9.81);  ///< gravitational acceleration, base frame (m/s²)
};

/// Link j's inertia in its joint frame J_j: DH frame j turned by θ_j about z_j and moved by d_j along it, so that
/// joint j turns or slides about J_j's z axis through its origin (the frame of the modified DH convention). Link j is
/// rigidly fixed in J_j (DH frame j+1 = J_j Tx(a_j) Rx(α_j)), so these are constants of the model: the joint-frame
/// recursions below never rotate an inertia into the base frame.
struct JointFrameInertia {
  double mass = 0.0;
  Eigen::Vector3d firstMoment = Eigen::Vector3d::Zero();  ///< h = m c, c the centre of mass in J_j (kg·m)
  Eigen::Matrix3d rotational = Eigen::Matrix3d::Zero();   ///< Ī about J_j's origin, J_j's axes (kg·m²)
};

/// Scratch and intermediate results of the algorithms below, for one chain of `dof` joints. Bodies and joints are
/// indexed 0..n−1 (joint j moves body j; body j is DH link j+1). Spatial quantities are in the base frame except
/// those of `jointFrames`.
struct SerialChainData {
  explicit SerialChainData(const KinematicChain& chain);
  int dof = 0;
  KinematicData frames;                         ///< DH frames 0..n (computeFrames); the Jacobian is unused
  std::vector<SpatialVector> axes;              ///< S_j: motion of body j per unit q̇_j
  std::vector<SpatialVector> axisRates;         ///< Ṡ_j = v_j × S_j
  std::vector<SpatialVector> velocities;        ///< v_j
  std::vector<SpatialVector> accelerations;     ///< c_j = Ṡ_j q̇_j (ABA)
  std::vector<SpatialVector> forces;            ///< pA_j: articulated bias forces (ABA); F_j (the derivatives)
  std::vector<SpatialVector> upperColumns;      ///< ∂τ_i/∂q_k = S_iᵀ upperColumns_k for i < k (the derivatives)
  std::vector<SpatialMatrix> inertias;          ///< Y_j about the base origin
  std::vector<SpatialMatrix> compositeInertias; ///< Yc_j = Σ_{i ≥ j} Y_i
  std::vector<SpatialMatrix> compositeCoriolis; ///< Bc_j = Σ_{i ≥ j} B_i
  std::vector<SpatialVector> compositeAxes;     ///< Yc_j S_j
  std::vector<double> factorStorage;            ///< n×n storage for the Cholesky factor of M (forward dynamics)
  /// The bits the motion fields (frames, axes; inertias; velocities, axisRates) were last computed from, so that
  /// the shared pass computeChainMotion skips what a second model on the same chain at the same (q, q̇) would
  /// compute again: a run's nominal model and its plant, called one after the other in every integrator stage,
  /// share the frames, axes and velocities, and the inertias too when their links are equal (issue 16). A reused
  /// field is the result of the same operations on the same bits, so no result changes in any bit. Code that writes
  /// a motion field itself must clear `geometry`.
  struct MotionKey {
    bool geometry = false;        ///< frames and axes hold chainKey at q
    bool inertias = false;        ///< inertias hold linkKey at that q
    bool velocity = false;        ///< velocities and axis rates hold qd at that q
    std::vector<double> chain;    ///< per joint: type, θ offset, d offset, a, α (5 n)
    std::vector<double> q, qd;    ///< n each
    std::vector<double> links;    ///< per link: mass, centre of mass (3), inertia (9) (13 n)
  } motionKey;
  /// The joint-frame pass (computeJointFrameMotion) of the RNEA, the reference-torque recursion, the ABA and the
  /// inverse-dynamics derivatives: every quantity of body j in its joint frame J_j (Featherstone RBDA ch. 5 and 7,
  /// spatial vectors [ω; v] at J_j's origin as two 3-vectors). J_{−1} is DH frame 0.
  struct JointFrames {
    /// From J_{j−1} to J_j: the rotation E_j = Rx(α_{j−1}) Rz(θ_j) (J_j's axes in J_{j−1}) as its two elementary
    /// rotations, and J_j's origin in J_{j−1}, p_j = (a_{j−1}, −sin α_{j−1} d_j, cos α_{j−1} d_j).
    struct Transform {
      double cosTheta = 1.0, sinTheta = 0.0, cosAlpha = 1.0, sinAlpha = 0.0;
      Eigen::Vector3d translation = Eigen::Vector3d::Zero();
    };
    /// A spatial vector: [ω; v] (motion) or [n; f] (force).
    struct Spatial {
      Eigen::Vector3d angular = Eigen::Vector3d::Zero(), linear = Eigen::Vector3d::Zero();
    };
    std::vector<Transform> transforms;
    std::vector<Spatial> velocities;       ///< v_j in J_j
    std::vector<Spatial> accelerations;    ///< a_j (RNEA; the base accelerating by −g)
    std::vector<Spatial> forces;           ///< f_j, after the backward pass the force joint j transmits
    std::vector<Spatial> tangentForces;    ///< scratch of the derivatives
    /// Composite rigid body of links j..n−1 in J_j (joint-frame CRBA): mass, first moment, inertia about J_j's origin.
    std::vector<double> compositeMass;
    std::vector<Eigen::Vector3d> compositeMoment;
    std::vector<Eigen::Matrix3d> compositeRotational;
    /// As MotionKey: the bits the transforms (DH table, q) and the velocities (also q̇) were computed from.
    struct Key {
      bool transforms = false;
      bool velocity = false;
      std::vector<double> chain, q, qd;
    } key;
  } jointFrames;
};

class SerialChainDynamics final : public DynamicsModel {
 public:
  /// Checks the parameters (throws InputError naming the link or joint): one link per joint, masses ≥ 0,
  /// inertias symmetric positive semi-definite, friction and armature ≥ 0, everything finite, and M(q) positive
  /// definite at the middle of the joint limits (a joint that moves no mass is rejected).
  SerialChainDynamics(std::string name, KinematicChain chain, SerialChainInertialParameters parameters,
                      bool gravityOn = true);

  int dof() const override { return chain_.dof(); }
  std::string name() const override { return name_; }
  std::unique_ptr<DynamicsModel> clone() const override { return std::make_unique<SerialChainDynamics>(*this); }

  void massMatrix(ConstVectorRef q, MatrixRef mass) const override;
  void coriolisMatrix(ConstVectorRef q, ConstVectorRef qd, MatrixRef coriolis) const override;
  void gravity(ConstVectorRef q, VectorRef gravity) const override;
  void friction(ConstVectorRef qd, VectorRef friction) const override;
  void computeTerms(ConstVectorRef q, ConstVectorRef qd, DynamicsData& data) const override;
  /// τ = M q̈ + N q̇ + G + F by the RNEA (O(n), not through M and N).
  void inverseDynamics(ConstVectorRef q, ConstVectorRef qd, ConstVectorRef qdd, DynamicsData& data,
                       VectorRef torque) const override;
  /// M q̈_r + N(q, q̇) q̇_r + G + F(q̇) by one recursion (computeReferenceTorque), without N.
  void referenceTorque(ConstVectorRef q, ConstVectorRef qd, ConstVectorRef qdr, ConstVectorRef qddr, DynamicsData& data,
                       VectorRef torque) const override;
  /// q̈ by the articulated-body algorithm (computeForwardDynamicsAba); writes only data.acceleration. Throws
  /// InputError if M(q) is not positive definite (cannot happen for parameters that passed the constructor unless a
  /// configuration makes a joint move no mass).
  void forwardDynamics(ConstVectorRef q, ConstVectorRef qd, ConstVectorRef torque, DynamicsData& data) const override;
  double potentialEnergy(ConstVectorRef q) const override;
  /// Mass +x % scales each link's mass and inertia about its centre of mass (thesis C1), per link with
  /// linkMassPercent (n entries); viscous/Coulomb percent scale v and p (C2); a payload is a point mass at the
  /// origin of the last DH frame (the end effector). The armature (rotor inertia) is not a link mass: unchanged.
  std::unique_ptr<DynamicsModel> perturbed(const ModelUncertainty& uncertainty) const override;
  /// The a_i of a planar chain (all joints revolute with α = 0 and d = 0), for drawing; {} otherwise.
  std::vector<double> linkLengths() const override;

  const KinematicChain& chain() const { return chain_; }
  const SerialChainInertialParameters& parameters() const { return parameters_; }
  bool gravityOn() const { return gravityOn_; }
  /// g when gravity is on, zero otherwise (base frame, m/s²).
  const Eigen::Vector3d& activeGravity() const { return activeGravity_; }
  /// Link j's inertia in joint frame J_j (JointFrameInertia), derived once from parameters().links.
  const std::vector<JointFrameInertia>& jointFrameInertias() const { return jointFrameInertias_; }
  /// Throws InputError unless `values` has dof() finite entries; `what` names it in the message.
  void checkJointVector(ConstVectorRef values, const char* what) const;

 private:
  std::string name_;
  KinematicChain chain_;
  SerialChainInertialParameters parameters_;
  bool gravityOn_ = true;
  Eigen::Vector3d activeGravity_ = Eigen::Vector3d::Zero();
  std::vector<JointFrameInertia> jointFrameInertias_;
};

// Algorithms on (model, data, arguments), style.md §2. None checks its arguments: the model's methods do.
// Vectors have dof() entries, matrices dof() × dof().

/// M(q) into `mass` by composite rigid bodies (CRBA); fills data.compositeInertias / compositeAxes.
void computeMassMatrix(const SerialChainDynamics& model, SerialChainData& data, ConstVectorRef q, MatrixRef mass);
/// M, N (Christoffel form), G in one pass into `mass`, `coriolis`, `gravity`.
void computeMassCoriolisGravity(const SerialChainDynamics& model, SerialChainData& data, ConstVectorRef q,
                                ConstVectorRef qd, MatrixRef mass, MatrixRef coriolis, VectorRef gravity);
/// Inertial parameters per link in the regressor, about the origin of DH frame i in frame-i axes:
/// π_i = [m, m c_x, m c_y, m c_z, I_xx, I_xy, I_xz, I_yy, I_yz, I_zz] (I about the frame origin, not the centre).
constexpr int kLinkParameterCount = 10;
/// π = [π_1; …; π_n] (10 n) of the model's links; the armature and friction are not in it.
Vector linkParameterVector(const SerialChainDynamics& model);
/// The linear-in-parameters form of the rigid links (Slotine–Li): Y(q, q̇, q̇_r, q̈_r) π = M q̈_r + N(q, q̇) q̇_r + G
/// with N the Christoffel matrix of computeMassCoriolisGravity, into `regressor` (n × 10 n). Built like the RNEA
/// (one outward pass for the reference motion, then each link's force per unit parameter projected on the joints
/// that move it) from the same N = Σ J_iᵀ (Y_i J̇_i + B_i J_i), which is linear in each link's spatial inertia Y_i.
void computeRegressor(const SerialChainDynamics& model, SerialChainData& data, ConstVectorRef q, ConstVectorRef qd,
                      ConstVectorRef qdr, ConstVectorRef qddr, MatrixRef regressor);
/// M(q) by the CRBA into `mass` and the bias N q̇ + G + F (the RNEA at q̈ = 0) into `bias`, sharing one pass of
/// frames, inertias and velocities: forward dynamics by M + bias + Cholesky without the matrix N (measured against
/// the articulated-body algorithm, which forwardDynamics uses).
void computeMassMatrixAndBias(const SerialChainDynamics& model, SerialChainData& data, ConstVectorRef q,
                              ConstVectorRef qd, MatrixRef mass, VectorRef bias);
/// q̈ = M⁻¹ (τ − N q̇ − G − F) by the articulated-body algorithm (O(n), without M or N), what forwardDynamics
/// uses. Uses factorStorage for 2n scalars. False (q̈ not written in full) when a pivot D_j is not positive, i.e.
/// M(q) is not positive definite.
bool computeForwardDynamicsAba(const SerialChainDynamics& model, SerialChainData& data, ConstVectorRef q,
                               ConstVectorRef qd, ConstVectorRef torque, VectorRef acceleration);
/// τ = M q̈_r + N(q, q̇) q̇_r + G + F(q̇), N the Christoffel matrix of computeMassCoriolisGravity, by an RNEA-like
/// recursion with the reference motion (q̇_r, q̈_r) and the actual velocity (the sliding-mode law's (2.53)).
void computeReferenceTorque(const SerialChainDynamics& model, SerialChainData& data, ConstVectorRef q,
                            ConstVectorRef qd, ConstVectorRef qdr, ConstVectorRef qddr, VectorRef torque);
/// M(q) by composite rigid bodies in joint frames (each composite handed to the parent as a rigid body: mass, first
/// moment, 3×3 inertia) into `mass`; the same matrix as computeMassMatrix up to rounding, on the joint-frame pass
/// (the EKF's Jacobian used it beside the derivatives below; its dense reference in tests/estimation still does).
void computeJointFrameMassMatrix(const SerialChainDynamics& model, SerialChainData& data, ConstVectorRef q,
                                 ConstVectorRef qd, MatrixRef mass);
/// τ = M q̈ + N q̇ + G + F into `torque` by the recursive Newton–Euler algorithm, in joint frames.
void computeInverseDynamicsRnea(const SerialChainDynamics& model, SerialChainData& data, ConstVectorRef q,
                                ConstVectorRef qd, ConstVectorRef qdd, VectorRef torque);
/// The joint frames' transforms at q and the body velocities at q̇ (SerialChainData::JointFrames), each part
/// skipped when `data` holds it for the same bits: a second model's RNEA or reference torque at the same (q, q̇)
/// reuses the whole pass, whatever its links (the inertias are each model's constants, JointFrameInertia). The
/// base-frame pass (computeMassMatrix, the terms, the ABA) takes its sines and cosines from these transforms.
void computeJointFrameMotion(const SerialChainDynamics& model, SerialChainData& data, ConstVectorRef q,
                             ConstVectorRef qd);
/// Forward dynamics and the derivatives of the inverse dynamics on one base-frame pass (computeChainMotion and the
/// composites): M by the CRBA, its Cholesky factor L (M = L Lᵀ) into the lower triangle of `massFactor` (the upper
/// triangle holds M), q̈ = M⁻¹ (τ − N q̇ − G − F) into `acceleration`, ∂τ/∂q at that q̈ into `byPosition` and
/// ∂τ/∂q̇ = 2N + V into `byVelocity` (the Coulomb term left out, as below), each n×n. The derivatives are closed
/// forms on the composite inertias Yc_j and Christoffel terms Bc_j (derivation in the source), O(n²) dot products
/// after O(n) 6×6 work, where computeInverseDynamicsDerivatives runs a tangent recursion per column. False (nothing
/// but M and the bias written) when M(q) is not positive definite.
bool computeForwardDynamicsDerivatives(const SerialChainDynamics& model, SerialChainData& data, ConstVectorRef q,
                                       ConstVectorRef qd, ConstVectorRef torque, MatrixRef massFactor,
                                       VectorRef acceleration, MatrixRef byPosition, MatrixRef byVelocity);
/// The derivatives of the inverse dynamics τ(q, q̇, q̈) = M q̈ + N q̇ + G + F: ∂τ/∂q into `byPosition` and
/// ∂τ/∂q̇ (= 2N + V for the Christoffel N, V the viscous slopes; the Coulomb term's derivative, zero but at
/// q̇_j = 0, is left out) into `byVelocity`, each n×n (either may be skipped by passing a 0×0 matrix). Exact:
/// forward-mode differentiation of the joint-frame RNEA, one tangent recursion per joint (∂E_j/∂q_j is a cross
/// product with the joint axis, RBDA §5.3), O(n²) 6-vector operations in all. The EKF now uses the closed forms
/// of computeForwardDynamicsDerivatives (1.9× cheaper on the PUMA 560 and the UR5e, M and q̈ included:
/// bench/dynamics, derivatives*); this recursion is their independent check.
void computeInverseDynamicsDerivatives(const SerialChainDynamics& model, SerialChainData& data, ConstVectorRef q,
                                       ConstVectorRef qd, ConstVectorRef qdd, MatrixRef byPosition,
                                       MatrixRef byVelocity);

}  // namespace armlab
