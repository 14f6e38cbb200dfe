#include "armlab/control/classical_controllers.hpp"

#include <cmath>

#include "armlab/model/two_link_arm.hpp"
#include "armlab/util/error.hpp"

namespace armlab {

namespace {
constexpr double kLargeGain = 1e6;

std::vector<std::string> perJointNames(const std::string& prefix, int dof, const std::string& unit) {
  std::vector<std::string> names;
  for (int j = 0; j < dof; ++j) names.push_back(prefix + std::to_string(j + 1) + " [" + unit + "]");
  return names;
}
}  // namespace

// ---------------------------------------------------------------------------------------------------- PID (2.34)
PidController::PidController(int dof) : Controller(dof), integral_(Vector::Zero(dof)) {
  kp_ = parameters_.addPerJoint("kp", dof, "N·m/rad", 400.0, 0.0, kLargeGain, "proportional gain, eq. (2.34)");
  kd_ = parameters_.addPerJoint("kd", dof, "N·m·s/rad", 60.0, 0.0, kLargeGain, "derivative gain, eq. (2.34)");
  ki_ = parameters_.addPerJoint("ki", dof, "N·m/(rad·s)", 200.0, 0.0, kLargeGain, "integral gain, eq. (2.34)");
}

void PidController::compute(const ControlInput& in, VectorRef torque, VectorRef stateDerivative) {
  for (int j = 0; j < dof_; ++j) {
    // thesis E3: e = q_d − q, so positive gains give negative feedback.
    const double e = in.desired.position[j] - in.position[j];
    const double de = in.desired.velocity[j] - in.velocity[j];
    integral_[j] = in.state[j];
    torque[j] = parameters_.value(kp_ + j) * e + parameters_.value(kd_ + j) * de +
                parameters_.value(ki_ + j) * in.state[j];
    stateDerivative[j] = e;
  }
}

std::vector<std::string> PidController::internalNames() const { return perJointNames("integral_e", dof_, "rad·s"); }
void PidController::internals(VectorRef values) const { values = integral_; }

// ------------------------------------------------------------------------------------------ CTC (2.35)–(2.45)
ComputedTorqueController::ComputedTorqueController(int dof) : Controller(dof), servo_(dof) {
  kp_ = parameters_.addPerJoint("kp", dof, "1/s²", 25.0, 0.0, kLargeGain, "position gain, eq. (2.39); C3");
  kd_ = parameters_.addPerJoint("kd", dof, "1/s", 10.0, 0.0, kLargeGain, "velocity gain, eq. (2.39); 2√kp (2.45)");
}

void ComputedTorqueController::compute(const ControlInput& in, VectorRef torque, VectorRef) {
  auto servo = [&](int j) {
    const double e = in.desired.position[j] - in.position[j];     // (2.37)
    const double de = in.desired.velocity[j] - in.velocity[j];    // (2.38)
    return in.desired.acceleration[j] + parameters_.value(kp_ + j) * e + parameters_.value(kd_ + j) * de;
  };
  if (nominalTwoLink_ != nullptr) {  // τ' in registers (TwoLinkArm::inverseDynamics by value)
    const double servo0 = servo(0), servo1 = servo(1);
    const TwoLinkArm::JointPair tau = nominalTwoLink_->inverseDynamics(in.position, in.velocity, servo0, servo1);
    torque[0] = tau.first;
    torque[1] = tau.second;
    return;
  }
  for (int j = 0; j < dof_; ++j) servo_[j] = servo(j);
  // (2.35) with τ' of (2.39): M0 τ' + N0 q̇ + G0 + F0 is the nominal inverse dynamics at q̈ = τ' (a chain's RNEA,
  // O(n), builds neither M nor N).
  nominal_->inverseDynamics(in.position, in.velocity, servo_, nominalData_, torque);
}

// ------------------------------------------------------------------------------------------ SMC (2.46)–(2.56)
SlidingModeController::SlidingModeController(int dof, bool saturation)
    : Controller(dof), saturation_(saturation), surface_(Vector::Zero(dof)), referenceVelocity_(dof),
      referenceAcceleration_(dof) {
  c_ = parameters_.addPerJoint("c", dof, "1/s", 5.0, 0.0, kLargeGain, "sliding-surface slope, eq. (2.46); C3");
  k_ = parameters_.addPerJoint("k", dof, "N·m", 55.0, 0.0, kLargeGain, "switching gain, eq. (2.55)–(2.56); C3");
  if (saturation_)
    phi_ = parameters_.addScalar("phi", "rad/s", 0.05, 1e-6, 1e3, "boundary-layer width of sat(s/φ); C3");
}

void SlidingModeController::compute(const ControlInput& in, VectorRef torque, VectorRef) {
  for (int j = 0; j < dof_; ++j) {
    const double c = parameters_.value(c_ + j);
    const double e = in.desired.position[j] - in.position[j];
    const double de = in.desired.velocity[j] - in.velocity[j];
    surface_[j] = c * e + de;                                          // (2.46)
    referenceVelocity_[j] = in.desired.velocity[j] + c * e;            // q̇_r, so s = q̇_r − q̇
    referenceAcceleration_[j] = in.desired.acceleration[j] + c * de;  // q̈_r
  }
  // (2.53): u_eq = M0 q̈_r + N0 q̇_r + G0 + F0. N0 q̇_r needs the Christoffel N (thesis E1), not the matrix: a
  // chain computes it by one recursion. The 2-link arm's closed form takes and returns its values in registers.
  if (nominalTwoLink_ != nullptr) {
    const TwoLinkArm::JointPair tau =
        nominalTwoLink_->referenceTorque(in.position, in.velocity, {referenceVelocity_[0], referenceVelocity_[1]},
                                         {referenceAcceleration_[0], referenceAcceleration_[1]});
    torque[0] = tau.first;
    torque[1] = tau.second;
  } else {
    nominal_->referenceTorque(in.position, in.velocity, referenceVelocity_, referenceAcceleration_, nominalData_,
                              torque);
  }
  for (int j = 0; j < dof_; ++j) {
    const double switching = saturation_ ? saturate(surface_[j] / parameters_.value(phi_)) : signum(surface_[j]);
    torque[j] += parameters_.value(k_ + j) * switching;  // (2.55)
  }
}

std::vector<std::string> SlidingModeController::internalNames() const { return perJointNames("s", dof_, "rad/s"); }

// ------------------------------------------------------------------------------------------- P-SMC (4.1)–(4.4)
ProportionalSlidingModeController::ProportionalSlidingModeController(int dof)
    : Controller(dof), surface_(Vector::Zero(dof)) {
  kp_ = parameters_.addPerJoint("kp", dof, "N·m/rad", 5.0, 0.0, kLargeGain, "proportional gain, eq. (4.4), (4.58)");
  h_ = parameters_.addPerJoint("h", dof, "N·m", 55.0, 0.0, kLargeGain, "robust gain, eq. (4.4), (4.58)");
  c_ = parameters_.addPerJoint("c", dof, "1/s", 5.0, 0.0, kLargeGain, "sliding-surface slope, eq. (4.3), (4.58)");
  phi_ = parameters_.addScalar("phi", "rad/s", 0.05, 0.0, 1e3,
                               "boundary layer of sat(s/φ), §4.6 (C7); 0 gives sign() of (4.4)");
}

void ProportionalSlidingModeController::compute(const ControlInput& in, VectorRef torque, VectorRef) {
  const double phi = parameters_.value(phi_);
  for (int j = 0; j < dof_; ++j) {
    const double e = in.desired.position[j] - in.position[j];  // (4.1)
    const double de = in.desired.velocity[j] - in.velocity[j];  // (4.2)
    surface_[j] = de + parameters_.value(c_ + j) * e;           // (4.3)
    const double switching = phi > 0.0 ? saturate(surface_[j] / phi) : signum(surface_[j]);
    torque[j] = parameters_.value(kp_ + j) * e + parameters_.value(h_ + j) * switching;  // (4.4), C7
  }
}

std::vector<std::string> ProportionalSlidingModeController::internalNames() const {
  return perJointNames("s", dof_, "rad/s");
}

// ---------------------------------------------------------------------------------- Hybrid CTC-SMC (4.74)–(4.79)
HybridCtcSmcController::HybridCtcSmcController(int dof)
    : Controller(dof), delta_(Vector::Zero(dof)), servo_(dof) {
  kp_ = parameters_.addPerJoint("kp", dof, "1/s²", 25.0, 0.0, kLargeGain, "CTC position gain, eq. (4.75), Table 4.1");
  kv_ = parameters_.addPerJoint("kv", dof, "1/s", 250.0, 0.0, kLargeGain, "CTC velocity gain, eq. (4.75), Table 4.1");
  k_ = parameters_.addPerJoint("k", dof, "N·m/rad", 5.0, 0.0, kLargeGain, "robust gain, eq. (4.78), Table 4.1");
  nabla_ = parameters_.addPerJoint("nabla", dof, "s", 1.0, 0.0, 1e3, "δ = e + ∇ė weight, eq. (4.79); C8");
}

void HybridCtcSmcController::compute(const ControlInput& in, VectorRef torque, VectorRef) {
  for (int j = 0; j < dof_; ++j) {
    const double e = in.position[j] - in.desired.position[j];   // (4.67), C8
    const double de = in.velocity[j] - in.desired.velocity[j];
    servo_[j] = in.desired.acceleration[j] - parameters_.value(kp_ + j) * e - parameters_.value(kv_ + j) * de;
    delta_[j] = e + parameters_.value(nabla_ + j) * de;           // (4.79)
  }
  // (4.75): M0(q̈_d − kp e − kv ė) + C0 q̇ + F0 + G0, the nominal inverse dynamics at the servo acceleration (the
  // 2-link arm's with the servo in registers, as CTC).
  if (nominalTwoLink_ != nullptr) {
    const TwoLinkArm::JointPair tau = nominalTwoLink_->inverseDynamics(in.position, in.velocity, servo_[0], servo_[1]);
    torque[0] = tau.first;
    torque[1] = tau.second;
  } else {
    nominal_->inverseDynamics(in.position, in.velocity, servo_, nominalData_, torque);
  }
  for (int j = 0; j < dof_; ++j) torque[j] -= parameters_.value(k_ + j) * delta_[j];  // −kδ (Table 4.1; C8)
}

std::vector<std::string> HybridCtcSmcController::internalNames() const {
  return perJointNames("delta", dof_, "rad");
}

std::string HybridCtcSmcController::note() const {
  return "Table 4.1's printed kp = 25, kv = 250 put an error pole at -0.1 1/s (10 s time constant); "
         "kp = 250, kv = 25 is the likely intended pair (thesis-notes C8).";
}

// ------------------------------------------------------------------------------- Adaptive PD-SMC (ch. 5, E16)
AdaptivePdSmcController::AdaptivePdSmcController(int dof) : Controller(dof), surface_(Vector::Zero(dof)) {
  kp_ = parameters_.addPerJoint("kp", dof, "N·m/rad", 300.0, 0.0, kLargeGain, "PD gain, eq. (5.6), §5.5");
  kd_ = parameters_.addPerJoint("kd", dof, "N·m·s/rad", 60.0, 1e-6, kLargeGain,
                                "PD gain, eq. (5.6), §5.5; Λ = kd⁻¹kp (5.17)");
  learningRate_ = parameters_.addScalar("L", "", 100.0, 0.0, 1e6, "adaptation rate, eq. (5.23), §5.5");
  ks_ = parameters_.addPerJoint("ks", dof, "N·m", 0.0, 0.0, kLargeGain, "optional robust term ks·sat(S/φ); E16");
  phi_ = parameters_.addScalar("phi", "rad/s", 0.02, 1e-6, 1e3, "boundary layer φ, §5.5");
  initialScale_ = parameters_.addScalar("theta0_scale", "", 1.0, 0.0, 10.0,
                                        "general chains: θ̂(0) = this × the nominal model's parameters");
  estimate_.setZero();
}

void AdaptivePdSmcController::reset(const DynamicsModel& nominalModel) {
  Controller::reset(nominalModel);
  chain_ = dynamic_cast<const SerialChainDynamics*>(&nominalModel);
  if (chain_ != nullptr) {
    const int n = chain_->dof();
    chainData_.emplace(chain_->chain());
    chainRegressor_ = Matrix::Zero(n, (kLinkParameterCount + 2) * n);
    chainEstimate_ = Vector::Zero((kLinkParameterCount + 2) * n);
    chainReferenceVelocity_ = Vector::Zero(n);
    chainReferenceAcceleration_ = Vector::Zero(n);
    return;
  }
  const auto* arm = dynamic_cast<const TwoLinkArm*>(&nominalModel);
  require(arm != nullptr && dof_ == 2,
          "adaptive_pdsmc: needs the 2-link arm (2.30) or a general serial chain (its regressor), got '" +
              nominalModel.name() + "'");
  // The regressor needs only g, the known physical constant, not any of the adapted parameters.
  gravity_ = arm->gravityOn() ? arm->lumped().g : 0.0;
}

int AdaptivePdSmcController::stateSize() const {
  return chain_ != nullptr ? (kLinkParameterCount + 2) * dof_ : kParameterCount;
}

void AdaptivePdSmcController::initialState(VectorRef state) const {
  state.setZero();
  if (chain_ != nullptr) {
    const int n = dof_;
    const double scale = parameters_.value(initialScale_);
    const SerialChainInertialParameters& p = chain_->parameters();
    state.head(kLinkParameterCount * n) = scale * linkParameterVector(*chain_);
    if (p.viscous.size() > 0) state.segment(kLinkParameterCount * n, n) = scale * p.viscous;
    if (p.coulomb.size() > 0) state.tail(n) = scale * p.coulomb;
    return;
  }
  // thesis E16: the printed ρ̂(0) = [0.01, 0.01, 0.06, 0.02] padded with zeros.
  state[0] = 0.01;
  state[1] = 0.01;
  state[2] = 0.06;
  state[3] = 0.02;
}

const char* AdaptivePdSmcController::parameterName(int i) {
  static const char* names[kParameterCount] = {"alpha", "beta", "epsilon", "e1", "e2", "v1", "v2", "p1", "p2"};
  return names[i];
}

void AdaptivePdSmcController::regressor(ConstVectorRef q, ConstVectorRef qd, ConstVectorRef qdr,
                                        ConstVectorRef qddr, double g,
                                        Eigen::Ref<Eigen::Matrix<double, 2, kParameterCount>> y) {
  const double c1 = std::cos(q[0]), c2 = std::cos(q[1]), s2 = std::sin(q[1]), c12 = std::cos(q[0] + q[1]);
  const double a1 = qddr[0], a2 = qddr[1], v1 = qdr[0], v2 = qdr[1];
  y.setZero();
  // Columns follow θ = [α β ε e1 e2 v1 v2 p1 p2]: Y θ = M q̈_r + N q̇_r + G + F with the Christoffel N (E1).
  y(0, 0) = a1;
  y(0, 1) = a2;
  y(1, 1) = a1 + a2;
  y(0, 2) = 2.0 * c2 * a1 + c2 * a2 - s2 * qd[1] * v1 - s2 * (qd[0] + qd[1]) * v2;
  y(1, 2) = c2 * a1 + s2 * qd[0] * v1;
  y(0, 3) = g * c12;
  y(1, 3) = g * c12;
  y(0, 4) = g * c1;
  y(0, 5) = qd[0];
  y(1, 6) = qd[1];
  y(0, 7) = signum(qd[0]);
  y(1, 8) = signum(qd[1]);
}

void AdaptivePdSmcController::computeOnChain(const ControlInput& in, VectorRef torque, VectorRef stateDerivative) {
  const int n = dof_;
  for (int j = 0; j < n; ++j) {
    const double lambda = parameters_.value(kp_ + j) / parameters_.value(kd_ + j);  // (5.17)
    const double e = in.desired.position[j] - in.position[j];
    const double de = in.desired.velocity[j] - in.velocity[j];
    chainReferenceVelocity_[j] = in.desired.velocity[j] + lambda * e;  // (5.2)
    chainReferenceAcceleration_[j] = in.desired.acceleration[j] + lambda * de;
    surface_[j] = de + lambda * e;
  }
  const int links = kLinkParameterCount * n;
  computeRegressor(*chain_, *chainData_, in.position, in.velocity, chainReferenceVelocity_,
                   chainReferenceAcceleration_, chainRegressor_.leftCols(links));
  for (int j = 0; j < n; ++j) {
    chainRegressor_(j, links + j) = in.velocity[j];          // v_j q̇_j (C2)
    chainRegressor_(j, links + n + j) = signum(in.velocity[j]);  // p_j sgn q̇_j (C2)
  }
  chainEstimate_ = in.state;
  torque.noalias() = chainRegressor_ * chainEstimate_;
  const Vector& armature = chain_->parameters().armature;  // a motor constant, known: not adapted
  const double phi = parameters_.value(phi_);
  for (int j = 0; j < n; ++j) {
    if (armature.size() > 0) torque[j] += armature[j] * chainReferenceAcceleration_[j];
    torque[j] += parameters_.value(kd_ + j) * surface_[j] + parameters_.value(ks_ + j) * saturate(surface_[j] / phi);
  }
  stateDerivative.noalias() = chainRegressor_.transpose() * surface_;
  stateDerivative *= parameters_.value(learningRate_);
}

void AdaptivePdSmcController::compute(const ControlInput& in, VectorRef torque, VectorRef stateDerivative) {
  if (chain_ != nullptr) {
    computeOnChain(in, torque, stateDerivative);
    return;
  }
  Eigen::Vector2d e, de, qdr, qddr;
  for (int j = 0; j < 2; ++j) {
    const double lambda = parameters_.value(kp_ + j) / parameters_.value(kd_ + j);  // (5.17)
    e[j] = in.desired.position[j] - in.position[j];
    de[j] = in.desired.velocity[j] - in.velocity[j];
    qdr[j] = in.desired.velocity[j] + lambda * e[j];       // (5.2)
    qddr[j] = in.desired.acceleration[j] + lambda * de[j];
    surface_[j] = de[j] + lambda * e[j];                    // S = q̇_r − q̇
  }
  estimate_ = in.state;
  regressor(in.position, in.velocity, qdr, qddr, gravity_, y_);
  const Eigen::Vector2d modelTerm = y_ * estimate_;
  const double phi = parameters_.value(phi_);
  for (int j = 0; j < 2; ++j) {
    // τ = kp e + kd ė + Y θ̂ = kd S + Y θ̂ (5.6, 5.17), plus the optional robust term.
    torque[j] = parameters_.value(kd_ + j) * surface_[j] + modelTerm[j] +
                parameters_.value(ks_ + j) * saturate(surface_[j] / phi);
  }
  // θ̂̇ = L Yᵀ S (the Lyapunov-consistent form of (5.23), E16).
  stateDerivative = parameters_.value(learningRate_) * (y_.transpose() * surface_.head<2>());
}

std::vector<std::string> AdaptivePdSmcController::internalNames() const {
  if (chain_ != nullptr) {
    static const char* names[kLinkParameterCount] = {"m", "mcx", "mcy", "mcz", "Ixx", "Ixy", "Ixz", "Iyy", "Iyz", "Izz"};
    static const char* units[kLinkParameterCount] = {"kg", "kg·m", "kg·m", "kg·m", "kg·m²", "kg·m²", "kg·m²", "kg·m²",
                                                      "kg·m²", "kg·m²"};
    std::vector<std::string> list;
    for (int i = 0; i < dof_; ++i)
      for (int k = 0; k < kLinkParameterCount; ++k)
        list.push_back("theta_hat_" + std::string(names[k]) + std::to_string(i + 1) + " [" + units[k] + "]");
    for (int j = 0; j < dof_; ++j) list.push_back("theta_hat_v" + std::to_string(j + 1) + " [N·m·s/rad]");
    for (int j = 0; j < dof_; ++j) list.push_back("theta_hat_p" + std::to_string(j + 1) + " [N·m]");
    auto surfaces = perJointNames("S", dof_, "rad/s");
    list.insert(list.end(), surfaces.begin(), surfaces.end());
    return list;
  }
  static const char* units[kParameterCount] = {"kg·m²", "kg·m²", "kg·m²", "kg·m", "kg·m",
                                               "N·m·s/rad", "N·m·s/rad", "N·m", "N·m"};
  std::vector<std::string> names;
  for (int i = 0; i < kParameterCount; ++i)
    names.push_back(std::string("theta_hat_") + parameterName(i) + " [" + units[i] + "]");
  auto surfaces = perJointNames("S", 2, "rad/s");
  names.insert(names.end(), surfaces.begin(), surfaces.end());
  return names;
}

void AdaptivePdSmcController::internals(VectorRef values) const {
  if (chain_ != nullptr) {
    values.head(chainEstimate_.size()) = chainEstimate_;
    values.tail(dof_) = surface_;
    return;
  }
  values.head<kParameterCount>() = estimate_;
  values.tail<2>() = surface_.head<2>();
}

std::string AdaptivePdSmcController::note() const {
  return "Consistent Slotine-Li form of chapter 5 (thesis-notes E16): the printed regressor (5.3)-(5.5) is "
         "inconsistent and its literal law reduces to a PID.";
}

}  // namespace armlab
