#include "armlab/control/neural_controllers.hpp"

#include <algorithm>
#include <cmath>

#include "armlab/util/error.hpp"
#include "armlab/util/small_matrix.hpp"

namespace armlab {

namespace {
constexpr double kLargeGain = 1e6;

// Internal names "prefix1 [unit]", "prefix2 [unit]", …
void appendPerJointNames(std::vector<std::string>& names, const std::string& prefix, int dof, const std::string& unit) {
  for (int j = 1; j <= dof; ++j) names.push_back(prefix + std::to_string(j) + " [" + unit + "]");
}
}  // namespace

void gaussianRbfLayer(ConstVectorRef x, double span, double width, VectorRef h) {
  require(h.size() >= 2, "rbf layer: h must have at least 2 entries (one per node)");
  const auto nodes = static_cast<int>(h.size());
  require(width > 0.0, "rbf layer: the width must be positive");
  // Every centre is c_j·(1, …, 1), so ‖x − c_j 1‖² = Σx² − 2 c_j Σx + m c_j²: two sums instead of seven passes over x
  // (the layer runs at every RK4 stage). The rounding is ε·(Σx² + m c_j²), far below what exp(−d/2b²) resolves.
  double sum = 0.0, sumSquares = 0.0;
  const double* xv = x.data();
  const Eigen::Index m = x.size();
  for (Eigen::Index i = 0; i < m; ++i) {
    sum += xv[i];
    sumSquares += xv[i] * xv[i];
  }
  const double md = static_cast<double>(m);
  const double scale = -1.0 / (2.0 * width * width);
  const double spacing = 2.0 * span / (nodes - 1);
  auto exponent = [&](int j) {
    const double centre = -span + spacing * j;
    // max(d, 0) with d first keeps a NaN distance NaN (max(0, NaN) would return 0, i.e. h = 1).
    return std::max(sumSquares - 2.0 * centre * sum + md * centre * centre, 0.0) * scale;
  };
  // The exponent is a parabola in j with a constant second difference κ = 2·scale·m·Δ² < 0, so from the node
  // nearest to x outwards each h is the previous one times a ratio, and each ratio the previous one times
  // exp(κ): four exp() calls instead of seven (exp was a fifth of an RBF-CTC step, bench/core perf). Starting at
  // the nearest node keeps every ratio ≤ 1: nothing overflows, and a far node underflows to 0 as its own exp would.
  // Relative error: a few ulp per node on top of the sums' rounding (test GaussianLayer.RecurrenceMatchesTheFormula…).
  if (m == 0 || !std::isfinite(sum + sumSquares) || !(spacing > 0.0)) {
    // No input, NaN/inf in x, or a single centre: node by node.
    for (int j = 0; j < nodes; ++j) h[j] = std::exp(exponent(j));
    return;
  }
  // The nearest centre to x is the one nearest to the mean of x (the minimiser of Σx² − 2cΣx + mc²).
  const double nearestPosition = std::clamp((sum / md + span) / spacing, 0.0, nodes - 1.0);
  const int nearest = static_cast<int>(nearestPosition + 0.5);  // round half up; ≥ 0 (lround was a libm call)
  const double peak = exponent(nearest);
  const double curvatureFactor = std::exp(2.0 * scale * md * spacing * spacing);
  h[nearest] = std::exp(peak);
  if (nearest + 1 < nodes) {
    double ratio = std::exp(exponent(nearest + 1) - peak);  // h_{j*+1}/h_{j*}
    for (int j = nearest + 1; j < nodes; ++j, ratio *= curvatureFactor) h[j] = h[j - 1] * ratio;
  }
  if (nearest > 0) {
    double ratio = std::exp(exponent(nearest - 1) - peak);  // h_{j*−1}/h_{j*}
    for (int j = nearest - 1; j >= 0; --j, ratio *= curvatureFactor) h[j] = h[j + 1] * ratio;
  }
}

void gaussianRbfLayer(ConstVectorRef x, const std::vector<double>& centres, double width, VectorRef h) {
  require(h.size() == static_cast<Eigen::Index>(centres.size()) && h.size() >= 2,
          "rbf layer: h must have one entry per centre, at least 2");
  require(width > 0.0, "rbf layer: the width must be positive");
  double sum = 0.0, sumSquares = 0.0;
  for (Eigen::Index i = 0; i < x.size(); ++i) sum += x[i], sumSquares += x[i] * x[i];
  const double md = static_cast<double>(x.size()), scale = -1.0 / (2.0 * width * width);
  // As the evenly spaced layer: ‖x − c·1‖² = Σx² − 2cΣx + mc² (max with the distance first keeps a NaN a NaN).
  for (std::size_t j = 0; j < centres.size(); ++j) {
    const double c = centres[j];
    h[static_cast<Eigen::Index>(j)] = std::exp(std::max(sumSquares - 2.0 * c * sum + md * c * c, 0.0) * scale);
  }
}

JointLyapunov jointLyapunov(double kp, double kv, double q) {
  require(kp > 0.0 && kv > 0.0, "lyapunov: kp and kv must be positive for A = [[0, 1], [−kp, −kv]] to be Hurwitz");
  JointLyapunov p{};
  p.p12 = q / (2.0 * kp);                 // (1,1) entry of AᵀP + PA: −2 kp p12 = −q
  p.p22 = (p.p12 + 0.5 * q) / kv;         // (2,2) entry: 2 (p12 − kv p22) = −q
  p.p11 = kp * p.p22 + kv * p.p12;        // (1,2) entry: p11 − kv p12 − kp p22 = 0
  return p;
}

// ------------------------------------------------------------------------------------- shared Gaussian network
GaussianNetworkController::GaussianNetworkController(int dof)
    : Controller(dof), x_(Vector::Zero(2 * dof)), h_(Vector::Zero(kNeuralNodes)), output_(Vector::Zero(dof)) {
  // C10: 7 nodes. Structural: N fixes the size of W, the integrated state, so it is set before a run.
  nodes_ = parameters_.addStructural("nodes", kNeuralNodes, 2, 64,
                                     "node count N of the Gaussian layer (W is N×n; set in the scenario, or by the list `centres`); C10: 7");
  width_ = parameters_.addScalar("width", "", 10.0, 1e-3, 1e3, "Gaussian width b of h_j = exp(−‖x − c_j‖²/(2b²)); C10");
  span_ = parameters_.addScalar("centre_span", "", 1.5, 1e-3, 1e3,
                                "centres c_j evenly on [−span, span], one per node; C10");
  leakage_ = parameters_.addScalar("leakage", "1/s", 0.0, 0.0, 1e3,
                                   "σ-modification ν: adds −rate·ν·W to the weight law (0: the law as derived)");
  initialWeight_ =
      parameters_.addScalar("initial_weight", "N·m", 0.0, -1e3, 1e3, "every entry of W(0) (0: W(0) = 0, §4.14)");
}

bool GaussianNetworkController::setListParameter(const std::string& name, const std::vector<double>& values) {
  if (name != "centres") return false;
  const ParameterSpec& nodes = parameters_.specs()[static_cast<std::size_t>(nodes_)];
  require(values.size() >= static_cast<std::size_t>(nodes.minimum) && values.size() <= static_cast<std::size_t>(nodes.maximum),
          "centres: give " + std::to_string(static_cast<int>(nodes.minimum)) + "–" + std::to_string(static_cast<int>(nodes.maximum)) +
              " values (one node each), got " + std::to_string(values.size()));
  for (std::size_t j = 0; j < values.size(); ++j) {
    require(std::isfinite(values[j]), "centres: value " + std::to_string(j + 1) + " is not a finite number");
    require(j == 0 || values[j] > values[j - 1], "centres: the values must be strictly increasing (value " +
                                                     std::to_string(j + 1) + " is not above value " + std::to_string(j) + ")");
  }
  parameters_.set(nodes_, static_cast<double>(values.size()));
  centres_ = values;
  return true;
}

void GaussianNetworkController::initialState(VectorRef state) const {
  state.setConstant(parameters_.value(initialWeight_));
}

void GaussianNetworkController::evaluateNetwork(const ControlInput& in) {
  const int n = dof_;
  for (int j = 0; j < n; ++j) {
    x_[j] = in.position[j] - in.desired.position[j];      // e = q − q_d (4.67)
    x_[n + j] = in.velocity[j] - in.desired.velocity[j];  // ė
  }
  const int nodeCount = nodes();
  if (h_.size() != nodeCount) h_.setZero(nodeCount);  // only when `nodes` was set since the last evaluation
  // Free centres while `nodes` still counts them; a later change of `nodes` (the gain panel) spaces them evenly.
  if (!centres_.empty() && static_cast<int>(centres_.size()) == nodeCount)
    gaussianRbfLayer(x_, centres_, parameters_.value(width_), h_);
  else
    gaussianRbfLayer(x_, parameters_.value(span_), parameters_.value(width_), h_);
  double sumSquares = 0.0;
  for (int i = 0; i < n; ++i) {
    double output = 0.0;
    for (int j = 0; j < nodeCount; ++j) {
      const double w = in.state[i * nodeCount + j];
      output += w * h_[j];
      sumSquares += w * w;
    }
    output_[i] = output;  // Wᵀh
  }
  weightNorm_ = std::sqrt(sumSquares);
}

// ------------------------------------------------------------------------------ RBF-NN compensated CTC (C10)
RbfCompensatedCtcController::RbfCompensatedCtcController(int dof)
    : GaussianNetworkController(dof),
      servo_(Vector::Zero(dof)),
      rate_(Vector::Zero(dof)),
      velocity_(Vector::Zero(dof)),
      massFactor_(dof) {
  kp_ = parameters_.addPerJoint("kp", dof, "1/s²", 25.0, 1e-6, kLargeGain, "CTC position gain, Table 4.1 (RBF)");
  kv_ = parameters_.addPerJoint("kv", dof, "1/s", 10.0, 1e-6, kLargeGain, "CTC velocity gain, Table 4.1 (RBF)");
  learningRate_ = parameters_.addScalar("gamma_w", "", 20.0, 0.0, 1e6, "weight learning rate γ_w; C10");
  lyapunovQ_ = parameters_.addScalar("lyapunov_q", "", 50.0, 1e-6, 1e6,
                                     "Q = q·I in AᵀP + PA = −Q of the weight law; not in the thesis (our choice)");
  includeFriction_ = parameters_.addScalar("include_friction", "", 0.0, 0.0, 1.0,
                                           "0: no F0 in τ, as Table 4.1 (f̂ learns the friction); 1: τ adds F0(q̇)");
}

void RbfCompensatedCtcController::compute(const ControlInput& in, VectorRef torque, VectorRef stateDerivative) {
  nominal_->computeTerms(in.position, in.velocity, nominalData_);
  evaluateNetwork(in);  // f̂ = output_
  const int n = dof_;
  for (int j = 0; j < n; ++j) {
    servo_[j] = in.desired.acceleration[j] - parameters_.value(kv_ + j) * x_[n + j] -
                parameters_.value(kp_ + j) * x_[j];
  }
  // Table 4.1: τ = M0(q̈_d − kv ė − kp e) + C0 q̇ + G0 − f̂ (no F0: friction is part of what f̂ learns);
  // include_friction = 1 adds the nominal F0(q̇), as the CTC of (4.75) has it.
  velocity_ = in.velocity;
  torque = nominalData_.gravity - output_;
  if (parameters_.value(includeFriction_) >= 0.5) torque += nominalData_.friction;
  multiplyAddInto(nominalData_.coriolis, velocity_, torque);
  multiplyAddInto(nominalData_.mass, servo_, torque);

  // C10: Ẇ = γ_w h xᵀ P B M0⁻¹. P is block-diagonal by joint, so (xᵀPB)_i = p12_i e_i + p22_i ė_i.
  const double q = parameters_.value(lyapunovQ_);
  for (int i = 0; i < n; ++i) {
    const JointLyapunov p = jointLyapunov(parameters_.value(kp_ + i), parameters_.value(kv_ + i), q);
    rate_[i] = p.p12 * x_[i] + p.p22 * x_[n + i];
  }
  solveSymmetricPositiveInPlace(nominalData_.mass, massFactor_, rate_);  // (xᵀPB M0⁻¹)ᵀ = M0⁻¹ BᵀP x, M0 symmetric
  const double learningRate = parameters_.value(learningRate_);
  const double leakage = parameters_.value(leakage_);
  const int nodeCount = nodes();
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < nodeCount; ++j) {
      stateDerivative[i * nodeCount + j] = learningRate * (h_[j] * rate_[i] - leakage * in.state[i * nodeCount + j]);
    }
  }
}

std::vector<std::string> RbfCompensatedCtcController::internalNames() const {
  std::vector<std::string> names;
  appendPerJointNames(names, "f_hat", dof_, "N·m");
  names.push_back("weight_norm [N·m]");
  return names;
}

void RbfCompensatedCtcController::internals(VectorRef values) const {
  values.head(dof_) = output_;
  values[dof_] = weightNorm_;
}

std::string RbfCompensatedCtcController::note() const {
  return "The thesis prints no RBF weight law; this is the Lyapunov-consistent law of thesis-notes C10 with Q = q·I "
         "(q = lyapunov_q, our choice). Weights start at initial_weight (0) and are learned online. As Table 4.1, the "
         "law has no nominal friction F0: friction is part of what f̂ learns (include_friction = 1 adds F0(q̇)).";
}

// -------------------------------------------------------------------------------- HJI neural controller (C9)
HjiNeuralController::HjiNeuralController(int dof)
    : GaussianNetworkController(dof),
      surface_(Vector::Zero(dof)),
      omega_(Vector::Zero(dof)),
      feedforward_(Vector::Zero(dof)),
      alphaError_(Vector::Zero(dof)),
      alphaErrorRate_(Vector::Zero(dof)) {
  gamma_ = parameters_.addPerJoint("gamma", dof, "", 0.05, 1e-4, 1e4,
                                   "attenuation level γ: feedback gain 1/(2γ²) + 1/2, Table 4.1 (HJI)");
  alpha_ = parameters_.addPerJoint("alpha", dof, "1/s", 20.0, 0.0, kLargeGain, "s = ė + αe, Table 4.1 (HJI); C9");
  learningRate_ = parameters_.addPerJoint("L", dof, "1/s", 1500.0, 0.0, 1e7, "weight-law rate L, Table 4.1 (HJI)");
  weightLaw_ = parameters_.addScalar("weight_law", "", 0.0, 0.0, 1.0,
                                     "0: as printed, Ẇ = −LW (keeps W = 0); 1: Lyapunov, Ẇ = −L(σsᵀ + νW); C9");
}

void HjiNeuralController::compute(const ControlInput& in, VectorRef torque, VectorRef stateDerivative) {
  nominal_->computeTerms(in.position, in.velocity, nominalData_);
  evaluateNetwork(in);  // σ = h_, Wᵀσ = output_
  const int n = dof_;
  for (int j = 0; j < n; ++j) {
    const double alpha = parameters_.value(alpha_ + j);
    surface_[j] = x_[n + j] + alpha * x_[j];  // C9: s = ė + αe (printed e + αė)
    alphaError_[j] = alpha * x_[j];
    alphaErrorRate_[j] = alpha * x_[n + j];
  }
  // τ = M0 q̈_d + C0 q̇_d + G0 + u (Table 4.1).
  multiplyInto(nominalData_.mass, in.desired.acceleration, feedforward_);
  multiplyAddInto(nominalData_.coriolis, in.desired.velocity, feedforward_);
  feedforward_ += nominalData_.gravity;
  // ω = M0 α ė + C0 α e cancels the M0 α ė + C0 α e left in M0 ṡ + C0 s by this feedforward.
  multiplyInto(nominalData_.mass, alphaErrorRate_, omega_);
  multiplyAddInto(nominalData_.coriolis, alphaError_, omega_);
  for (int i = 0; i < n; ++i) {
    const double gamma = parameters_.value(gamma_ + i);
    const double feedbackGain = 1.0 / (2.0 * gamma * gamma) + 0.5;
    torque[i] = feedforward_[i] - omega_[i] + output_[i] - feedbackGain * surface_[i];
  }

  const bool lyapunovLaw = parameters_.value(weightLaw_) >= 0.5;
  const double leakage = parameters_.value(leakage_);
  const int nodeCount = nodes();
  for (int i = 0; i < n; ++i) {
    const double rate = parameters_.value(learningRate_ + i);
    for (int j = 0; j < nodeCount; ++j) {
      const double w = in.state[i * nodeCount + j];
      // Printed: Ẇ = −L W. Lyapunov: Ẇ = −L (σ sᵀ + ν W), which cancels sᵀW̃ᵀσ in V̇.
      stateDerivative[i * nodeCount + j] = lyapunovLaw ? -rate * (h_[j] * surface_[i] + leakage * w) : -rate * w;
    }
  }
}

std::vector<std::string> HjiNeuralController::internalNames() const {
  std::vector<std::string> names;
  appendPerJointNames(names, "s", dof_, "rad/s");
  appendPerJointNames(names, "nn_output", dof_, "N·m");
  names.push_back("weight_norm [N·m]");
  return names;
}

void HjiNeuralController::internals(VectorRef values) const {
  values.head(dof_) = surface_;
  values.segment(dof_, dof_) = output_;
  values[2 * dof_] = weightNorm_;
}

std::string HjiNeuralController::note() const {
  if (parameters_.value(weightLaw_) >= 0.5) {
    return "Lyapunov-based weight law Ẇ = −L(σsᵀ + νW) (thesis-notes C9); the printed law is weight_law = 0.";
  }
  return "The printed weight law Ẇ = −LW with W(0) = 0 keeps W = 0, so the network output stays zero and the "
         "controller is its robust feedback alone (thesis-notes C9). Set weight_law = 1 for the Lyapunov update.";
}

void appendNeuralControllers(std::vector<ControllerInfo>& kinds) {
  kinds.push_back({"hji_nn", "HJI neural", "Table 4.1 (HJI [20]), C9",
                   [](int n) { return std::make_unique<HjiNeuralController>(n); }});
  kinds.push_back({"rbf_ctc", "RBF-NN CTC", "Table 4.1 (RBF [21]), C10",
                   [](int n) { return std::make_unique<RbfCompensatedCtcController>(n); }});
}

}  // namespace armlab
