// The neural baselines of Table 4.1 (C9, C10): layer, Lyapunov solution, and the Lyapunov identities their weight
// laws are built on, checked on the frictionless nominal arm where the loop has no uncertainty.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "armlab/control/neural_controllers.hpp"
#include "armlab/model/two_link_arm.hpp"
#include "armlab/util/error.hpp"

namespace armlab {
namespace {

TwoLinkArm frictionlessArm() {
  TwoLinkLumpedParameters parameters;
  parameters.viscous[0] = parameters.viscous[1] = 0.0;
  parameters.coulomb[0] = parameters.coulomb[1] = 0.0;
  return TwoLinkArm(parameters, true);
}

// A state and reference away from zero, and a weight matrix with distinct entries.
struct Sample {
  Vector q = (Vector(2) << 0.4, -0.7).finished();
  Vector qd = (Vector(2) << 0.3, 0.5).finished();
  TrajectorySample desired{2};
  Vector weights;
  Sample() {
    desired.position << 0.55, -0.6;
    desired.velocity << 0.1, 0.9;
    desired.acceleration << -0.4, 0.25;
    weights.resize(kNeuralNodes * 2);
    for (int k = 0; k < weights.size(); ++k) weights[k] = 0.3 * std::sin(1.7 * k + 0.2);
  }
};

TEST(GaussianLayer, MatchesTheFormula) {
  const Vector x = (Vector(4) << 0.1, -0.2, 0.3, 0.05).finished();
  Vector h(kNeuralNodes);
  gaussianRbfLayer(x, 1.5, 10.0, h);
  for (int j = 0; j < kNeuralNodes; ++j) {
    const double c = -1.5 + 0.5 * j;
    const double d2 = std::pow(0.1 - c, 2) + std::pow(-0.2 - c, 2) + std::pow(0.3 - c, 2) + std::pow(0.05 - c, 2);
    EXPECT_NEAR(h[j], std::exp(-d2 / 200.0), 1e-15);
  }
  // A narrow width makes h sensitive to the distance: the expanded sums must still give the formula's value.
  gaussianRbfLayer(x, 1.5, 0.5, h);
  for (int j = 0; j < kNeuralNodes; ++j) {
    const double c = -1.5 + 0.5 * j;
    const double d2 = std::pow(0.1 - c, 2) + std::pow(-0.2 - c, 2) + std::pow(0.3 - c, 2) + std::pow(0.05 - c, 2);
    EXPECT_NEAR(h[j], std::exp(-d2 / 0.5), 1e-13 * std::exp(-d2 / 0.5) + 1e-300);
  }
  Vector wrong(1);  // one node has no spacing: the layer needs at least two
  EXPECT_THROW(gaussianRbfLayer(x, 1.5, 10.0, wrong), InputError);
}

// The layer walks out from the node nearest to x by ratios (four exp() calls): it must equal the formula at every
// node wherever x is — at a centre, between two, beyond the outermost, far enough for nodes to underflow — and for
// wide and narrow widths and other input sizes.
TEST(GaussianLayer, RecurrenceMatchesTheFormulaEverywhere) {
  int compared = 0;
  for (const int m : {2, 4, 6}) {
    for (const double width : {10.0, 1.0, 0.3, 0.05}) {
      for (double mean = -2.6; mean <= 2.6; mean += 0.125) {
        Vector x(m);
        for (int i = 0; i < m; ++i) x[i] = mean + 0.07 * std::sin(3.1 * i + mean);  // spread around the mean
        Vector h(kNeuralNodes);
        gaussianRbfLayer(x, 1.5, width, h);
        for (int j = 0; j < kNeuralNodes; ++j) {
          const double c = -1.5 + 0.5 * j;
          const double d2 = (x.array() - c).square().sum();
          const double expected = std::exp(-d2 / (2.0 * width * width));
          // The layer's documented rounding: a few ε times the expanded sums Σx² + 2|c Σx| + m c² over 2b² (the
          // two-sum form of the distance), plus a few ulp per ratio step.
          const double expandedMagnitude =
              (x.squaredNorm() + 2.0 * std::abs(c * x.sum()) + m * c * c) / (2.0 * width * width);
          const double tolerance = 16.0 * std::numeric_limits<double>::epsilon() * (8.0 + expandedMagnitude);
          ASSERT_NEAR(h[j], expected, tolerance * expected + 1e-300)
              << "m " << m << " width " << width << " mean " << mean << " node " << j;
          ++compared;
        }
      }
    }
  }
  EXPECT_EQ(compared, 3 * 4 * 42 * kNeuralNodes);
  // A NaN input gives NaN everywhere (the divergence check then names it), not a silently finite layer.
  Vector h(kNeuralNodes);
  gaussianRbfLayer((Vector(4) << 0.1, std::nan(""), 0.0, 0.0).finished(), 1.5, 10.0, h);
  for (int j = 0; j < kNeuralNodes; ++j) EXPECT_TRUE(std::isnan(h[j]));
}

TEST(JointLyapunov, SolvesTheLyapunovEquation) {
  for (const auto& [kp, kv, q] : std::vector<std::tuple<double, double, double>>{{25, 10, 50}, {250, 25, 1}, {5, 1, 3}}) {
    const JointLyapunov p = jointLyapunov(kp, kv, q);
    const Eigen::Matrix2d A = (Eigen::Matrix2d() << 0, 1, -kp, -kv).finished();
    const Eigen::Matrix2d P = (Eigen::Matrix2d() << p.p11, p.p12, p.p12, p.p22).finished();
    const Eigen::Matrix2d residual = A.transpose() * P + P * A + q * Eigen::Matrix2d::Identity();
    EXPECT_LT(residual.cwiseAbs().maxCoeff(), 1e-12 * q);
    EXPECT_GT(P.determinant(), 0.0);
    EXPECT_GT(P(0, 0), 0.0);
  }
  EXPECT_THROW(jointLyapunov(0.0, 10.0, 1.0), InputError);
}

TEST(RbfController, WeightLawMakesTheLyapunovFunctionDecrease) {
  // C10: on the nominal plant without friction, ẋ = A x − B M0⁻¹ f̂, so V = ½xᵀPx + tr(WᵀW)/(2γ_w) (W* = 0) has
  // V̇ = −½ q ‖x‖² exactly: the law's cross term cancels the network's effect. A sign error in the law, in f̂ or in
  // M0⁻¹ breaks the identity.
  const TwoLinkArm arm = frictionlessArm();
  RbfCompensatedCtcController controller(2);
  controller.reset(arm);
  const Sample sample;
  const ControlInput input{0.0, sample.q, sample.qd, sample.desired, sample.weights};
  Vector torque(2), weightRate(controller.stateSize());
  controller.compute(input, torque, weightRate);

  DynamicsData data(2);
  arm.forwardDynamics(sample.q, sample.qd, torque, data);
  const Vector e = sample.q - sample.desired.position, de = sample.qd - sample.desired.velocity;
  const Vector dde = data.acceleration - sample.desired.acceleration;
  const double q = controller.parameters().value("lyapunov_q");
  const double gammaW = controller.parameters().value("gamma_w");
  double vdot = 0.0;
  for (int i = 0; i < 2; ++i) {
    const JointLyapunov p = jointLyapunov(controller.parameters().value("kp" + std::to_string(i + 1)),
                                          controller.parameters().value("kv" + std::to_string(i + 1)), q);
    // d/dt ½[e ė] P [e ė]ᵀ = [e ė] P [ė ë]ᵀ
    vdot += (p.p11 * e[i] + p.p12 * de[i]) * de[i] + (p.p12 * e[i] + p.p22 * de[i]) * dde[i];
  }
  vdot += sample.weights.dot(weightRate) / gammaW;
  EXPECT_NEAR(vdot, -0.5 * q * (e.squaredNorm() + de.squaredNorm()), 1e-9);
}

// Issue 14 item 4: include_friction = 1 adds the nominal F0(q̇) to τ and nothing else: at the same state, reference
// and weights the two torques differ by exactly the friction model's F(q̇) (with friction, unlike the arm above).
TEST(RbfController, IncludeFrictionAddsExactlyTheNominalFriction) {
  const TwoLinkArm arm;  // the thesis arm with viscous and Coulomb friction (C2)
  const Sample sample;
  const ControlInput input{0.0, sample.q, sample.qd, sample.desired, sample.weights};
  RbfCompensatedCtcController without(2), with(2);
  EXPECT_DOUBLE_EQ(without.parameters().value("include_friction"), 0.0);  // default: Table 4.1, no F0
  with.parameters().set("include_friction", 1.0);
  without.reset(arm);
  with.reset(arm);
  Vector torqueWithout(2), torqueWith(2), rateWithout(without.stateSize()), rateWith(with.stateSize());
  without.compute(input, torqueWithout, rateWithout);
  with.compute(input, torqueWith, rateWith);
  Vector friction(2);
  arm.friction(sample.qd, friction);
  ASSERT_GT(friction.cwiseAbs().minCoeff(), 1e-3);  // the check below means something
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(torqueWith[i] - torqueWithout[i], friction[i], 1e-12) << i;
  EXPECT_EQ(rateWith, rateWithout);  // the weight law does not see the switch
}

// Issue 14 item 4: `nodes` sizes W (N×n) and the layer, and the torque's network term is −Wᵀh with the N-node h.
TEST(RbfController, NodeCountSizesTheWeightsAndChangesTheTorque) {
  const TwoLinkArm arm = frictionlessArm();
  const Sample sample;
  const auto torqueAt = [&](int nodes, const Vector& weights) {
    RbfCompensatedCtcController controller(2);
    controller.parameters().set("nodes", nodes);
    controller.reset(arm);
    EXPECT_EQ(controller.stateSize(), nodes * 2);
    EXPECT_EQ(weights.size(), controller.stateSize());
    Vector torque(2), rate(controller.stateSize());
    controller.compute(ControlInput{0.0, sample.q, sample.qd, sample.desired, weights}, torque, rate);
    return torque;
  };
  const auto weightsFor = [](int nodes) {
    Vector w(nodes * 2);
    for (int k = 0; k < w.size(); ++k) w[k] = 0.3 * std::sin(1.7 * k + 0.2);
    return w;
  };
  const Vector seven = torqueAt(kNeuralNodes, weightsFor(kNeuralNodes));
  EXPECT_TRUE(seven.isApprox(torqueAt(kNeuralNodes, sample.weights), 0.0));  // the default is the 7-node network
  for (const int nodes : {3, 11}) {
    const Vector weights = weightsFor(nodes);
    const Vector torque = torqueAt(nodes, weights);
    EXPECT_GT((torque - seven).norm(), 1e-6) << nodes;
    // Independently: τ(W) − τ(0) = −Wᵀh, h from the layer with N entries on x = [e; ė].
    Vector x(4), h(nodes);
    x << sample.q - sample.desired.position, sample.qd - sample.desired.velocity;
    gaussianRbfLayer(x, 1.5, 10.0, h);
    const Vector network = torque - torqueAt(nodes, Vector::Zero(2 * nodes));
    for (int i = 0; i < 2; ++i) EXPECT_NEAR(network[i], -weights.segment(i * nodes, nodes).dot(h), 1e-12) << nodes;
  }
  RbfCompensatedCtcController controller(2);
  EXPECT_THROW(controller.parameters().set("nodes", 7.5), InputError);  // a whole number
  EXPECT_THROW(controller.parameters().set("nodes", 1.0), InputError);  // at least 2
  EXPECT_TRUE(controller.parameters().specs()[static_cast<std::size_t>(controller.parameters().find("nodes"))].structural);
}

// Issue 14 item 4: a free list of centres. The evenly spaced centres given as a list reproduce the default network
// (to the layer's rounding); other centres change the torque by exactly −Wᵀh with h at those centres; the list sets
// the node count; bad lists are refused by name; a later `nodes` change spaces the layer evenly again.
TEST(RbfController, FreeCentresSetTheLayerAndTheNodeCount) {
  const TwoLinkArm arm = frictionlessArm();
  const Sample sample;
  Vector x(4);
  x << sample.q - sample.desired.position, sample.qd - sample.desired.velocity;
  const auto torqueWith = [&](RbfCompensatedCtcController& controller, const Vector& weights) {
    controller.reset(arm);
    Vector torque(2), rate(controller.stateSize());
    controller.compute(ControlInput{0.0, sample.q, sample.qd, sample.desired, weights}, torque, rate);
    return torque;
  };
  RbfCompensatedCtcController evenly(2), listed(2);
  ASSERT_TRUE(listed.setListParameter("centres", {-1.5, -1.0, -0.5, 0.0, 0.5, 1.0, 1.5}));
  EXPECT_TRUE(torqueWith(listed, sample.weights).isApprox(torqueWith(evenly, sample.weights), 1e-14));

  RbfCompensatedCtcController uneven(2);
  const std::vector<double> centres{-0.9, -0.1, 0.0, 0.2, 2.5};
  ASSERT_TRUE(uneven.setListParameter("centres", centres));
  EXPECT_EQ(uneven.nodes(), 5);
  EXPECT_EQ(uneven.stateSize(), 10);
  Vector weights(10);
  for (int k = 0; k < weights.size(); ++k) weights[k] = 0.4 * std::cos(0.9 * k + 0.3);
  const Vector network = torqueWith(uneven, weights) - torqueWith(uneven, Vector::Zero(10));
  for (int i = 0; i < 2; ++i) {
    double expected = 0.0;  // −Σ_j W_ji exp(−‖x − c_j 1‖²/(2b²)), the distance summed coordinate by coordinate
    for (std::size_t j = 0; j < centres.size(); ++j) {
      double d2 = 0.0;
      for (int k = 0; k < 4; ++k) d2 += (x[k] - centres[j]) * (x[k] - centres[j]);
      expected -= weights[i * 5 + static_cast<int>(j)] * std::exp(-d2 / 200.0);
    }
    EXPECT_NEAR(network[i], expected, 1e-13) << i;
  }
  RbfCompensatedCtcController bad(2);
  EXPECT_FALSE(bad.setListParameter("kp", {1.0, 2.0}));  // not a list parameter: left to the ParameterSet
  EXPECT_THROW(bad.setListParameter("centres", {0.5}), InputError);                  // one node
  EXPECT_THROW(bad.setListParameter("centres", {0.0, 0.0, 1.0}), InputError);        // not increasing
  EXPECT_THROW(bad.setListParameter("centres", {0.0, std::nan(""), 1.0}), InputError);
  EXPECT_THROW(bad.setListParameter("centres", std::vector<double>(65, 0.0)), InputError);
  EXPECT_EQ(bad.nodes(), kNeuralNodes);  // a refused list leaves the controller as it was
  // `nodes` set again afterwards (the gain panel's box): evenly spaced on [−span, span] with that count.
  uneven.parameters().set("nodes", 7.0);
  EXPECT_TRUE(torqueWith(uneven, sample.weights).isApprox(torqueWith(evenly, sample.weights), 1e-14));
}

TEST(HjiController, PrintedWeightLawKeepsTheNetworkSilent) {
  const TwoLinkArm arm = frictionlessArm();
  HjiNeuralController controller(2);
  controller.reset(arm);
  EXPECT_NE(controller.note().find("W = 0"), std::string::npos);
  Vector initial(controller.stateSize());
  controller.initialState(initial);
  EXPECT_EQ(initial.norm(), 0.0);
  const Sample sample;
  Vector torque(2), weightRate(controller.stateSize());
  controller.compute({0.0, sample.q, sample.qd, sample.desired, initial}, torque, weightRate);
  EXPECT_EQ(weightRate.norm(), 0.0);  // Ẇ = −LW = 0 at W = 0: W stays zero for all time
  controller.compute({0.0, sample.q, sample.qd, sample.desired, sample.weights}, torque, weightRate);
  EXPECT_NEAR((weightRate + 1500.0 * sample.weights).norm(), 0.0, 1e-9);
}

TEST(HjiController, SlidingVariableObeysTheClosedLoopOfC9) {
  // On the nominal plant, τ = M0 q̈_d + C0 q̇_d + G0 − ω + Wᵀσ − K s gives M0 ṡ + C0 s = Wᵀσ − K s with
  // K = 1/(2γ²) + 1/2 (C9); checked by evaluating ṡ = ë + α ė from the forward dynamics.
  const TwoLinkArm arm = frictionlessArm();
  HjiNeuralController controller(2);
  controller.reset(arm);
  const Sample sample;
  Vector torque(2), weightRate(controller.stateSize());
  controller.compute({0.0, sample.q, sample.qd, sample.desired, sample.weights}, torque, weightRate);
  DynamicsData data(2);
  arm.computeTerms(sample.q, sample.qd, data);
  arm.forwardDynamics(sample.q, sample.qd, torque, data);
  const double alpha = 20.0, gain = 1.0 / (2.0 * 0.05 * 0.05) + 0.5;
  const Vector e = sample.q - sample.desired.position, de = sample.qd - sample.desired.velocity;
  const Vector s = de + alpha * e;
  const Vector sdot = (data.acceleration - sample.desired.acceleration) + alpha * de;
  Vector sigma(kNeuralNodes);
  gaussianRbfLayer((Vector(4) << e, de).finished(), 1.5, 10.0, sigma);
  Vector network(2);
  for (int i = 0; i < 2; ++i) network[i] = sample.weights.segment(i * kNeuralNodes, kNeuralNodes).dot(sigma);
  const Vector lhs = data.mass * sdot + data.coriolis * s;
  const Vector rhs = network - gain * s;
  EXPECT_NEAR((lhs - rhs).norm(), 0.0, 1e-9 * rhs.norm());
}

TEST(HjiController, LyapunovWeightLawCancelsTheNetworkTerm) {
  // weight_law = 1: Ẇ = −L σ sᵀ, so with V = ½sᵀM0 s + tr(WᵀW)/(2L): V̇ = −K‖s‖² (uses Ṁ − 2C skew, E1).
  const TwoLinkArm arm = frictionlessArm();
  HjiNeuralController controller(2);
  controller.parameters().set("weight_law", 1.0);
  controller.reset(arm);
  const Sample sample;
  Vector torque(2), weightRate(controller.stateSize());
  controller.compute({0.0, sample.q, sample.qd, sample.desired, sample.weights}, torque, weightRate);
  DynamicsData data(2);
  arm.forwardDynamics(sample.q, sample.qd, torque, data);
  const double alpha = 20.0, gain = 1.0 / (2.0 * 0.05 * 0.05) + 0.5, rate = 1500.0;
  const Vector e = sample.q - sample.desired.position, de = sample.qd - sample.desired.velocity;
  const Vector s = de + alpha * e;
  const Vector sdot = (data.acceleration - sample.desired.acceleration) + alpha * de;
  // Ṁ along q̇ by central differences.
  const double h = 1e-6;
  Matrix plus(2, 2), minus(2, 2), mass(2, 2);
  arm.massMatrix(sample.q + h * sample.qd, plus);
  arm.massMatrix(sample.q - h * sample.qd, minus);
  arm.massMatrix(sample.q, mass);
  const Matrix massRate = (plus - minus) / (2.0 * h);
  const double vdot = s.dot(mass * sdot) + 0.5 * s.dot(massRate * s) + sample.weights.dot(weightRate) / rate;
  EXPECT_NEAR(vdot, -gain * s.squaredNorm(), 1e-6 * gain * s.squaredNorm());
  EXPECT_NE(controller.note().find("Lyapunov"), std::string::npos);
}

TEST(NeuralControllers, AreRegisteredWithTheirParameters) {
  for (const char* kind : {"hji_nn", "rbf_ctc"}) {
    bool found = false;
    for (const ControllerInfo& info : controllerKinds()) found = found || info.kind == kind;
    EXPECT_TRUE(found) << kind;
    auto controller = makeController(kind, 2);
    EXPECT_EQ(controller->stateSize(), 14);
    EXPECT_FALSE(controller->note().empty());
    EXPECT_EQ(controller->internalNames().size(), std::string(kind) == "hji_nn" ? 5u : 3u);
  }
  auto rbf = makeController("rbf_ctc", 2);
  EXPECT_DOUBLE_EQ(rbf->parameters().value("kp1"), 25.0);  // Table 4.1
  EXPECT_DOUBLE_EQ(rbf->parameters().value("kv2"), 10.0);
  EXPECT_DOUBLE_EQ(rbf->parameters().value("gamma_w"), 20.0);  // C10
  EXPECT_THROW(rbf->parameters().set("width", -1.0), InputError);
  auto hji = makeController("hji_nn", 2);
  EXPECT_DOUBLE_EQ(hji->parameters().value("gamma1"), 0.05);
  EXPECT_DOUBLE_EQ(hji->parameters().value("alpha2"), 20.0);
  EXPECT_DOUBLE_EQ(hji->parameters().value("L1"), 1500.0);
}

}  // namespace
}  // namespace armlab
