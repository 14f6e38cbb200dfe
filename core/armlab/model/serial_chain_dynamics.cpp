#include "armlab/model/serial_chain_dynamics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>

#include "armlab/model/two_link_arm.hpp"  // signum
#include "armlab/util/error.hpp"
#include "armlab/util/fast_trig.hpp"
#include "armlab/util/small_matrix.hpp"

namespace armlab {

namespace {

// The small spatial-algebra helpers of the recursions, forced inline: GCC kept them as calls returning 6-vectors
// through memory, which cost as much as their arithmetic (callgrind, the UR5e RNEA).
#define ARMLAB_ALWAYS_INLINE [[gnu::always_inline]] inline

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0.0, -v.z(), v.y(),
       v.z(), 0.0, -v.x(),
       -v.y(), v.x(), 0.0;
  return s;
}

// v×  (Featherstone's crm): the motion cross product operator of v = [ω; u].
SpatialMatrix motionCross(const SpatialVector& v) {
  SpatialMatrix x = SpatialMatrix::Zero();
  const Eigen::Matrix3d w = skew(v.head<3>());
  x.topLeftCorner<3, 3>() = w;
  x.bottomLeftCorner<3, 3>() = skew(v.tail<3>());
  x.bottomRightCorner<3, 3>() = w;
  return x;
}

// v×* = −(v×)ᵀ (Featherstone's crf): the force cross product operator.
SpatialMatrix forceCross(const SpatialVector& v) {
  SpatialMatrix x = SpatialMatrix::Zero();
  const Eigen::Matrix3d w = skew(v.head<3>());
  x.topLeftCorner<3, 3>() = w;
  x.topRightCorner<3, 3>() = skew(v.tail<3>());
  x.bottomRightCorner<3, 3>() = w;
  return x;
}

// f⊼, the operator with f⊼ v = v×* f for a force f = [n; f]: [[−n×, −f×], [−f×, 0]] (skew-symmetric).
SpatialMatrix forceCrossOperand(const SpatialVector& f) {
  SpatialMatrix x = SpatialMatrix::Zero();
  const Eigen::Matrix3d fLinear = skew(f.tail<3>());
  x.topLeftCorner<3, 3>() = -skew(f.head<3>());
  x.topRightCorner<3, 3>() = -fLinear;
  x.bottomLeftCorner<3, 3>() = -fLinear;
  return x;
}

// v × m for motion vectors, without forming the 6×6 operator.
ARMLAB_ALWAYS_INLINE SpatialVector motionCrossProduct(const SpatialVector& v, const SpatialVector& m) {
  SpatialVector result;
  result.head<3>() = v.head<3>().cross(m.head<3>());
  result.tail<3>() = v.tail<3>().cross(m.head<3>()) + v.head<3>().cross(m.tail<3>());
  return result;
}

// v ×* f for a force f.
ARMLAB_ALWAYS_INLINE SpatialVector forceCrossProduct(const SpatialVector& v, const SpatialVector& f) {
  SpatialVector result;
  result.head<3>() = v.head<3>().cross(f.head<3>()) + v.tail<3>().cross(f.tail<3>());
  result.tail<3>() = v.head<3>().cross(f.tail<3>());
  return result;
}

// One scratch object per thread (style.md §2 keeps scratch out of the model; the DynamicsModel interface has no slot
// for it), rebuilt only when the joint count changes: a run's plant and nominal model share it without allocating.
SerialChainData& threadWorkspace(const SerialChainDynamics& model) {
  thread_local std::optional<SerialChainData> data;
  if (!data || data->dof != model.dof()) data.emplace(model.chain());
  return *data;
}

// Whether `key` holds the bits of `values` (n doubles); if not, copies them in. Bits, not ==: −0.0 == 0.0, but
// sin(−0.0) is −0.0, and a reused result must be the one the operations would give.
// A plain loop: a few to 13 entries, where a call to libc's memcmp cost more than the comparison (callgrind).
bool sameBitsElseStore(double* key, const double* values, std::size_t n) {
  bool same = true;
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t stored, given;
    std::memcpy(&stored, key + i, sizeof stored);
    std::memcpy(&given, values + i, sizeof given);
    if (stored != given) {
      same = false;
      key[i] = values[i];
    }
  }
  return same;
}

// The DH table as computeFrames reads it (dhStep: type, offsets, a, α) against the key's; stored where different.
bool sameDhTable(std::vector<double>& key, const KinematicChain& chain) {
  bool same = true;
  for (int j = 0; j < chain.dof(); ++j) {
    const DhJoint& joint = chain.joint(j);
    const double values[5] = {joint.type == JointType::revolute ? 0.0 : 1.0, joint.thetaOffset, joint.dOffset, joint.a,
                              joint.alpha};
    same = sameBitsElseStore(key.data() + 5 * j, values, 5) && same;
  }
  return same;
}

// The links' mass, centre of mass and inertia against the key's; stored where different.
bool sameLinkInertias(std::vector<double>& key, const std::vector<LinkInertia>& links) {
  bool same = true;
  for (std::size_t j = 0; j < links.size(); ++j) {
    double* slot = key.data() + 13 * j;
    same = sameBitsElseStore(slot, &links[j].mass, 1) && same;
    same = sameBitsElseStore(slot + 1, links[j].centreOfMass.data(), 3) && same;
    same = sameBitsElseStore(slot + 4, links[j].inertia.data(), 9) && same;
  }
  return same;
}

// The joint frames' transforms at q (SerialChainData::JointFrames), skipped when the workspace holds them for the
// same bits of the DH table and q; a new q invalidates the velocities.
void updateJointTransforms(const SerialChainDynamics& model, SerialChainData& data, ConstVectorRef q) {
  const KinematicChain& chain = model.chain();
  const int n = chain.dof();
  SerialChainData::JointFrames& frames = data.jointFrames;
  SerialChainData::JointFrames::Key& key = frames.key;
  // Both comparisons run (and store) whatever the other finds, so the key is complete afterwards.
  const bool sameChain = sameDhTable(key.chain, chain);
  const bool sameQ = sameBitsElseStore(key.q.data(), q.data(), static_cast<std::size_t>(n));
  if (key.transforms && sameChain && sameQ) return;
  key.velocity = false;
  for (int j = 0; j < n; ++j) {
    const DhJoint& joint = chain.joint(j);
    SerialChainData::JointFrames::Transform& t = frames.transforms[static_cast<std::size_t>(j)];
    // J_j = DH frame j · Rz(θ_j) Tz(d_j), DH frame j = J_{j−1} · Tx(a_{j−1}) Rx(α_{j−1}) ((3.12), E8); J_{−1} is
    // DH frame 0 (a_{−1} = α_{−1} = 0). θ_j and d_j as dhStep evaluates them.
    const double theta = joint.type == JointType::revolute ? joint.thetaOffset + q[j] : joint.thetaOffset;
    const double d = joint.type == JointType::prismatic ? joint.dOffset + q[j] : joint.dOffset;
    // armlab::sinCos (util/fast_trig.hpp, within 1 ulp of libm for joint angles): libm's sincos was about a fifth
    // of a 7-joint RNEA (a call with its range checks per joint); every chain pass reads these values.
    const SinCos trig = sinCos(theta);
    t.cosTheta = trig.cos;
    t.sinTheta = trig.sin;
    t.cosAlpha = j > 0 ? chain.cosAlpha(j - 1) : 1.0;
    t.sinAlpha = j > 0 ? chain.sinAlpha(j - 1) : 0.0;
    t.translation = Eigen::Vector3d(j > 0 ? chain.joint(j - 1).a : 0.0, -t.sinAlpha * d, t.cosAlpha * d);
  }
  key.transforms = true;
}

// Frames, joint motion axes S_j and spatial inertias Y_j (about the base origin), and with `withVelocity` the body
// velocities v_j and axis rates Ṡ_j for joint rates qd. Each of the three parts is skipped when `data` already holds
// it for the same bits of its inputs (SerialChainData::MotionKey): the plant after the nominal model at the same
// (q, q̇) finds the frames, axes and velocities, and with equal links the inertias.
void computeChainMotion(const SerialChainDynamics& model, SerialChainData& data, ConstVectorRef q,
                        ConstVectorRef qd, bool withVelocity) {
  const KinematicChain& chain = model.chain();
  const int n = chain.dof();
  const auto count = static_cast<std::size_t>(n);
  SerialChainData::MotionKey& key = data.motionKey;
  const std::vector<Eigen::Matrix3d>& rotations = data.frames.rotations;
  const std::vector<Eigen::Vector3d>& origins = data.frames.origins;

  // Both comparisons run (and store) whatever the other finds, so the key is complete afterwards.
  const bool sameChain = sameDhTable(key.chain, chain);
  const bool sameQ = sameBitsElseStore(key.q.data(), q.data(), count);
  if (!(key.geometry && sameChain && sameQ)) {
    key.inertias = key.velocity = false;
    // eq. (3.12) with thesis E8, as computeFrames does it, with the sines and cosines of the joint-frame pass (the
    // same values): the controller's RNEA and the plant's ABA at one (q, q̇) evaluate them once.
    updateJointTransforms(model, data, q);
    data.frames.rotations[0].setIdentity();
    data.frames.origins[0].setZero();
    for (int j = 0; j < n; ++j) {
      const auto index = static_cast<std::size_t>(j);
      const DhJoint& joint = chain.joint(j);
      const SerialChainData::JointFrames::Transform& t = data.jointFrames.transforms[index];
      const double d = joint.type == JointType::prismatic ? joint.dOffset + q[j] : joint.dOffset;
      dhStepWithTrig(chain, j, t.cosTheta, t.sinTheta, d, data.frames.rotations[index], data.frames.origins[index],
                     data.frames.rotations[index + 1], data.frames.origins[index + 1]);
    }
    for (int j = 0; j < n; ++j) {
      const auto index = static_cast<std::size_t>(j);
      // Joint j turns or slides about z_j through o_j (frame j precedes joint j + 1 in DH numbering, (3.25)).
      const Eigen::Vector3d axis = rotations[index].col(2);
      SpatialVector& s = data.axes[index];
      if (chain.joint(j).type == JointType::revolute) {
        s.head<3>() = axis;
        s.tail<3>() = origins[index].cross(axis);  // velocity of the point at the base origin: o × ω
      } else {
        s.head<3>().setZero();
        s.tail<3>() = axis;
      }
    }
    key.geometry = true;
  }

  const std::vector<LinkInertia>& links = model.parameters().links;
  const bool sameLinks = sameLinkInertias(key.links, links);
  if (!(key.inertias && sameLinks)) {
    for (int j = 0; j < n; ++j) {
      const auto index = static_cast<std::size_t>(j);
      // Body j in the base frame: Y = [[Ic + m c×c×ᵀ, m c×], [m c×ᵀ, m 1]] about the base origin.
      const LinkInertia& link = links[index];
      const Eigen::Matrix3d& rotation = rotations[index + 1];
      const Eigen::Vector3d centre = origins[index + 1] + rotation * link.centreOfMass;
      const Eigen::Matrix3d centreCross = skew(centre);
      SpatialMatrix& inertia = data.inertias[index];
      inertia.topLeftCorner<3, 3>().noalias() = rotation * link.inertia * rotation.transpose();
      inertia.topLeftCorner<3, 3>().noalias() -= link.mass * centreCross * centreCross;
      inertia.topRightCorner<3, 3>() = link.mass * centreCross;
      inertia.bottomLeftCorner<3, 3>() = -link.mass * centreCross;
      inertia.bottomRightCorner<3, 3>() = link.mass * Eigen::Matrix3d::Identity();
    }
    key.inertias = true;
  }

  if (!withVelocity) return;
  const bool sameQd = sameBitsElseStore(key.qd.data(), qd.data(), count);
  if (key.velocity && sameQd) return;
  SpatialVector velocity = SpatialVector::Zero();
  for (int j = 0; j < n; ++j) {
    const auto index = static_cast<std::size_t>(j);
    velocity += data.axes[index] * qd[j];
    data.velocities[index] = velocity;
    data.axisRates[index] = motionCrossProduct(velocity, data.axes[index]);  // Ṡ_j = v_j × S_j (S_j moves with body j)
  }
  key.velocity = true;
}

// Yc_j = Σ_{i ≥ j} Y_i and Yc_j S_j; with `withCoriolis` also Bc_j = Σ_{i ≥ j} B_i.
void accumulateComposites(SerialChainData& data, int n, bool withCoriolis) {
  for (int j = n - 1; j >= 0; --j) {
    const auto index = static_cast<std::size_t>(j);
    data.compositeInertias[index] = data.inertias[index];
    if (j + 1 < n) data.compositeInertias[index] += data.compositeInertias[index + 1];
    data.compositeAxes[index].noalias() = data.compositeInertias[index] * data.axes[index];
    if (withCoriolis) {
      // B_j = ½ (v×* Y − Y v× + (Y v)⊼): B_j v = v×* Y v and B_j + B_jᵀ = Ẏ_j (Echeandia & Wensing 2021).
      const SpatialMatrix& inertia = data.inertias[index];
      const SpatialVector& velocity = data.velocities[index];
      SpatialMatrix& composite = data.compositeCoriolis[index];
      composite.noalias() = forceCross(velocity) * inertia;
      composite.noalias() -= inertia * motionCross(velocity);
      composite += forceCrossOperand(inertia * velocity);
      composite *= 0.5;
      if (j + 1 < n) composite += data.compositeCoriolis[index + 1];
    }
  }
}

void fillMassMatrix(const SerialChainDynamics& model, const SerialChainData& data, MatrixRef mass) {
  const int n = model.dof();
  const Vector& armature = model.parameters().armature;
  for (int k = 0; k < n; ++k) {
    const SpatialVector& compositeAxis = data.compositeAxes[static_cast<std::size_t>(k)];
    for (int j = 0; j <= k; ++j) {
      // M_jk = S_jᵀ Yc_max(j,k) S_k (CRBA).
      const double value = data.axes[static_cast<std::size_t>(j)].dot(compositeAxis);
      mass(j, k) = value;
      mass(k, j) = value;
    }
    if (armature.size() > 0) mass(k, k) += armature[k];
  }
}

void fillGravity(const SerialChainDynamics& model, const SerialChainData& data, VectorRef gravity) {
  // G_j = S_jᵀ Yc_j [0; −g]: the torque that holds the chain still against gravity.
  const Eigen::Vector3d& g = model.activeGravity();
  for (int j = 0; j < model.dof(); ++j) gravity[j] = -data.compositeAxes[static_cast<std::size_t>(j)].tail<3>().dot(g);
}

void fillCoriolis(const SerialChainDynamics& model, const SerialChainData& data, MatrixRef coriolis) {
  // N = Σ_i J_iᵀ (Y_i J̇_i + B_i J_i) grouped by composites: N_jk = S_jᵀ (Yc_m Ṡ_k + Bc_m S_k), m = max(j, k).
  const int n = model.dof();
  for (int k = 0; k < n; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    const SpatialVector& axisK = data.axes[kk];
    const SpatialVector& rateK = data.axisRates[kk];
    SpatialVector upper;
    upper.noalias() = data.compositeInertias[kk] * rateK;
    upper.noalias() += data.compositeCoriolis[kk] * axisK;
    for (int j = 0; j <= k; ++j) coriolis(j, k) = data.axes[static_cast<std::size_t>(j)].dot(upper);
    for (int j = k + 1; j < n; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      // S_jᵀ Yc_j Ṡ_k + S_jᵀ Bc_j S_k, with Yc_j S_j already at hand.
      coriolis(j, k) = data.compositeAxes[jj].dot(rateK) +
                       data.axes[jj].dot(data.compositeCoriolis[jj] * axisK);
    }
  }
}

// thesis C2: viscous v q̇ plus Coulomb p sgn q̇ of joint i, sgn(0) = 0 (empty vectors mean no friction).
double jointFriction(const SerialChainInertialParameters& p, Eigen::Index i, double rate) {
  const double viscous = p.viscous.size() > 0 ? p.viscous[i] : 0.0;
  const double coulomb = p.coulomb.size() > 0 ? p.coulomb[i] : 0.0;
  return viscous * rate + coulomb * signum(rate);
}

void fillFriction(const SerialChainInertialParameters& p, ConstVectorRef qd, VectorRef friction) {
  for (Eigen::Index i = 0; i < qd.size(); ++i) friction[i] = jointFriction(p, i, qd[i]);
}

void checkInertia(const LinkInertia& link, const std::string& where) {
  require(std::isfinite(link.mass) && link.mass >= 0.0, where + ": mass must be a finite number >= 0");
  require(link.centreOfMass.allFinite(), where + ": centre of mass must be finite");
  require(link.inertia.allFinite(), where + ": inertia must be finite");
  const double scale = std::max(1.0, link.inertia.cwiseAbs().maxCoeff());
  require((link.inertia - link.inertia.transpose()).cwiseAbs().maxCoeff() <= 1e-12 * scale,
          where + ": inertia must be symmetric");
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(link.inertia, Eigen::EigenvaluesOnly);
  require(eigen.eigenvalues().minCoeff() >= -1e-12 * scale,
          where + ": inertia about the centre of mass must be positive semi-definite");
}

void checkPerJoint(const Vector& values, int n, const std::string& name, const std::string& what) {
  require(values.size() == 0 || values.size() == n,
          name + ": " + what + " needs one value per joint (" + std::to_string(n) + ") or none, got " +
              std::to_string(values.size()));
  for (Eigen::Index i = 0; i < values.size(); ++i)
    require(std::isfinite(values[i]) && values[i] >= 0.0,
            name + ": " + what + " of joint " + std::to_string(i + 1) + " must be a finite number >= 0");
}

// --- Joint frames: the RNEA, the reference-torque recursion, the ABA and the derivatives -------------------------
// Body j's quantities are expressed in its joint frame J_j (SerialChainData::JointFrames), where joint j's axis is
// the unit vector S_j = [e_z; 0] (revolute) or [0; e_z] (prismatic): S_jᵀ f is one component of f, S_j q̈_j adds to
// one component, and body j's inertia is a constant of the model (JointFrameInertia). Between J_{j−1} and J_j there
// is one rotation E_j = Rx(α_{j−1}) Rz(θ_j), applied as its two elementary rotations, and one translation p_j.
// Against the base-frame recursions that these replace (6×6 inertias rebuilt at every q, 3×3 frame products), this
// is 3-vector arithmetic only (issue 13's 3× KDL target; docs/serial_chains.md).
using Spatial = SerialChainData::JointFrames::Spatial;
using JointTransform = SerialChainData::JointFrames::Transform;

bool revolute(const DhJoint& joint) { return joint.type == JointType::revolute; }

// Eᵀ x (J_{j−1} coordinates into J_j's): Rz(θ)ᵀ Rx(α)ᵀ x.
ARMLAB_ALWAYS_INLINE Eigen::Vector3d rotateToChild(const JointTransform& t, const Eigen::Vector3d& x) {
  const double y1 = t.cosAlpha * x[1] + t.sinAlpha * x[2];
  const double y2 = t.cosAlpha * x[2] - t.sinAlpha * x[1];
  return Eigen::Vector3d(t.cosTheta * x[0] + t.sinTheta * y1, t.cosTheta * y1 - t.sinTheta * x[0], y2);
}

// E x (J_j coordinates into J_{j−1}'s): Rx(α) Rz(θ) x.
ARMLAB_ALWAYS_INLINE Eigen::Vector3d rotateToParent(const JointTransform& t, const Eigen::Vector3d& x) {
  const double y0 = t.cosTheta * x[0] - t.sinTheta * x[1];
  const double y1 = t.sinTheta * x[0] + t.cosTheta * x[1];
  return Eigen::Vector3d(y0, t.cosAlpha * y1 - t.sinAlpha * x[2], t.sinAlpha * y1 + t.cosAlpha * x[2]);
}

// ^jX_{j−1} m: a motion vector of J_{j−1} in J_j, ω' = Eᵀ ω, v' = Eᵀ (v + ω × p) (the velocity at J_j's origin).
ARMLAB_ALWAYS_INLINE Spatial motionToChild(const JointTransform& t, const Spatial& m) {
  return {rotateToChild(t, m.angular), rotateToChild(t, m.linear + m.angular.cross(t.translation))};
}

// ^{j−1}X_j* f: a force of J_j in J_{j−1}, f' = E f, n' = E n + p × f' (the moment about J_{j−1}'s origin).
ARMLAB_ALWAYS_INLINE Spatial forceToParent(const JointTransform& t, const Spatial& f) {
  const Eigen::Vector3d linear = rotateToParent(t, f.linear);
  return {rotateToParent(t, f.angular) + t.translation.cross(linear), linear};
}

// Y m for a rigid body's spatial inertia about the frame origin: [Ī ω + h × v; m v − h × ω].
ARMLAB_ALWAYS_INLINE Spatial inertiaTimes(const JointFrameInertia& inertia, const Spatial& m) {
  return {inertia.rotational * m.angular + inertia.firstMoment.cross(m.linear),
          inertia.mass * m.linear - inertia.firstMoment.cross(m.angular)};
}

// v ×* f = [ω × n + u × f; ω × f] (Featherstone's crf).
ARMLAB_ALWAYS_INLINE Spatial forceCross(const Spatial& v, const Spatial& f) {
  return {v.angular.cross(f.angular) + v.linear.cross(f.linear), v.angular.cross(f.linear)};
}

// v × m = [ω × ω_m; u × ω_m + ω × u_m] (Featherstone's crm).
ARMLAB_ALWAYS_INLINE Spatial motionCross(const Spatial& v, const Spatial& m) {
  return {v.angular.cross(m.angular), v.linear.cross(m.angular) + v.angular.cross(m.linear)};
}

ARMLAB_ALWAYS_INLINE Spatial operator+(const Spatial& x, const Spatial& y) {
  return {x.angular + y.angular, x.linear + y.linear};
}
ARMLAB_ALWAYS_INLINE Spatial operator-(const Spatial& x, const Spatial& y) {
  return {x.angular - y.angular, x.linear - y.linear};
}
ARMLAB_ALWAYS_INLINE Spatial& operator+=(Spatial& x, const Spatial& y) {
  x.angular += y.angular;
  x.linear += y.linear;
  return x;
}

// x × e_z = (x_y, −x_x, 0) times s.
ARMLAB_ALWAYS_INLINE Eigen::Vector3d crossZ(const Eigen::Vector3d& x, double s) {
  return Eigen::Vector3d(x[1] * s, -x[0] * s, 0.0);
}

// m × S_j s: the motion cross product with joint j's axis times a rate s (Ṡ_j s for S_j moving with velocity m):
// [ω; v] × [e_z; 0] = [ω × e_z; v × e_z], [ω; v] × [0; e_z] = [0; ω × e_z].
ARMLAB_ALWAYS_INLINE Spatial crossAxis(const Spatial& m, bool isRevolute, double s) {
  if (isRevolute) return {crossZ(m.angular, s), crossZ(m.linear, s)};
  return {Eigen::Vector3d::Zero(), crossZ(m.angular, s)};
}

// S_j ×* f: [e_z; 0] ×* [n; f] = [e_z × n; e_z × f], [0; e_z] ×* [n; f] = [e_z × f; 0] (e_z × x = −x × e_z).
ARMLAB_ALWAYS_INLINE Spatial axisCrossForce(bool isRevolute, const Spatial& f) {
  if (isRevolute) return {crossZ(f.angular, -1.0), crossZ(f.linear, -1.0)};
  return {crossZ(f.linear, -1.0), Eigen::Vector3d::Zero()};
}

// S_jᵀ f (or the S_j component of a motion vector).
ARMLAB_ALWAYS_INLINE double& axisComponent(Spatial& x, bool isRevolute) {
  return isRevolute ? x.angular[2] : x.linear[2];
}
ARMLAB_ALWAYS_INLINE double axisComponent(const Spatial& x, bool isRevolute) {
  return isRevolute ? x.angular[2] : x.linear[2];
}

// E as a matrix (for the composites' 3×3 inertias).
Eigen::Matrix3d rotationMatrix(const JointTransform& t) {
  Eigen::Matrix3d e;
  e << t.cosTheta, -t.sinTheta, 0.0,
       t.cosAlpha * t.sinTheta, t.cosAlpha * t.cosTheta, -t.sinAlpha,
       t.sinAlpha * t.sinTheta, t.sinAlpha * t.cosTheta, t.cosAlpha;
  return e;
}

// The RNEA's two passes in joint frames on the velocities of computeJointFrameMotion; `qdd` null means q̈ = 0 (the
// bias N q̇ + G + F of forward dynamics). Forward: a_j = ^jX_{j−1} a_{j−1} + S_j q̈_j + v_j × S_j q̇_j, the base
// accelerating by −g (gravity as a fictitious force); f_j = Y_j a_j + v_j ×* Y_j v_j. Backward: f_{j−1} +=
// ^{j−1}X_j* f_j, τ_j = S_jᵀ f_j. Leaves a_j and the transmitted forces in data.jointFrames; `torque` may be null.
void jointFrameNewtonEuler(const SerialChainDynamics& model, SerialChainData& data, ConstVectorRef qd,
                           const double* qdd, double* torque) {
  const int n = model.dof();
  const KinematicChain& chain = model.chain();
  SerialChainData::JointFrames& frames = data.jointFrames;
  const std::vector<JointFrameInertia>& inertias = model.jointFrameInertias();
  Spatial acceleration;
  acceleration.linear = -model.activeGravity();
  for (int j = 0; j < n; ++j) {
    const auto index = static_cast<std::size_t>(j);
    const bool isRevolute = revolute(chain.joint(j));
    const Spatial& velocity = frames.velocities[index];
    acceleration = motionToChild(frames.transforms[index], acceleration) + crossAxis(velocity, isRevolute, qd[j]);
    if (qdd != nullptr) axisComponent(acceleration, isRevolute) += qdd[j];
    frames.accelerations[index] = acceleration;
    frames.forces[index] = inertiaTimes(inertias[index], acceleration) +
                           forceCross(velocity, inertiaTimes(inertias[index], velocity));
  }
  const SerialChainInertialParameters& p = model.parameters();
  for (int j = n - 1; j >= 0; --j) {
    const auto index = static_cast<std::size_t>(j);
    if (torque != nullptr) {
      torque[j] = axisComponent(frames.forces[index], revolute(chain.joint(j)));
      if (qdd != nullptr && p.armature.size() > 0) torque[j] += p.armature[j] * qdd[j];
      torque[j] += jointFriction(p, j, qd[j]);
    }
    if (j > 0) frames.forces[index - 1] += forceToParent(frames.transforms[index], frames.forces[index]);
  }
}

}  // namespace

SerialChainData::SerialChainData(const KinematicChain& chain) : dof(chain.dof()), frames(chain) {
  const auto n = static_cast<std::size_t>(dof);
  axes.resize(n, SpatialVector::Zero());
  axisRates.resize(n, SpatialVector::Zero());
  velocities.resize(n, SpatialVector::Zero());
  inertias.resize(n, SpatialMatrix::Zero());
  compositeInertias.resize(n, SpatialMatrix::Zero());
  compositeCoriolis.resize(n, SpatialMatrix::Zero());
  compositeAxes.resize(n, SpatialVector::Zero());
  accelerations.resize(n, SpatialVector::Zero());
  forces.resize(n, SpatialVector::Zero());
  upperColumns.resize(n, SpatialVector::Zero());
  factorStorage.resize(std::max(n * n, 2 * n), 0.0);  // the Cholesky factor, or the ABA's D and u
  motionKey.chain.resize(5 * n);
  motionKey.q.resize(n);
  motionKey.qd.resize(n);
  motionKey.links.resize(13 * n);
  jointFrames.transforms.resize(n);
  for (auto* field : {&jointFrames.velocities, &jointFrames.accelerations, &jointFrames.forces,
                      &jointFrames.tangentForces})
    field->resize(n);
  jointFrames.compositeMass.resize(n, 0.0);
  jointFrames.compositeMoment.resize(n, Eigen::Vector3d::Zero());
  jointFrames.compositeRotational.resize(n, Eigen::Matrix3d::Zero());
  jointFrames.key.chain.resize(5 * n);
  jointFrames.key.q.resize(n);
  jointFrames.key.qd.resize(n);
}

LinkInertia combineInertias(const LinkInertia& a, const LinkInertia& b) {
  LinkInertia result;
  result.mass = a.mass + b.mass;
  if (result.mass <= 0.0) {
    result.inertia = a.inertia + b.inertia;
    return result;
  }
  result.centreOfMass = (a.mass * a.centreOfMass + b.mass * b.centreOfMass) / result.mass;
  // Parallel axis: I about a point displaced by d from the centre of mass adds m (|d|² 1 − d dᵀ).
  auto shifted = [&](const LinkInertia& part) {
    const Eigen::Vector3d d = part.centreOfMass - result.centreOfMass;
    return Eigen::Matrix3d(part.inertia + part.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose()));
  };
  result.inertia = shifted(a) + shifted(b);
  return result;
}

SerialChainDynamics::SerialChainDynamics(std::string name, KinematicChain chain,
                                         SerialChainInertialParameters parameters, bool gravityOn)
    : name_(std::move(name)), chain_(std::move(chain)), parameters_(std::move(parameters)), gravityOn_(gravityOn) {
  const int n = chain_.dof();
  require(static_cast<int>(parameters_.links.size()) == n,
          name_ + ": needs one link inertia per joint (" + std::to_string(n) + "), got " +
              std::to_string(parameters_.links.size()));
  for (int i = 0; i < n; ++i)
    checkInertia(parameters_.links[static_cast<std::size_t>(i)], name_ + ", link " + std::to_string(i + 1));
  checkPerJoint(parameters_.viscous, n, name_, "viscous friction");
  checkPerJoint(parameters_.coulomb, n, name_, "Coulomb friction");
  checkPerJoint(parameters_.armature, n, name_, "armature inertia");
  require(parameters_.gravity.allFinite(), name_ + ": gravity vector must be finite");
  activeGravity_ = gravityOn_ ? parameters_.gravity : Eigen::Vector3d::Zero();
  // Each link's inertia in its joint frame J_j, where it stays: DH frame j+1 = J_j · Tx(a_j) Rx(α_j), so
  // c_J = (a_j, 0, 0) + Rx(α_j) c and I_c,J = Rx(α_j) I_c Rx(α_j)ᵀ, then the parallel-axis theorem to J_j's origin.
  for (int j = 0; j < n; ++j) {
    const LinkInertia& link = parameters_.links[static_cast<std::size_t>(j)];
    const double ca = chain_.cosAlpha(j), sa = chain_.sinAlpha(j);
    Eigen::Matrix3d twist;
    twist << 1.0, 0.0, 0.0,
             0.0, ca, -sa,
             0.0, sa, ca;
    const Eigen::Vector3d centre = Eigen::Vector3d(chain_.joint(j).a, 0.0, 0.0) + twist * link.centreOfMass;
    JointFrameInertia inertia;
    inertia.mass = link.mass;
    inertia.firstMoment = link.mass * centre;
    inertia.rotational = twist * link.inertia * twist.transpose() +
                         link.mass * (centre.squaredNorm() * Eigen::Matrix3d::Identity() - centre * centre.transpose());
    jointFrameInertias_.push_back(inertia);
  }

  // A joint that moves neither mass nor inertia makes M singular everywhere; test one configuration.
  const Vector middle = 0.5 * (chain_.lowerLimits() + chain_.upperLimits());
  SerialChainData data(chain_);
  Matrix mass(n, n);
  computeMassMatrix(*this, data, middle, mass);
  const Eigen::LLT<Matrix> cholesky(mass);
  require(cholesky.info() == Eigen::Success,
          name_ + ": the mass matrix is not positive definite (a joint moves no mass or inertia)");
}

// The checks on the integrator's path build their message only on failure: require() would allocate it every call.
void SerialChainDynamics::checkJointVector(ConstVectorRef values, const char* what) const {
  if (values.size() != dof())
    throw InputError(name_ + ": " + what + " has " + std::to_string(values.size()) + " entries, the robot has " +
                     std::to_string(dof()) + " joints");
  for (Eigen::Index i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]))
      throw InputError(name_ + ": " + what + " of joint " + std::to_string(i + 1) + " is not a finite number");
}

namespace {

void checkOutputSize(const SerialChainDynamics& model, Eigen::Index size, const char* what) {
  if (size != model.dof())
    throw InputError(model.name() + ": " + what + " must have " + std::to_string(model.dof()) + " entries, got " +
                     std::to_string(size));
}

void checkMatrixSize(const SerialChainDynamics& model, Eigen::Index rows, Eigen::Index cols, const char* what) {
  if (rows != model.dof() || cols != model.dof())
    throw InputError(model.name() + ": " + what + " must be " + std::to_string(model.dof()) + "x" +
                     std::to_string(model.dof()) + ", got " + std::to_string(rows) + "x" + std::to_string(cols));
}

void checkData(const SerialChainDynamics& model, const DynamicsData& data) {
  const int n = model.dof();
  if (data.mass.rows() != n || data.mass.cols() != n || data.coriolis.rows() != n || data.coriolis.cols() != n ||
      data.gravity.size() != n || data.friction.size() != n || data.bias.size() != n || data.acceleration.size() != n)
    throw InputError(model.name() + ": DynamicsData must be sized for " + std::to_string(n) +
                     " joints (DynamicsData(dof))");
}

}  // namespace

void SerialChainDynamics::massMatrix(ConstVectorRef q, MatrixRef mass) const {
  checkJointVector(q, "q");
  checkMatrixSize(*this, mass.rows(), mass.cols(), "mass matrix");
  computeMassMatrix(*this, threadWorkspace(*this), q, mass);
}

void SerialChainDynamics::coriolisMatrix(ConstVectorRef q, ConstVectorRef qd, MatrixRef coriolis) const {
  checkJointVector(q, "q");
  checkJointVector(qd, "qd");
  checkMatrixSize(*this, coriolis.rows(), coriolis.cols(), "Coriolis matrix");
  SerialChainData& data = threadWorkspace(*this);
  computeChainMotion(*this, data, q, qd, true);
  accumulateComposites(data, dof(), true);
  fillCoriolis(*this, data, coriolis);
}

void SerialChainDynamics::gravity(ConstVectorRef q, VectorRef gravity) const {
  checkJointVector(q, "q");
  checkOutputSize(*this, gravity.size(), "gravity vector");
  SerialChainData& data = threadWorkspace(*this);
  computeChainMotion(*this, data, q, q, false);
  accumulateComposites(data, dof(), false);
  fillGravity(*this, data, gravity);
}

void SerialChainDynamics::friction(ConstVectorRef qd, VectorRef friction) const {
  checkJointVector(qd, "qd");
  checkOutputSize(*this, friction.size(), "friction vector");
  fillFriction(parameters_, qd, friction);
}

void SerialChainDynamics::computeTerms(ConstVectorRef q, ConstVectorRef qd, DynamicsData& data) const {
  checkJointVector(q, "q");
  checkJointVector(qd, "qd");
  checkData(*this, data);
  computeMassCoriolisGravity(*this, threadWorkspace(*this), q, qd, data.mass, data.coriolis, data.gravity);
  fillFriction(parameters_, qd, data.friction);
  data.bias.noalias() = data.coriolis * qd;
  data.bias += data.gravity;
  data.bias += data.friction;
}

void SerialChainDynamics::inverseDynamics(ConstVectorRef q, ConstVectorRef qd, ConstVectorRef qdd, DynamicsData& data,
                                          VectorRef torque) const {
  (void)data;  // the RNEA needs none of M, N, G
  checkJointVector(q, "q");
  checkJointVector(qd, "qd");
  checkJointVector(qdd, "qdd");
  checkOutputSize(*this, torque.size(), "torque");
  computeInverseDynamicsRnea(*this, threadWorkspace(*this), q, qd, qdd, torque);
}

void SerialChainDynamics::referenceTorque(ConstVectorRef q, ConstVectorRef qd, ConstVectorRef qdr, ConstVectorRef qddr,
                                          DynamicsData& data, VectorRef torque) const {
  (void)data;  // the recursion needs none of M, N, G
  checkJointVector(q, "q");
  checkJointVector(qd, "qd");
  checkJointVector(qdr, "reference velocity");
  checkJointVector(qddr, "reference acceleration");
  checkOutputSize(*this, torque.size(), "torque");
  computeReferenceTorque(*this, threadWorkspace(*this), q, qd, qdr, qddr, torque);
}

void SerialChainDynamics::forwardDynamics(ConstVectorRef q, ConstVectorRef qd, ConstVectorRef torque,
                                          DynamicsData& data) const {
  checkJointVector(q, "q");
  checkJointVector(qd, "qd");
  checkJointVector(torque, "torque");
  checkData(*this, data);
  // The articulated-body algorithm in the base frame: O(n), and neither M nor the matrix N, which the plant never
  // needs. It measured faster than M (CRBA) + bias (RNEA at q̈ = 0) + Cholesky on every chain of 2–7 joints, and than
  // the ABA or M + bias + Cholesky in joint frames, where the articulated inertias need a full 6×6 transform per
  // joint (docs/serial_chains.md, "Speed").
  if (!computeForwardDynamicsAba(*this, threadWorkspace(*this), q, qd, torque, data.acceleration))
    throw InputError(name_ + ": the mass matrix is not positive definite at this q");
}

double SerialChainDynamics::potentialEnergy(ConstVectorRef q) const {
  checkJointVector(q, "q");
  SerialChainData& data = threadWorkspace(*this);
  computeChainMotion(*this, data, q, q, false);
  // U = −Σ m_i gᵀ c_i, zero at the base origin; then G = ∂U/∂q.
  double energy = 0.0;
  for (int i = 0; i < dof(); ++i) {
    const auto index = static_cast<std::size_t>(i);
    const LinkInertia& link = parameters_.links[index];
    const Eigen::Vector3d centre =
        data.frames.origins[index + 1] + data.frames.rotations[index + 1] * link.centreOfMass;
    energy -= link.mass * activeGravity_.dot(centre);
  }
  return energy;
}

std::unique_ptr<DynamicsModel> SerialChainDynamics::perturbed(const ModelUncertainty& u) const {
  const int n = dof();
  const double viscousScale = 1.0 + u.viscousPercent / 100.0;
  const double coulombScale = 1.0 + u.coulombPercent / 100.0;
  validateUncertainty(u, n);
  SerialChainInertialParameters p = parameters_;
  for (int i = 0; i < n; ++i) {
    const auto index = static_cast<std::size_t>(i);
    const double scale = linkMassScale(u, i);
    // thesis C1: each link's inertia scales with its mass (the centre of mass stays).
    p.links[index].mass *= scale;
    p.links[index].inertia *= scale;
  }
  p.viscous *= viscousScale;
  p.coulomb *= coulombScale;
  if (u.payloadMass > 0.0) {
    LinkInertia payload;
    payload.mass = u.payloadMass;  // a point mass at the origin of the last DH frame (the end effector)
    p.links.back() = combineInertias(p.links.back(), payload);
  }
  return std::make_unique<SerialChainDynamics>(name_, chain_, std::move(p), gravityOn_);
}

std::vector<double> SerialChainDynamics::linkLengths() const {
  std::vector<double> lengths;
  for (const DhJoint& joint : chain_.joints()) {
    if (joint.type != JointType::revolute || joint.alpha != 0.0 || joint.dOffset != 0.0) return {};
    lengths.push_back(joint.a);
  }
  return lengths;
}

void computeMassMatrix(const SerialChainDynamics& model, SerialChainData& data, ConstVectorRef q, MatrixRef mass) {
  computeChainMotion(model, data, q, q, false);
  accumulateComposites(data, model.dof(), false);
  fillMassMatrix(model, data, mass);
}

void computeMassCoriolisGravity(const SerialChainDynamics& model, SerialChainData& data, ConstVectorRef q,
                                ConstVectorRef qd, MatrixRef mass, MatrixRef coriolis, VectorRef gravity) {
  computeChainMotion(model, data, q, qd, true);
  accumulateComposites(data, model.dof(), true);
  fillMassMatrix(model, data, mass);
  fillCoriolis(model, data, coriolis);
  fillGravity(model, data, gravity);
}

void computeJointFrameMotion(const SerialChainDynamics& model, SerialChainData& data, ConstVectorRef q,
                             ConstVectorRef qd) {
  const KinematicChain& chain = model.chain();
  const int n = chain.dof();
  const auto count = static_cast<std::size_t>(n);
  SerialChainData::JointFrames& frames = data.jointFrames;
  SerialChainData::JointFrames::Key& key = frames.key;
  updateJointTransforms(model, data, q);
  const bool sameQd = sameBitsElseStore(key.qd.data(), qd.data(), count);
  if (key.velocity && sameQd) return;
  // v_j = ^jX_{j−1} v_{j−1} + S_j q̇_j.
  Spatial velocity;
  for (int j = 0; j < n; ++j) {
    const auto index = static_cast<std::size_t>(j);
    velocity = motionToChild(frames.transforms[index], velocity);
    axisComponent(velocity, revolute(chain.joint(j))) += qd[j];
    frames.velocities[index] = velocity;
  }
  key.velocity = true;
}

void computeInverseDynamicsRnea(const SerialChainDynamics& model, SerialChainData& data, ConstVectorRef q,
                                ConstVectorRef qd, ConstVectorRef qdd, VectorRef torque) {
  computeJointFrameMotion(model, data, q, qd);
  jointFrameNewtonEuler(model, data, qd, qdd.data(), torque.data());
}

void computeReferenceTorque(const SerialChainDynamics& model, SerialChainData& data, ConstVectorRef q,
                            ConstVectorRef qd, ConstVectorRef qdr, ConstVectorRef qddr, VectorRef torque) {
  const int n = model.dof();
  const KinematicChain& chain = model.chain();
  computeJointFrameMotion(model, data, q, qd);  // v_j, the actual velocity
  // N q̇_r = Σ_i J_iᵀ (Y_i J̇_i q̇_r + B_i J_i q̇_r) (Echeandia & Wensing 2021; thesis E1), with J_i q̇_r = w_i the
  // reference velocity of body i and J̇_i q̇_r = Σ_{k ≤ i} Ṡ_k q̇_r,k, Ṡ_k = v_k × S_k. Body i then carries
  // f_i = Y_i a_i + B_i w_i, a_i = J_i q̈_r + J̇_i q̇_r − [0; g] (G as for the RNEA), and
  // B_i w = ½ (v ×* Y w − Y (v × w) + w ×* Y v). With w = v this is the RNEA's f_i (B_i v = v ×* Y v). Every term
  // is a spatial vector, so the recursion runs in the joint frames as the RNEA does.
  SerialChainData::JointFrames& frames = data.jointFrames;
  const std::vector<JointFrameInertia>& inertias = model.jointFrameInertias();
  Spatial referenceVelocity, referenceAcceleration;
  referenceAcceleration.linear = -model.activeGravity();
  for (int j = 0; j < n; ++j) {
    const auto index = static_cast<std::size_t>(j);
    const bool isRevolute = revolute(chain.joint(j));
    const JointTransform& t = frames.transforms[index];
    const Spatial& velocity = frames.velocities[index];
    const JointFrameInertia& inertia = inertias[index];
    referenceVelocity = motionToChild(t, referenceVelocity);
    axisComponent(referenceVelocity, isRevolute) += qdr[j];
    referenceAcceleration = motionToChild(t, referenceAcceleration) + crossAxis(velocity, isRevolute, qdr[j]);
    axisComponent(referenceAcceleration, isRevolute) += qddr[j];
    const Spatial coriolis = forceCross(velocity, inertiaTimes(inertia, referenceVelocity)) -
                             inertiaTimes(inertia, motionCross(velocity, referenceVelocity)) +
                             forceCross(referenceVelocity, inertiaTimes(inertia, velocity));
    const Spatial inertial = inertiaTimes(inertia, referenceAcceleration);
    frames.forces[index] = {inertial.angular + 0.5 * coriolis.angular, inertial.linear + 0.5 * coriolis.linear};
  }
  const SerialChainInertialParameters& p = model.parameters();
  for (int j = n - 1; j >= 0; --j) {
    const auto index = static_cast<std::size_t>(j);
    torque[j] = axisComponent(frames.forces[index], revolute(chain.joint(j)));
    if (p.armature.size() > 0) torque[j] += p.armature[j] * qddr[j];  // the armature's M_jj q̈_r,j
    torque[j] += jointFriction(p, j, qd[j]);                             // F(q̇) at the actual rate (2.53)
    if (j > 0) frames.forces[index - 1] += forceToParent(frames.transforms[index], frames.forces[index]);
  }
}

bool computeForwardDynamicsAba(const SerialChainDynamics& model, SerialChainData& data, ConstVectorRef q,
                               ConstVectorRef qd, ConstVectorRef torque, VectorRef acceleration) {
  // Featherstone's articulated-body algorithm (RBDA §7.3) with every quantity in the base frame, so no spatial
  // transforms between bodies: IA_j, pA_j the articulated inertia and bias force of bodies j..n−1 with joint j free.
  const int n = model.dof();
  computeChainMotion(model, data, q, qd, true);
  const SerialChainInertialParameters& p = model.parameters();
  std::vector<SpatialMatrix>& articulated = data.compositeInertias;  // IA_j
  std::vector<SpatialVector>& bias = data.forces;                    // pA_j
  std::vector<SpatialVector>& projected = data.compositeAxes;        // U_j = IA_j S_j
  std::vector<SpatialVector>& velocityProduct = data.accelerations;  // c_j = Ṡ_j q̇_j
  double* pivot = data.factorStorage.data();                         // D_j, then u_j (n + n of n² entries)
  double* reduced = pivot + n;
  for (int j = 0; j < n; ++j) {
    const auto index = static_cast<std::size_t>(j);
    articulated[index] = data.inertias[index];
    const SpatialVector momentum = data.inertias[index] * data.velocities[index];
    bias[index] = forceCrossProduct(data.velocities[index], momentum);  // v ×* Y v
    velocityProduct[index] = data.axisRates[index] * qd[j];
  }
  for (int j = n - 1; j >= 0; --j) {
    const auto index = static_cast<std::size_t>(j);
    projected[index].noalias() = articulated[index] * data.axes[index];
    pivot[j] = data.axes[index].dot(projected[index]) + (p.armature.size() > 0 ? p.armature[j] : 0.0);
    // D_j is the Schur complement of M's trailing block: positive exactly when M is positive definite.
    if (!(pivot[j] > 0.0)) return false;
    reduced[j] = torque[j] - jointFriction(p, j, qd[j]) - data.axes[index].dot(bias[index]);
    if (j == 0) break;
    // Ia = IA − U Uᵀ / D, pa = pA + Ia c + U u / D, handed to the parent body.
    SpatialMatrix handed = articulated[index];
    handed.noalias() -= (projected[index] / pivot[j]) * projected[index].transpose();
    articulated[index - 1] += handed;
    bias[index - 1] += bias[index];
    bias[index - 1].noalias() += handed * velocityProduct[index];
    bias[index - 1] += projected[index] * (reduced[j] / pivot[j]);
  }
  SpatialVector bodyAcceleration = SpatialVector::Zero();
  bodyAcceleration.tail<3>() = -model.activeGravity();  // gravity as the base accelerating by −g
  for (int j = 0; j < n; ++j) {
    const auto index = static_cast<std::size_t>(j);
    bodyAcceleration += velocityProduct[index];
    acceleration[j] = (reduced[j] - projected[index].dot(bodyAcceleration)) / pivot[j];
    bodyAcceleration += data.axes[index] * acceleration[j];
  }
  return true;
}

void computeJointFrameMassMatrix(const SerialChainDynamics& model, SerialChainData& data, ConstVectorRef q,
                                 ConstVectorRef qd, MatrixRef mass) {
  const int n = model.dof();
  const KinematicChain& chain = model.chain();
  computeJointFrameMotion(model, data, q, qd);
  SerialChainData::JointFrames& frames = data.jointFrames;
  const std::vector<JointFrameInertia>& inertias = model.jointFrameInertias();
  const Vector& armature = model.parameters().armature;
  for (int j = 0; j < n; ++j) {
    const auto index = static_cast<std::size_t>(j);
    frames.compositeMass[index] = inertias[index].mass;
    frames.compositeMoment[index] = inertias[index].firstMoment;
    frames.compositeRotational[index] = inertias[index].rotational;
  }
  for (int j = n - 1; j >= 0; --j) {
    const auto index = static_cast<std::size_t>(j);
    const bool isRevolute = revolute(chain.joint(j));
    const double m = frames.compositeMass[index];
    const Eigen::Vector3d& h = frames.compositeMoment[index];
    // F = Yc_j S_j: [Ī e_z; −h × e_z] (revolute), [h × e_z; m e_z] (prismatic); then M_ij = S_iᵀ ^iX_j* F.
    Spatial force;
    if (isRevolute) {
      force.angular = frames.compositeRotational[index].col(2);
      force.linear = crossZ(h, -1.0);
    } else {
      force.angular = crossZ(h, 1.0);
      force.linear = Eigen::Vector3d(0.0, 0.0, m);
    }
    mass(j, j) = axisComponent(force, isRevolute) + (armature.size() > 0 ? armature[j] : 0.0);
    for (int i = j - 1; i >= 0; --i) {
      force = forceToParent(frames.transforms[static_cast<std::size_t>(i) + 1], force);
      mass(i, j) = mass(j, i) = axisComponent(force, revolute(chain.joint(i)));
    }
    if (j == 0) break;
    // The composite moved into J_{j−1} as a rigid body: h' = E h + m p, Ī' = E Ī Eᵀ + (m|p|² + 2 p·E h) 1 − m p pᵀ
    // − p (E h)ᵀ − (E h) pᵀ (the parallel-axis theorem from J_j's origin to J_{j−1}'s).
    const JointTransform& t = frames.transforms[index];
    const Eigen::Matrix3d rotation = rotationMatrix(t);
    const Eigen::Vector3d& p = t.translation;
    const Eigen::Vector3d rotatedMoment = rotateToParent(t, h);
    Eigen::Matrix3d rotational = rotation * frames.compositeRotational[index] * rotation.transpose();
    rotational.diagonal().array() += m * p.squaredNorm() + 2.0 * p.dot(rotatedMoment);
    rotational.noalias() -= (m * p + rotatedMoment) * p.transpose();
    rotational.noalias() -= p * rotatedMoment.transpose();
    frames.compositeMass[index - 1] += m;
    frames.compositeMoment[index - 1] += rotatedMoment + m * p;
    frames.compositeRotational[index - 1] += rotational;
  }
}

void computeMassMatrixAndBias(const SerialChainDynamics& model, SerialChainData& data, ConstVectorRef q,
                              ConstVectorRef qd, MatrixRef mass, VectorRef bias) {
  // M by the CRBA (base frame) and the bias by the joint-frame RNEA at q̈ = 0: the alternative to the ABA that
  // forwardDynamics was measured against.
  computeMassMatrix(model, data, q, mass);
  computeJointFrameMotion(model, data, q, qd);
  jointFrameNewtonEuler(model, data, qd, nullptr, bias.data());
}

void computeInverseDynamicsDerivatives(const SerialChainDynamics& model, SerialChainData& data, ConstVectorRef q,
                                       ConstVectorRef qd, ConstVectorRef qdd, MatrixRef byPosition,
                                       MatrixRef byVelocity) {
  const int n = model.dof();
  const KinematicChain& chain = model.chain();
  computeJointFrameMotion(model, data, q, qd);
  const bool wantPosition = byPosition.size() > 0, wantVelocity = byVelocity.size() > 0;
  // The primal pass at q̈ (a_j and the transmitted forces F_j) is needed by ∂/∂q only.
  if (wantPosition) jointFrameNewtonEuler(model, data, qd, qdd.data(), nullptr);
  SerialChainData::JointFrames& frames = data.jointFrames;
  const std::vector<JointFrameInertia>& inertias = model.jointFrameInertias();
  std::vector<Spatial>& tangentForces = frames.tangentForces;
  enum class Direction { position, velocity };
  // One tangent recursion: d(·) = ∂(·)/∂x_k for x = q or q̇, into column k of `out`. Bodies before k do not move
  // with x_k. At body k (RBDA §5.3, ∂ ^kX_{k−1}/∂q_k = −S_k × ^kX_{k−1}):
  //   ∂/∂q_k: dv_k = −S_k × v_k, da_k = −S_k × (a_k − v_k × S_k q̇_k) + dv_k × S_k q̇_k;
  //   ∂/∂q̇_k: dv_k = S_k, da_k = v_k × S_k;
  // beyond k, dv_j = ^jX_{j−1} dv_{j−1}, da_j = ^jX_{j−1} da_{j−1} + dv_j × S_j q̇_j; each body's
  // df_j = Y_j da_j + dv_j ×* Y_j v_j + v_j ×* Y_j dv_j. Backward, dF_{j−1} = ^{j−1}X_j* dF_j + df_{j−1}, and for
  // ∂/∂q_k the transform of F_k itself changes: dF_{k−1} gains ^{k−1}X_k* (S_k ×* F_k). dτ_j = S_jᵀ dF_j.
  auto tangent = [&](Direction direction, int k, MatrixRef out) {
    Spatial velocity, accel;
    for (int j = k; j < n; ++j) {
      const auto index = static_cast<std::size_t>(j);
      const bool isRevolute = revolute(chain.joint(j));
      const Spatial& v = frames.velocities[index];
      if (j == k) {
        if (direction == Direction::position) {
          velocity = crossAxis(v, isRevolute, 1.0);
          accel = crossAxis(frames.accelerations[index] - crossAxis(v, isRevolute, qd[j]), isRevolute, 1.0) +
                  crossAxis(velocity, isRevolute, qd[j]);
        } else {
          axisComponent(velocity, isRevolute) = 1.0;
          accel = crossAxis(v, isRevolute, 1.0);
        }
      } else {
        const JointTransform& t = frames.transforms[index];
        velocity = motionToChild(t, velocity);
        accel = motionToChild(t, accel) + crossAxis(velocity, isRevolute, qd[j]);
      }
      tangentForces[index] = inertiaTimes(inertias[index], accel) +
                             forceCross(velocity, inertiaTimes(inertias[index], v)) +
                             forceCross(v, inertiaTimes(inertias[index], velocity));
    }
    Spatial carried;
    for (int j = n - 1; j >= 0; --j) {
      const auto index = static_cast<std::size_t>(j);
      if (j + 1 < n) {
        if (direction == Direction::position && j + 1 == k)
          carried += axisCrossForce(revolute(chain.joint(k)), frames.forces[index + 1]);
        carried = forceToParent(frames.transforms[index + 1], carried);
      }
      if (j >= k) carried += tangentForces[index];
      out(j, k) = axisComponent(carried, revolute(chain.joint(j)));
    }
  };
  const SerialChainInertialParameters& p = model.parameters();
  for (int k = 0; k < n; ++k) {
    if (wantPosition) tangent(Direction::position, k, byPosition);
    if (wantVelocity) {
      tangent(Direction::velocity, k, byVelocity);
      if (p.viscous.size() > 0) byVelocity(k, k) += p.viscous[k];
    }
  }
}

bool computeForwardDynamicsDerivatives(const SerialChainDynamics& model, SerialChainData& data, ConstVectorRef q,
                                       ConstVectorRef qd, ConstVectorRef torque, MatrixRef massFactor,
                                       VectorRef acceleration, MatrixRef byPosition, MatrixRef byVelocity) {
  const int n = model.dof();
  // One base-frame pass (frames, S_j, Y_j, v_j, Ṡ_j) and its composites Yc_j, Yc_j S_j, Bc_j serve M, the bias, q̈
  // and both derivatives; no tangent recursion.
  computeChainMotion(model, data, q, qd, true);
  accumulateComposites(data, n, false);
  // Bc_j = Σ_{i ≥ j} B_i, B = ½ (v×* Y − Y v× + (Y v)⊼) as accumulateComposites forms it, but from its blocks:
  // with Y = [[Ī, (mc)×], [−(mc)×, m 1]] about the base origin, v = [ω; u] and Y v = [n; f], the right half of B
  // vanishes (ω×(mc)× − (mc)×ω× = (ω × mc)× cancels m u× − f×) and
  //   2B = [[ω×Ī − Īω× − (mc uᵀ + u mcᵀ − 2 (u·mc) 1) − n×, 0], [−2 (ω × mc + m u)×, 0]],
  // a quarter of the two 6×6 products (the same matrix up to rounding: 2N + V against the terms, tests/dynamics).
  for (int j = n - 1; j >= 0; --j) {
    const auto index = static_cast<std::size_t>(j);
    const SpatialMatrix& inertia = data.inertias[index];
    const Eigen::Matrix3d rotational = inertia.topLeftCorner<3, 3>();
    const double mass = inertia(5, 5);
    const Eigen::Vector3d moment(inertia(2, 4), inertia(0, 5), inertia(1, 3));  // m c, from (mc)×
    const Eigen::Vector3d angular = data.velocities[index].head<3>(), linear = data.velocities[index].tail<3>();
    const Eigen::Vector3d angularMomentum = rotational * angular + moment.cross(linear);
    const Eigen::Matrix3d spin = skew(angular);
    Eigen::Matrix3d top = spin * rotational - rotational * spin - skew(angularMomentum);
    top.noalias() -= moment * linear.transpose() + linear * moment.transpose();
    top.diagonal().array() += 2.0 * linear.dot(moment);
    SpatialMatrix& composite = data.compositeCoriolis[index];
    composite.leftCols<3>() << 0.5 * top, skew(-(angular.cross(moment) + mass * linear));
    composite.rightCols<3>().setZero();
    if (j + 1 < n) composite.leftCols<3>() += data.compositeCoriolis[index + 1].leftCols<3>();
  }
  fillMassMatrix(model, data, massFactor);
  const SerialChainInertialParameters& p = model.parameters();
  const Eigen::Vector3d& g = model.activeGravity();
  std::vector<SpatialVector>& transposedCoriolisAxes = data.accelerations;  // Bc_jᵀ S_j
  for (int j = 0; j < n; ++j) {
    const auto index = static_cast<std::size_t>(j);
    transposedCoriolisAxes[index].head<3>().noalias() =
        data.compositeCoriolis[index].leftCols<3>().transpose() * data.axes[index];
    transposedCoriolisAxes[index].tail<3>().setZero();  // Bc's right half is zero (above)
  }
  // ∂τ/∂q̇ = 2N + V, N_ik = S_iᵀ (Yc_m Ṡ_k + Bc_m S_k), m = max(i, k) (fillCoriolis), and the bias
  // h = N q̇ + G + F, G_i = −(Yc_i S_i)ᵀ [0; g]; acceleration holds τ − h until the solve.
  for (int i = 0; i < n; ++i)
    acceleration[i] = torque[i] + data.compositeAxes[static_cast<std::size_t>(i)].tail<3>().dot(g) -
                      jointFriction(p, i, qd[i]);
  for (int k = 0; k < n; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    const SpatialVector& axis = data.axes[kk];
    const SpatialVector& rate = data.axisRates[kk];
    SpatialVector upper;
    upper.noalias() = data.compositeInertias[kk] * rate;
    upper.noalias() += data.compositeCoriolis[kk].leftCols<3>() * axis.head<3>();
    for (int i = 0; i < n; ++i) {
      const auto ii = static_cast<std::size_t>(i);
      const double coriolis = i <= k ? data.axes[ii].dot(upper)
                                     : data.compositeAxes[ii].dot(rate) +
                                           transposedCoriolisAxes[ii].head<3>().dot(axis.head<3>());
      acceleration[i] -= coriolis * qd[k];
      byVelocity(i, k) = 2.0 * coriolis;
    }
    if (p.viscous.size() > 0) byVelocity(k, k) += p.viscous[k];
  }
  // q̈ = M⁻¹ (τ − h); M's factor stays in massFactor's lower triangle for the caller.
  if (!choleskyInPlace(massFactor)) return false;
  choleskySolveInPlace(massFactor, acceleration);
  // ∂τ/∂q at this q̈, on the same pass. Derivation (base frame; every quantity of a body j ≥ k turns with joint k:
  // ∂S_j/∂q_k = S_k × S_j, ∂Y_j/∂q_k = S_k ×* Y_j − Y_j S_k×): with u_k = v_{k−1} × S_k (= Ṡ_k) and
  // c_k = a_{k−1} × S_k + v_{k−1} × u_k, ∂v_j/∂q_k = S_k × v_j + u_k and ∂a_j/∂q_k = S_k × a_j + c_k + u_k × v_j,
  // so ∂f_j/∂q_k = S_k ×* f_j + Y_j c_k + 2 B_j u_k (B_j the Christoffel body term of accumulateComposites). In
  // τ_i = S_iᵀ F_i, F_i = Σ_{j ≥ i} f_j, the S_k ×* F_i part cancels ∂S_i/∂q_k for i ≥ k (turning the subtree
  // rigidly changes no torque inside it): ∂τ_i/∂q_k = (Yc_i S_i)ᵀ c_k + 2 (Bc_iᵀ S_i)ᵀ u_k. For i < k, S_i does
  // not move: ∂τ_i/∂q_k = S_iᵀ (S_k ×* F_k + Yc_k c_k + 2 Bc_k u_k). The same steps for q̇_k give the 2N above.
  // (The structure of Carpentier & Mansard, "Analytical derivatives of rigid body dynamics algorithms", RSS 2018:
  // O(n) 6-vector work per joint and dot products per pair, where the tangent recursions cost a pass per column.)
  // The accelerations a_j = a_{j−1} + S_j q̈_j + Ṡ_j q̇_j (a_{−1} = [0; −g]) and f_j = Y_j a_j + v_j ×* Y_j v_j of
  // the RNEA at q̈ go along, F_j = Σ_{i ≥ j} f_i on the way back.
  std::vector<SpatialVector>& subtreeForces = data.forces;       // f_j, then F_j
  std::vector<SpatialVector>& upperColumns = data.upperColumns;  // Yc_k c_k + 2 Bc_k u_k, then + S_k ×* F_k
  SpatialVector parentVelocity = SpatialVector::Zero(), parentAcceleration = SpatialVector::Zero();
  parentAcceleration.tail<3>() = -g;
  for (int k = 0; k < n; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    const SpatialVector& axis = data.axes[kk];
    const SpatialVector& rate = data.axisRates[kk];
    const SpatialVector& velocity = data.velocities[kk];
    const SpatialVector correction =
        motionCrossProduct(parentAcceleration, axis) + motionCrossProduct(parentVelocity, rate);  // c_k
    for (int i = k; i < n; ++i) {
      const auto ii = static_cast<std::size_t>(i);
      byPosition(i, k) = data.compositeAxes[ii].dot(correction) +
                         2.0 * transposedCoriolisAxes[ii].head<3>().dot(rate.head<3>());
    }
    upperColumns[kk].noalias() = data.compositeInertias[kk] * correction;
    upperColumns[kk].noalias() += data.compositeCoriolis[kk].leftCols<3>() * (2.0 * rate.head<3>());
    parentAcceleration += axis * acceleration[k] + rate * qd[k];  // a_k
    const SpatialVector momentum = data.inertias[kk] * velocity;
    subtreeForces[kk].noalias() = data.inertias[kk] * parentAcceleration;
    subtreeForces[kk] += forceCrossProduct(velocity, momentum);
    parentVelocity = velocity;
  }
  for (int k = n - 1; k >= 1; --k) {
    const auto kk = static_cast<std::size_t>(k);
    if (k + 1 < n) subtreeForces[kk] += subtreeForces[kk + 1];
    const SpatialVector upper = upperColumns[kk] + forceCrossProduct(data.axes[kk], subtreeForces[kk]);
    for (int i = 0; i < k; ++i) byPosition(i, k) = data.axes[static_cast<std::size_t>(i)].dot(upper);
  }
  return true;
}

}  // namespace armlab

namespace armlab {

namespace {

// Φ(u) with Y(π) u = Φ(u) π for a body inertia in its own frame, u = [ω; v] at the frame origin:
// Y u = [I_O ω + h × v; m v − h × ω] with h = m c (Featherstone's spatial inertia about the origin).
Eigen::Matrix<double, 6, kLinkParameterCount> parameterMap(const SpatialVector& u) {
  const Eigen::Vector3d w = u.head<3>(), v = u.tail<3>();
  Eigen::Matrix<double, 6, kLinkParameterCount> map = Eigen::Matrix<double, 6, kLinkParameterCount>::Zero();
  map.block<3, 1>(3, 0) = v;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(k);
    map.block<3, 1>(0, 1 + k) = e.cross(v);
    map.block<3, 1>(3, 1 + k) = w.cross(e);
  }
  map(0, 4) = w.x();                    // I_xx
  map(0, 5) = w.y(), map(1, 5) = w.x(); // I_xy
  map(0, 6) = w.z(), map(2, 6) = w.x(); // I_xz
  map(1, 7) = w.y();                    // I_yy
  map(1, 8) = w.z(), map(2, 8) = w.y(); // I_yz
  map(2, 9) = w.z();                    // I_zz
  return map;
}

}  // namespace

Vector linkParameterVector(const SerialChainDynamics& model) {
  const int n = model.dof();
  Vector parameters(kLinkParameterCount * n);
  for (int i = 0; i < n; ++i) {
    const LinkInertia& link = model.parameters().links[static_cast<std::size_t>(i)];
    const Eigen::Vector3d& c = link.centreOfMass;
    // Parallel axis: the inertia about the frame origin.
    const Eigen::Matrix3d about = link.inertia + link.mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
    parameters.segment<kLinkParameterCount>(kLinkParameterCount * i) << link.mass, link.mass * c.x(), link.mass * c.y(),
        link.mass * c.z(), about(0, 0), about(0, 1), about(0, 2), about(1, 1), about(1, 2), about(2, 2);
  }
  return parameters;
}

void computeRegressor(const SerialChainDynamics& model, SerialChainData& data, ConstVectorRef q, ConstVectorRef qd,
                      ConstVectorRef qdr, ConstVectorRef qddr, MatrixRef regressor) {
  const int n = model.dof();
  computeChainMotion(model, data, q, qd, true);  // S_j, v_j, Ṡ_j = v_j × S_j (actual velocity)
  SpatialVector referenceVelocity = SpatialVector::Zero();
  SpatialVector referenceAcceleration = SpatialVector::Zero();
  referenceAcceleration.tail<3>() = -model.activeGravity();  // G = −Σ J_iᵀ Y_i [0; g]
  regressor.setZero();
  for (int i = 0; i < n; ++i) {
    const auto index = static_cast<std::size_t>(i);
    referenceVelocity += data.axes[index] * qdr[i];
    referenceAcceleration += data.axes[index] * qddr[i] + data.axisRates[index] * qdr[i];
    // Into body i's frame (DH frame i): ω_b = Rᵀ ω, v_b = Rᵀ (v_O + ω × p) for a motion vector about the base origin.
    const Eigen::Matrix3d& r = data.frames.rotations[index + 1];
    const Eigen::Vector3d& p = data.frames.origins[index + 1];
    auto toBody = [&](const SpatialVector& u) {
      SpatialVector body;
      body.head<3>() = r.transpose() * u.head<3>();
      body.tail<3>() = r.transpose() * (u.tail<3>() + u.head<3>().cross(p));
      return body;
    };
    const SpatialVector v = toBody(data.velocities[index]);
    const SpatialVector w = toBody(referenceVelocity);
    const SpatialVector a = toBody(referenceAcceleration);
    // f_i = Y_i a_i + B_i w_i, B_i w = ½ (v ×* Y w − Y (v × w) + w ×* Y v) (Echeandia & Wensing 2021), per unit π.
    Eigen::Matrix<double, 6, kLinkParameterCount> force = parameterMap(a);
    const Eigen::Matrix<double, 6, kLinkParameterCount> mapW = parameterMap(w), mapV = parameterMap(v);
    const SpatialVector vCrossW = motionCrossProduct(v, w);
    Eigen::Matrix<double, 6, kLinkParameterCount> coriolis = parameterMap(vCrossW);
    coriolis *= -1.0;
    for (int k = 0; k < kLinkParameterCount; ++k)
      coriolis.col(k) += forceCrossProduct(v, mapW.col(k)) + forceCrossProduct(w, mapV.col(k));
    force += 0.5 * coriolis;
    // Back to the base frame (force about the base origin), then onto the joints that move body i.
    for (int k = 0; k < kLinkParameterCount; ++k) {
      SpatialVector base;
      base.tail<3>() = r * force.col(k).tail<3>();
      base.head<3>() = r * force.col(k).head<3>() + p.cross(base.tail<3>());
      for (int j = 0; j <= i; ++j) regressor(j, kLinkParameterCount * i + k) = data.axes[static_cast<std::size_t>(j)].dot(base);
    }
  }
}

}  // namespace armlab
