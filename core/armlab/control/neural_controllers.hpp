#pragma once
// The neural-network baselines of Table 4.1: RBF-compensated CTC (C10) and the HJI neural controller (C9).
//
// Both use the error e = q − q_d of (4.67) and a Gaussian RBF layer on x = [e; ė] (2n inputs): N nodes (parameter
// `nodes`, C10: 7) whose centres put every input at the same value c_j = −span + 2·span·j/(N − 1), j = 0 … N − 1
// (parameter `centre_span`), h_j = exp(−‖x − c_j·1‖² / (2b²)) (parameter `width` = b) (C10), or at the values of a
// free list (list parameter `centres`, in a scenario: it replaces the even spacing and fixes N). The weight matrix
// W (N×n) is the controller state the simulator integrates, stored column by column (joint by joint); N is therefore
// a structural parameter (ParameterSpec::structural), set before a run.
#include <vector>

#include "armlab/control/registry.hpp"

namespace armlab {

/// Default number of Gaussian nodes of both networks (C10: 7 centres); parameter `nodes` changes it.
inline constexpr int kNeuralNodes = 7;

/// h (one entry per node, h.size() ≥ 2 nodes) of the Gaussian layer at input x; centres evenly spaced on
/// [−span, span], width b.
void gaussianRbfLayer(ConstVectorRef x, double span, double width, VectorRef h);
/// The same layer with centre j at centres[j]·(1, …, 1) (h.size() == centres.size()), node by node.
void gaussianRbfLayer(ConstVectorRef x, const std::vector<double>& centres, double width, VectorRef h);

/// Solves AᵀP + PA = −q·I for one joint's A = [[0, 1], [−kp, −kv]] (kp, kv > 0) in closed form:
/// p12 = q/(2kp), p22 = (p12 + q/2)/kv, p11 = kp·p22 + kv·p12. Returns {p11, p12, p22}.
struct JointLyapunov { double p11, p12, p22; };
JointLyapunov jointLyapunov(double kp, double kv, double q);

/// What both networks share: the Gaussian layer on x = [e; ė], e = q − q_d, the weights W (N×n) as integrated
/// state, W(0) = initial_weight, and the network output Wᵀh.
class GaussianNetworkController : public Controller {
 public:
  int stateSize() const override { return nodes() * dof_; }
  /// N, the node count (parameter `nodes`).
  int nodes() const { return static_cast<int>(parameters_.value(nodes_)); }
  void initialState(VectorRef state) const override;
  /// `centres`: 2–64 finite, strictly increasing values c_j, one node each (sets `nodes` to their count). Once
  /// `nodes` is set to another count the layer is evenly spaced again.
  bool setListParameter(const std::string& name, const std::vector<double>& values) override;
  /// The free centres in use, empty when they are evenly spaced on [−span, span].
  const std::vector<double>& centres() const { return centres_; }

 protected:
  explicit GaussianNetworkController(int dof);
  /// Fills x_ = [e; ė], h_ = h(x_), output_ = Wᵀh_ and weightNorm_ from the input.
  void evaluateNetwork(const ControlInput& input);
  // W entry (node j, joint i) is state[i·N + j] (column by column).

  int nodes_, width_, span_, leakage_, initialWeight_;
  std::vector<double> centres_;
  Vector x_, h_, output_;
  double weightNorm_ = 0.0;
};

/// RBF-network compensated CTC (Table 4.1 "RBF [21]", thesis C10):
///   τ = M0(q̈_d − kv ė − kp e) + C0 q̇ + G0 [+ F0(q̇)] − f̂,  f̂ = Wᵀh(x),
///   Ẇ = γ_w h xᵀ P B M0⁻¹ (− γ_w ν W, optional leakage)
/// with AᵀP + PA = −Q, Q = q·I, B = [0; I]. The thesis prints no update law; this one makes
/// V = ½xᵀPx + tr(W̃ᵀW̃)/(2γ_w) non-increasing up to the approximation error. Table 4.1's law has no F0 term:
/// by default (include_friction = 0) the nominal friction is left out and is part of what f̂ learns;
/// include_friction = 1 adds the nominal model's F0(q̇) to τ, so f̂ learns only the rest.
class RbfCompensatedCtcController final : public GaussianNetworkController {
 public:
  explicit RbfCompensatedCtcController(int dof);
  std::string kind() const override { return "rbf_ctc"; }
  std::string displayName() const override { return "RBF-NN CTC"; }
  std::unique_ptr<Controller> clone() const override { return std::make_unique<RbfCompensatedCtcController>(*this); }
  void compute(const ControlInput& input, VectorRef torque, VectorRef stateDerivative) override;
  std::vector<std::string> internalNames() const override;
  void internals(VectorRef values) const override;
  std::string note() const override;

 private:
  int kp_, kv_, learningRate_, lyapunovQ_, includeFriction_;
  Vector servo_, rate_, velocity_;
  Eigen::LLT<Matrix> massFactor_;
};

/// HJI neural controller (Table 4.1 "HJI [20]", thesis C9), e = q − q_d, s = ė + αe:
///   τ = M0 q̈_d + C0 q̇_d + G0 + u,   u = −ω + Wᵀσ − (1/(2γ²) + 1/2) s,   ω = M0 α ė + C0 α e.
/// With this ω the loop reads M0 ṡ + C0 s = Wᵀσ − (1/(2γ²) + 1/2) s + uncertainty.
/// Weight law (parameter weight_law): 0 = as printed, Ẇ = −L W, which with W(0) = 0 keeps W ≡ 0 (the network does
/// nothing); 1 = Lyapunov-based, Ẇ = −L (σ sᵀ + ν W), from V = ½sᵀM s + tr(W̃ᵀW̃)/(2L).
class HjiNeuralController final : public GaussianNetworkController {
 public:
  explicit HjiNeuralController(int dof);
  std::string kind() const override { return "hji_nn"; }
  std::string displayName() const override { return "HJI neural"; }
  std::unique_ptr<Controller> clone() const override { return std::make_unique<HjiNeuralController>(*this); }
  void compute(const ControlInput& input, VectorRef torque, VectorRef stateDerivative) override;
  std::vector<std::string> internalNames() const override;
  void internals(VectorRef values) const override;
  std::string note() const override;

 private:
  int gamma_, alpha_, learningRate_, weightLaw_;
  Vector surface_, omega_, feedforward_, alphaError_, alphaErrorRate_;
};

/// Appends the neural controllers to the registry list (called once by controllerKinds()).
void appendNeuralControllers(std::vector<ControllerInfo>& kinds);

}  // namespace armlab
