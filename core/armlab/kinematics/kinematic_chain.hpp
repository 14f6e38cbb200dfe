#pragma once
// Serial kinematic chains from a Denavit–Hartenberg table (thesis §3.3.1, eq. (3.12)–(3.28)).
//
// Convention of (3.12): A_i = Rot(z, θ_i) Trans(0, 0, d_i) Trans(a_i, 0, 0) Rot(x, α_i), i.e. the standard
// (distal) DH matrix
//   [[cθ, −sθ cα,  sθ sα, a cθ],
//    [sθ,  cθ cα, −cθ sα, a sθ],
//    [ 0,     sα,     cα,    d],
//    [ 0,      0,      0,    1]]
// thesis E8: entry (2,2) is +cos θ cos α (printed −cos θ cos α in (3.12) and (3.14)).
//
// A KinematicChain is a description (style.md §2): algorithms never change it. Results and scratch live in a
// KinematicData built from the chain, so the IK loops never allocate.
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "armlab/util/types.hpp"

namespace armlab {

enum class JointType { revolute, prismatic };

/// One row of a DH table. For a revolute joint θ = q + thetaOffset (d fixed); for a prismatic joint
/// d = q + dOffset (θ fixed). Lengths in m, angles in rad.
struct DhJoint {
  JointType type = JointType::revolute;
  double thetaOffset = 0;  ///< θ for a prismatic joint, offset added to q for a revolute one (rad)
  double dOffset = 0;      ///< d for a revolute joint, offset added to q for a prismatic one (m)
  double a = 0;            ///< link length a_i (m)
  double alpha = 0;        ///< link twist α_i (rad)
  double lowerLimit = 0;   ///< joint limit on q (rad or m)
  double upperLimit = 0;   ///< joint limit on q (rad or m)
  std::string name;        ///< e.g. "θ1", "d3"
};

/// Which rows of the 6-D task (vx, vy, vz, ωx, ωy, ωz) a model controls naturally, e.g. the planar arm (x, y).
using TaskWeights = Eigen::Matrix<double, 6, 1>;

/// An immutable serial chain. Constructing one checks the table (finite values, lower ≤ upper limit).
class KinematicChain {
 public:
  /// Throws InputError on an empty table, a non-finite entry or lowerLimit > upperLimit.
  KinematicChain(std::string name, std::vector<DhJoint> joints, TaskWeights naturalTask = TaskWeights::Ones());

  int dof() const { return static_cast<int>(joints_.size()); }
  const std::string& name() const { return name_; }
  const std::vector<DhJoint>& joints() const { return joints_; }
  const DhJoint& joint(int i) const { return joints_[static_cast<std::size_t>(i)]; }
  /// Task rows this model can control (1 = controlled): the planar arm (1,1,0,0,0,0), the SCARA (1,1,1,0,0,1).
  const TaskWeights& naturalTask() const { return naturalTask_; }
  /// Joint limits as vectors (n).
  Vector lowerLimits() const;
  Vector upperLimits() const;
  /// Upper bound of the distance of any reachable point from the base origin (sum of |a|, |d| and prismatic travel).
  double reachBound() const;
  /// Throws InputError unless q has dof() finite entries.
  void checkConfiguration(ConstVectorRef q, const char* what = "q") const;
  /// cos α_i and sin α_i, cached because the IK inner loops evaluate the chain millions of times.
  double cosAlpha(int i) const { return cosAlpha_[static_cast<std::size_t>(i)]; }
  double sinAlpha(int i) const { return sinAlpha_[static_cast<std::size_t>(i)]; }

 private:
  std::string name_;
  std::vector<DhJoint> joints_;
  TaskWeights naturalTask_;
  std::vector<double> cosAlpha_, sinAlpha_;
};

/// Scratch and results for one chain: world frames 0..n and the 6×n geometric Jacobian.
struct KinematicData {
  explicit KinematicData(const KinematicChain& chain);
  std::vector<Eigen::Matrix3d> rotations;  ///< R_0i, i = 0..n (R_00 = I)
  std::vector<Eigen::Vector3d> origins;    ///< o_i in the base frame, i = 0..n
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian;  ///< [v; ω] at the end-effector origin, base frame (6×n)
};

/// A configuration drawn uniformly inside the joint limits. With `oneTurn`, revolute joints whose limits span
/// more than 2π are drawn from [−π, π] ∩ limits (the rest repeats the same poses).
Vector sampleConfiguration(const KinematicChain& chain, std::mt19937_64& random, bool oneTurn = false);

/// The DH matrix A_i of (3.12) with the E8 sign, for joint variable q.
Eigen::Isometry3d dhTransform(const DhJoint& joint, double q);

/// One link of the forward recursion: (R_0,i+1, o_i+1) from (R_0i, o_i) and joint variable q of joint i (0-based),
/// i.e. T_0,i+1 = T_0i A_i. For algorithms that walk the chain themselves (e.g. recursive dynamics).
void dhStep(const KinematicChain& chain, int i, double q, const Eigen::Matrix3d& rotation,
            const Eigen::Vector3d& origin, Eigen::Matrix3d& nextRotation, Eigen::Vector3d& nextOrigin);
/// dhStep with cos θ_i, sin θ_i and d_i already evaluated at q (the same operations, so the same bits): for a caller
/// that has the joint's trigonometry from another pass (the serial-chain dynamics' joint frames).
void dhStepWithTrig(const KinematicChain& chain, int i, double cosTheta, double sinTheta, double d,
                    const Eigen::Matrix3d& rotation, const Eigen::Vector3d& origin, Eigen::Matrix3d& nextRotation,
                    Eigen::Vector3d& nextOrigin);

/// Forward kinematics: fills data.rotations / data.origins (frames 0..n). q has dof() entries (not checked here).
void computeFrames(const KinematicChain& chain, ConstVectorRef q, KinematicData& data);
/// computeFrames, then the geometric Jacobian (3.25) into data.jacobian:
/// column i = [z_{i−1} × (o_n − o_{i−1}); z_{i−1}] for a revolute joint, [z_{i−1}; 0] for a prismatic one.
void computeFramesAndJacobian(const KinematicChain& chain, ConstVectorRef q, KinematicData& data);

/// End-effector pose T_0n (checks q).
Eigen::Isometry3d forwardKinematics(const KinematicChain& chain, ConstVectorRef q);
/// The 6×n geometric Jacobian (checks q).
Matrix geometricJacobian(const KinematicChain& chain, ConstVectorRef q);

/// One drawable frame of the chain, for scenes: the world pose of frame i and the joint that moves frame i+1.
struct JointFrame {
  Eigen::Isometry3d pose;   ///< world pose of DH frame i (i = 0 is the base)
  JointType nextJointType;  ///< type of joint i+1, whose axis is this frame's z (meaningless for the last frame)
};
/// Every DH frame 0..n for configuration q (n + 1 entries). Checks q.
std::vector<JointFrame> jointFrames(const KinematicChain& chain, ConstVectorRef q);

/// Roll-pitch-yaw of (3.19): R = Rot(z, φz) Rot(y, φy) Rot(x, φx). Returns (φx, φy, φz) with φy ∈ [−π/2, π/2].
Eigen::Vector3d rollPitchYaw(const Eigen::Matrix3d& rotation);
/// Rot(z, φz) Rot(y, φy) Rot(x, φx).
Eigen::Matrix3d rotationFromRollPitchYaw(const Eigen::Vector3d& rollPitchYaw);
/// Position and roll-pitch-yaw: (x, y, z, φx, φy, φz).
Eigen::Matrix<double, 6, 1> positionAndRollPitchYaw(const Eigen::Isometry3d& pose);
Eigen::Isometry3d poseFromPositionAndRollPitchYaw(const Eigen::Matrix<double, 6, 1>& xyzRpy);

/// The 6-D pose error of `target` relative to `current`, in the base frame: [p_t − p_c; log(R_t R_cᵀ)]
/// (the orientation part is the rotation vector, consistent with the geometric Jacobian's ω rows).
Eigen::Matrix<double, 6, 1> poseError(const Eigen::Isometry3d& target, const Eigen::Isometry3d& current);

/// Yoshikawa manipulability √det(J Jᵀ) of the weighted rows (product of the singular values of diag(w) J).
double manipulability(ConstMatrixRef jacobian, const TaskWeights& weights = TaskWeights::Ones());
/// Singularity measure: the smallest singular value of diag(w) J over min(rows with w ≠ 0, n) values
/// (0 at a singular configuration, where a task direction or a joint combination is lost).
double smallestSingularValue(ConstMatrixRef jacobian, const TaskWeights& weights = TaskWeights::Ones());

}  // namespace armlab
