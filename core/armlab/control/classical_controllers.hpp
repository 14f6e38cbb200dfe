#pragma once
// The joint-space controllers of chapters 2, 4 and 5. Each cites the equations it implements; the error sign of
// each follows its own section of the thesis (stated per class).
#include "armlab/control/controller.hpp"
#include <optional>

#include "armlab/model/serial_chain_dynamics.hpp"

namespace armlab {

/// Independent-joint PID (2.34) with the sign fixed (thesis E3): e = q_d − q, τ = kp e + kd ė + ki ∫e.
/// The thesis gives no gains; the defaults (kp 400, kd 60, ki 200) satisfy the Routh condition kd·kp > m·ki for the
/// largest joint-1 inertia of Table 2.2 (α + 2ε = 37.7 kg·m²). State: ∫e (n).
class PidController final : public Controller {
 public:
  explicit PidController(int dof);
  std::string kind() const override { return "pid"; }
  std::string displayName() const override { return "PID"; }
  std::unique_ptr<Controller> clone() const override { return std::make_unique<PidController>(*this); }
  int stateSize() const override { return dof_; }
  void compute(const ControlInput& input, VectorRef torque, VectorRef stateDerivative) override;
  std::vector<std::string> internalNames() const override;
  void internals(VectorRef values) const override;

 private:
  int kp_, kd_, ki_;
  Vector integral_;
};

/// Computed-torque control (2.35)–(2.45): τ = M0 (q̈_d + kp e + kd ė) + N0 q̇ + G0 + F0, e = q_d − q (2.37);
/// (2.35) read as N(q, q̇)·q̇ (thesis E4). Defaults kp = 25, kd = 2√kp = 10 (C3, 2.45).
class ComputedTorqueController final : public Controller {
 public:
  explicit ComputedTorqueController(int dof);
  std::string kind() const override { return "ctc"; }
  std::string displayName() const override { return "CTC"; }
  std::unique_ptr<Controller> clone() const override { return std::make_unique<ComputedTorqueController>(*this); }
  void compute(const ControlInput& input, VectorRef torque, VectorRef stateDerivative) override;

 private:
  int kp_, kd_;
  RefBoundVector servo_;  // τ' of (2.39), passed to the model's inverse dynamics at every stage
};

/// Sliding-mode control (2.46)–(2.56): s = c e + ė, q̇_r = q̇_d + c e, q̈_r = q̈_d + c ė,
/// u = M0 q̈_r + N0 q̇_r + G0 + F0 + k·sgn(s)  (sign), or k·sat(s/φ) (saturation). Defaults c = 5, k = 55, φ = 0.05
/// (thesis C3, the P-SMC's values).
class SlidingModeController final : public Controller {
 public:
  SlidingModeController(int dof, bool saturation);
  std::string kind() const override { return saturation_ ? "smc_sat" : "smc_sign"; }
  std::string displayName() const override { return saturation_ ? "SMC (sat)" : "SMC (sign)"; }
  std::unique_ptr<Controller> clone() const override { return std::make_unique<SlidingModeController>(*this); }
  void compute(const ControlInput& input, VectorRef torque, VectorRef stateDerivative) override;
  std::vector<std::string> internalNames() const override;
  void internals(VectorRef values) const override { values = surface_; }

 private:
  bool saturation_;
  int c_, k_, phi_ = -1;
  Vector surface_;
  RefBoundVector referenceVelocity_, referenceAcceleration_;  // q̇_r, q̈_r: the model's reference-torque arguments
};

/// Proportional sliding-mode control, the first proposed method (4.1)–(4.4): e = q_d − q, s = ė + c e,
/// τ_i = kp_i e_i + h_i·sat(s_i/φ) — model free. "Boundary ±0.05" of §4.6 read as the boundary layer φ = 0.05
/// (thesis C7); φ = 0 gives the sign function of (4.4). Defaults kp = 5, (h, c) = (55, 5) of (4.58).
class ProportionalSlidingModeController final : public Controller {
 public:
  explicit ProportionalSlidingModeController(int dof);
  std::string kind() const override { return "psmc"; }
  std::string displayName() const override { return "P-SMC"; }
  std::unique_ptr<Controller> clone() const override {
    return std::make_unique<ProportionalSlidingModeController>(*this);
  }
  void compute(const ControlInput& input, VectorRef torque, VectorRef stateDerivative) override;
  std::vector<std::string> internalNames() const override;
  void internals(VectorRef values) const override { values = surface_; }

 private:
  int kp_, h_, c_, phi_;
  Vector surface_;
};

/// Hybrid CTC-SMC, the second proposed method (4.74)–(4.79) with thesis C8: e = q − q_d (4.67),
/// τ = M0 (q̈_d − kp e − kv ė) + C0 q̇ + F0 + G0 − k δ, δ = e + ∇ ė. The robust term enters as −kδ (Table 4.1;
/// (4.78) prints +kδ, which is positive feedback). ∇ = 1 (not given). Defaults are Table 4.1's printed
/// kp = 25, kv = 250, k = 5 — note the slow error pole at −0.1 s⁻¹ this gives; kp = 250, kv = 25 is the likely
/// intended pair (C8).
class HybridCtcSmcController final : public Controller {
 public:
  explicit HybridCtcSmcController(int dof);
  std::string kind() const override { return "hybrid"; }
  std::string displayName() const override { return "Hybrid CTC-SMC"; }
  std::unique_ptr<Controller> clone() const override { return std::make_unique<HybridCtcSmcController>(*this); }
  void compute(const ControlInput& input, VectorRef torque, VectorRef stateDerivative) override;
  std::vector<std::string> internalNames() const override;
  void internals(VectorRef values) const override { values = delta_; }
  std::string note() const override;

 private:
  int kp_, kv_, k_, nabla_;
  Vector delta_;
  RefBoundVector servo_;
};

/// Adaptive PD-SMC of chapter 5 in its consistent (Slotine–Li) form, thesis E16: the printed regressor (5.3)–(5.5)
/// is inconsistent, so θ = [α β ε e1 e2 v1 v2 p1 p2] with the exact regressor Y(q, q̇, q̇_r, q̈_r) of (2.30),
/// e = q_d − q, Λ = kd⁻¹ kp (5.17), S = ė + Λ e, q̇_r = q̇_d + Λ e, τ = kd S + Y θ̂ (+ ks·sat(S/φ)), θ̂̇ = L Yᵀ S.
/// θ̂(0) is the printed ρ̂(0) = [0.01, 0.01, 0.06, 0.02] padded with zeros. Gains of §5.5: kp = 300, kd = 60,
/// L = 100, φ = 0.02; ks = 0 (the optional robust term is off by default). State: θ̂ (9).
/// On a general serial chain (SerialChainDynamics nominal model) the same law runs with the chain's regressor:
/// θ = [π_1 … π_n (ten inertial parameters per link, computeRegressor); v_1 … v_n; p_1 … p_n] (12 n), Y = [Y_π,
/// diag(q̇), diag(sgn q̇)], the known rotor inertia added as J_m q̈_r, θ̂(0) = theta0_scale × the nominal model's θ.
class AdaptivePdSmcController final : public Controller {
 public:
  static constexpr int kParameterCount = 9;
  explicit AdaptivePdSmcController(int dof);
  std::string kind() const override { return "adaptive_pdsmc"; }
  std::string displayName() const override { return "Adaptive PD-SMC"; }
  std::unique_ptr<Controller> clone() const override { return std::make_unique<AdaptivePdSmcController>(*this); }
  void reset(const DynamicsModel& nominalModel) override;
  int stateSize() const override;
  void initialState(VectorRef state) const override;
  void compute(const ControlInput& input, VectorRef torque, VectorRef stateDerivative) override;
  std::vector<std::string> internalNames() const override;
  void internals(VectorRef values) const override;
  std::string note() const override;

  /// Y(q, q̇, q̇_r, q̈_r) (2×9) such that Y θ = M q̈_r + N q̇_r + G + F(q̇) for the 2-link arm (2.30) with g.
  static void regressor(ConstVectorRef q, ConstVectorRef qd, ConstVectorRef qdr, ConstVectorRef qddr, double g,
                        Eigen::Ref<Eigen::Matrix<double, 2, kParameterCount>> y);
  static const char* parameterName(int i);
  /// True once reset() has bound a general serial chain (the 12 n-parameter law).
  bool onChain() const { return chain_ != nullptr; }

 private:
  void computeOnChain(const ControlInput& input, VectorRef torque, VectorRef stateDerivative);
  int kp_, kd_, learningRate_, ks_, phi_, initialScale_;
  const SerialChainDynamics* chain_ = nullptr;
  std::optional<SerialChainData> chainData_;  // scratch for the chain regressor, built at reset
  Matrix chainRegressor_;
  Vector chainEstimate_, chainReferenceVelocity_, chainReferenceAcceleration_;
  double gravity_ = 9.8;
  Eigen::Matrix<double, 2, kParameterCount> y_;
  Eigen::Matrix<double, kParameterCount, 1> estimate_;
  Vector surface_;
};

/// sat(x) = x clipped to [−1, 1].
inline double saturate(double x) { return x > 1.0 ? 1.0 : (x < -1.0 ? -1.0 : x); }

}  // namespace armlab
