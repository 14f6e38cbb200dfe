#include "armlab/model/two_link_arm.hpp"

#include <cmath>
#include <string>

#include "armlab/util/error.hpp"
#include "armlab/util/fast_trig.hpp"

namespace armlab {

TwoLinkPhysicalParameters TwoLinkPhysicalParameters::thesisEquivalent() {
  // Solve Table 2.2 for physical parameters (docs/models.md):
  //   l1 = ε/e1; link 2 a uniform rod: lc2 = l2/2, I2 = m2 l2²/12 ⇒ β = m2 l2²/3, e1 = m2 l2/2 ⇒ l2 = 3β/(2 e1);
  //   link 1: lc1 = l1/2, m1 from e2 = m1 lc1 + m2 l1, I1 from α = I1 + m1 lc1² + β + m2 l1².
  const TwoLinkLumpedParameters lumped;
  TwoLinkPhysicalParameters p;
  const double l1 = lumped.epsilon / lumped.e1;
  const double l2 = 3.0 * lumped.beta / (2.0 * lumped.e1);
  const double m2 = 2.0 * lumped.e1 / l2;
  const double lc1 = 0.5 * l1;
  const double m1 = (lumped.e2 - m2 * l1) / lc1;
  const double i1 = lumped.alpha - lumped.beta - m2 * l1 * l1 - m1 * lc1 * lc1;
  p.mass[0] = m1;
  p.mass[1] = m2;
  p.length[0] = l1;
  p.length[1] = l2;
  p.centreOfMass[0] = lc1;
  p.centreOfMass[1] = 0.5 * l2;
  p.inertia[0] = i1;
  p.inertia[1] = m2 * l2 * l2 / 12.0;
  p.g = lumped.g;
  return p;
}

TwoLinkLumpedParameters TwoLinkPhysicalParameters::toLumped() const {
  // Expanded forms under (2.30) and thesis E2.
  const double m1 = mass[0], m2 = mass[1], l1 = length[0], lc1 = centreOfMass[0], lc2 = centreOfMass[1];
  TwoLinkLumpedParameters lumped;
  lumped.alpha = inertia[0] + inertia[1] + m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2);
  lumped.beta = inertia[1] + m2 * lc2 * lc2;
  lumped.epsilon = m2 * l1 * lc2;
  lumped.e1 = m2 * lc2;
  lumped.e2 = m1 * lc1 + m2 * l1;
  lumped.g = g;
  for (int i = 0; i < 2; ++i) {
    lumped.viscous[i] = viscous[i];
    lumped.coulomb[i] = coulomb[i];
  }
  lumped.length1 = length[0];
  lumped.length2 = length[1];
  return lumped;
}

namespace {

void validate(const TwoLinkLumpedParameters& p) {
  auto finite = [](double x) { return std::isfinite(x); };
  require(finite(p.alpha) && finite(p.beta) && finite(p.epsilon) && finite(p.e1) && finite(p.e2) && finite(p.g),
          "two_link: parameters must be finite numbers");
  require(p.beta > 0.0, "two_link: beta must be > 0 (got " + std::to_string(p.beta) + ")");
  // M(q) is SPD for every q iff β > 0 and αβ − β² − ε² > 0 (det M at cos q2 = ±1, thesis E2).
  require(p.alpha * p.beta - p.beta * p.beta - p.epsilon * p.epsilon > 0.0,
          "two_link: alpha*beta - beta^2 - epsilon^2 must be > 0 so that M(q) is positive definite");
  for (int i = 0; i < 2; ++i) {
    require(finite(p.viscous[i]) && p.viscous[i] >= 0.0, "two_link: viscous friction v" + std::to_string(i + 1) +
                                                               " must be >= 0");
    require(finite(p.coulomb[i]) && p.coulomb[i] >= 0.0, "two_link: Coulomb friction p" + std::to_string(i + 1) +
                                                               " must be >= 0");
  }
  require(finite(p.length1) && p.length1 > 0.0 && finite(p.length2) && p.length2 > 0.0,
          "two_link: link lengths must be > 0");
}

void validate(const TwoLinkPhysicalParameters& p) {
  for (int i = 0; i < 2; ++i) {
    const std::string link = std::to_string(i + 1);
    require(std::isfinite(p.mass[i]) && p.mass[i] > 0.0, "two_link: m" + link + " must be > 0");
    require(std::isfinite(p.length[i]) && p.length[i] > 0.0, "two_link: l" + link + " must be > 0");
    require(std::isfinite(p.centreOfMass[i]) && p.centreOfMass[i] >= 0.0, "two_link: lc" + link + " must be >= 0");
    require(std::isfinite(p.inertia[i]) && p.inertia[i] >= 0.0, "two_link: I" + link + " must be >= 0");
  }
}

}  // namespace

TwoLinkArm::TwoLinkArm(const TwoLinkLumpedParameters& parameters, bool gravityOn)
    : lumped_(parameters), gravityOn_(gravityOn), gravityScale_(gravityOn ? parameters.g : 0.0) {
  validate(lumped_);
}

TwoLinkArm::TwoLinkArm(const TwoLinkPhysicalParameters& parameters, bool gravityOn)
    : lumped_((validate(parameters), parameters.toLumped())),
      physical_(parameters),
      gravityOn_(gravityOn),
      gravityScale_(gravityOn ? parameters.g : 0.0) {
  validate(lumped_);
}

namespace {
struct Trig {
  double c1, s1, c2, s2;
};
// The plant and the controller's nominal model are evaluated at the same q at every RK4 stage when the feedback is
// noise-free: a one-entry, per-thread memo of the trigonometry (keyed on the values of q) halves the sin/cos
// calls, which dominate the step (bench/core, callgrind). Results are bit-identical with or without it. Every term
// below takes its sin/cos from here, so M, N, G of the separate accessors equal computeTerms' bit for bit.
// The result is built in registers and returned from them, never re-read from the memo: re-reading it loaded with
// 16-byte moves what had just been stored with 8-byte ones, a store-forwarding stall that was a third of a CTC step
// (perf annotate of bench/core). A hit reads the memo field by field for the same reason: a copy of the struct
// read it with 16-byte moves (issue 16). A NaN compares unequal to everything, so a NaN q is never served from the
// memo. The memo uses the initial-exec TLS model (armlab_core is a static library, linked into executables only): the
// default model's access is a __tls_get_addr call to the compiler, which spilled the sin/cos registers around it,
// even though the linker relaxes the call to one %fs-relative move.
[[gnu::always_inline]] inline Trig trigonometry(ConstVectorRef q) {
  struct TrigMemo {
    double q0 = 0.0, q1 = 0.0;
    Trig trig{1.0, 0.0, 1.0, 0.0};
  };
  [[gnu::tls_model("initial-exec")]] static thread_local TrigMemo memo;
  const double q0 = q[0], q1 = q[1];
  if (q0 == memo.q0 && q1 == memo.q1) return Trig{memo.trig.c1, memo.trig.s1, memo.trig.c2, memo.trig.s2};
  const SinCos first = sinCos(q0), second = sinCos(q1);  // armlab/util/fast_trig.hpp
  const Trig trig{first.cos, first.sin, second.cos, second.sin};
  memo.q0 = q0;
  memo.q1 = q1;
  memo.trig = trig;
  return trig;
}

// The scalar terms of (2.30) at (q, q̇): M's three entries, b = ε sin q2 of the Christoffel N (thesis E1), G, F and
// the bias N q̇ + G + F. computeTerms stores them; forwardDynamics uses them in registers.
struct ArmTerms {
  double m00, m01, m11, b, gravity0, gravity1, friction0, friction1, bias0, bias1;
};
[[gnu::always_inline]] inline ArmTerms armTerms(const TwoLinkLumpedParameters& p, double gravityScale, ConstVectorRef q,
                                                ConstVectorRef qd) {
  const auto [c1, s1, c2, s2] = trigonometry(q);
  const double c12 = c1 * c2 - s1 * s2;  // cos(q1 + q2)
  ArmTerms t{};
  t.m00 = p.alpha + 2.0 * p.epsilon * c2;
  t.m01 = p.beta + p.epsilon * c2;
  t.m11 = p.beta;
  t.b = p.epsilon * s2;
  t.gravity0 = gravityScale * (p.e1 * c12 + p.e2 * c1);
  t.gravity1 = gravityScale * p.e1 * c12;
  t.friction0 = p.viscous[0] * qd[0] + p.coulomb[0] * signum(qd[0]);
  t.friction1 = p.viscous[1] * qd[1] + p.coulomb[1] * signum(qd[1]);
  // N = [[−b q̇2, −b (q̇1 + q̇2)], [b q̇1, 0]]
  t.bias0 = (-t.b * qd[1]) * qd[0] + (-t.b * (qd[0] + qd[1])) * qd[1] + t.gravity0 + t.friction0;
  t.bias1 = (t.b * qd[0]) * qd[0] + t.gravity1 + t.friction1;
  return t;
}
}  // namespace

void TwoLinkArm::massMatrix(ConstVectorRef q, MatrixRef mass) const {
  const double c2 = trigonometry(q).c2;
  mass(0, 0) = lumped_.alpha + 2.0 * lumped_.epsilon * c2;
  mass(0, 1) = mass(1, 0) = lumped_.beta + lumped_.epsilon * c2;
  mass(1, 1) = lumped_.beta;
}

void TwoLinkArm::coriolisMatrix(ConstVectorRef q, ConstVectorRef qd, MatrixRef coriolis) const {
  // thesis E1: the printed N = [[−2b q̇2, −b q̇2], [b q̇1, 0]] has the right product N q̇ but Ṁ − 2N is not skew;
  // the Christoffel form below is, and SMC/adaptive laws use N q̇_r, where the choice matters.
  const double b = lumped_.epsilon * trigonometry(q).s2;
  coriolis(0, 0) = -b * qd[1];
  coriolis(0, 1) = -b * (qd[0] + qd[1]);
  coriolis(1, 0) = b * qd[0];
  coriolis(1, 1) = 0.0;
}

void TwoLinkArm::gravity(ConstVectorRef q, VectorRef gravity) const {
  const auto [c1, s1, c2, s2] = trigonometry(q);
  const double c12 = c1 * c2 - s1 * s2;
  gravity[0] = gravityScale_ * (lumped_.e1 * c12 + lumped_.e2 * c1);
  gravity[1] = gravityScale_ * lumped_.e1 * c12;
}

void TwoLinkArm::friction(ConstVectorRef qd, VectorRef friction) const {
  for (int i = 0; i < 2; ++i) friction[i] = lumped_.viscous[i] * qd[i] + lumped_.coulomb[i] * signum(qd[i]);
}

void TwoLinkArm::computeTerms(ConstVectorRef q, ConstVectorRef qd, DynamicsData& data) const {
  // Same terms as the generic path, with shared trigonometry: this is the integrator's inner loop.
  const ArmTerms t = armTerms(lumped_, gravityScale_, q, qd);
  data.mass(0, 0) = t.m00;
  data.mass(0, 1) = data.mass(1, 0) = t.m01;
  data.mass(1, 1) = t.m11;
  data.coriolis(0, 0) = -t.b * qd[1];
  data.coriolis(0, 1) = -t.b * (qd[0] + qd[1]);
  data.coriolis(1, 0) = t.b * qd[0];
  data.coriolis(1, 1) = 0.0;
  data.gravity[0] = t.gravity0;
  data.gravity[1] = t.gravity1;
  data.friction[0] = t.friction0;
  data.friction[1] = t.friction1;
  data.bias[0] = t.bias0;
  data.bias[1] = t.bias1;
}

// The two laws' torques without storing the terms into DynamicsData and reading them back through the generic
// matrix loops: the same operations in the same order as DynamicsModel's defaults (bias, then each row of M q̈
// summed from 0.0 and added: small_matrix.hpp's multiplyAddInto), so the results are bit for bit those of the
// defaults (tests/core/test_two_link_arm.cpp), at about half the instructions of a CTC stage's law.
void TwoLinkArm::inverseDynamics(ConstVectorRef q, ConstVectorRef qd, ConstVectorRef qdd, DynamicsData&,
                                 VectorRef torque) const {
  const JointPair tau = inverseDynamics(q, qd, qdd[0], qdd[1]);
  torque[0] = tau.first;
  torque[1] = tau.second;
}

TwoLinkArm::JointPair TwoLinkArm::inverseDynamics(ConstVectorRef q, ConstVectorRef qd, double a0, double a1) const {
  const ArmTerms t = armTerms(lumped_, gravityScale_, q, qd);
  double row0 = 0.0, row1 = 0.0;
  row0 += t.m00 * a0;
  row0 += t.m01 * a1;
  row1 += t.m01 * a0;
  row1 += t.m11 * a1;
  return {t.bias0 + row0, t.bias1 + row1};
}

void TwoLinkArm::referenceTorque(ConstVectorRef q, ConstVectorRef qd, ConstVectorRef qdr, ConstVectorRef qddr,
                                 DynamicsData&, VectorRef torque) const {
  const JointPair tau = referenceTorque(q, qd, {qdr[0], qdr[1]}, {qddr[0], qddr[1]});
  torque[0] = tau.first;
  torque[1] = tau.second;
}

TwoLinkArm::JointPair TwoLinkArm::referenceTorque(ConstVectorRef q, ConstVectorRef qd, JointPair qdr,
                                                  JointPair qddr) const {
  // G + F, then M q̈_r, then N q̇_r with the Christoffel N (thesis E1), as DynamicsModel::referenceTorque.
  const ArmTerms t = armTerms(lumped_, gravityScale_, q, qd);
  const double r0 = qdr.first, r1 = qdr.second, a0 = qddr.first, a1 = qddr.second;
  const double n00 = -t.b * qd[1], n01 = -t.b * (qd[0] + qd[1]), n10 = t.b * qd[0], n11 = 0.0;
  double tau0 = t.gravity0 + t.friction0, tau1 = t.gravity1 + t.friction1;
  double mass0 = 0.0, mass1 = 0.0, coriolis0 = 0.0, coriolis1 = 0.0;
  mass0 += t.m00 * a0;
  mass0 += t.m01 * a1;
  mass1 += t.m01 * a0;
  mass1 += t.m11 * a1;
  tau0 += mass0;
  tau1 += mass1;
  coriolis0 += n00 * r0;
  coriolis0 += n01 * r1;
  coriolis1 += n10 * r0;
  coriolis1 += n11 * r1;
  return {tau0 + coriolis0, tau1 + coriolis1};
}

void TwoLinkArm::forwardDynamics(ConstVectorRef q, ConstVectorRef qd, ConstVectorRef torque,
                                 DynamicsData& data) const {
  // The integrator's plant call needs only q̈: only `data.acceleration` is written (dynamics_model.hpp allows it).
  const ArmTerms t = armTerms(lumped_, gravityScale_, q, qd);
  // Closed-form 2×2 solve (Cramer); det M > 0 by validate().
  const double r0 = torque[0] - t.bias0, r1 = torque[1] - t.bias1;
  const double inverseDet = 1.0 / (t.m00 * t.m11 - t.m01 * t.m01);
  data.acceleration[0] = (t.m11 * r0 - t.m01 * r1) * inverseDet;
  data.acceleration[1] = (t.m00 * r1 - t.m01 * r0) * inverseDet;
}

double TwoLinkArm::potentialEnergy(ConstVectorRef q) const {
  // G = ∂U/∂q with U = g (e2 sin q1 + e1 sin(q1 + q2)).
  return gravityScale_ * (lumped_.e2 * std::sin(q[0]) + lumped_.e1 * std::sin(q[0] + q[1]));
}

std::unique_ptr<DynamicsModel> TwoLinkArm::perturbed(const ModelUncertainty& u) const {
  const double viscousScale = 1.0 + u.viscousPercent / 100.0;
  const double coulombScale = 1.0 + u.coulombPercent / 100.0;
  validateUncertainty(u, 2);
  bool perLink = false;
  for (double x : u.linkMassPercent) perLink = perLink || x != 0.0;

  TwoLinkLumpedParameters lumped;
  if (perLink || physical_) {
    require(physical_.has_value() || !perLink,
            "perturbation: link_mass_percent needs physical link parameters (robot.parameter_form = \"physical\"); "
            "Table 2.2's lumped values mix m1 and m2 (thesis C1)");
    TwoLinkPhysicalParameters p = *physical_;
    for (int i = 0; i < 2; ++i) {
      const double scale = linkMassScale(u, i);
      // thesis C1: each link's inertia scales with its mass.
      p.mass[i] *= scale;
      p.inertia[i] *= scale;
      p.viscous[i] *= viscousScale;
      p.coulomb[i] *= coulombScale;
    }
    lumped = p.toLumped();
  } else {
    // thesis C1: with inertia scaling with mass, all five lumped parameters scale by (1 + x/100).
    const double scale = 1.0 + u.massPercent / 100.0;
    lumped = lumped_;
    lumped.alpha *= scale;
    lumped.beta *= scale;
    lumped.epsilon *= scale;
    lumped.e1 *= scale;
    lumped.e2 *= scale;
    for (int i = 0; i < 2; ++i) {
      lumped.viscous[i] *= viscousScale;
      lumped.coulomb[i] *= coulombScale;
    }
  }
  if (u.payloadMass > 0.0) {
    // A point mass m at the tip (distance l2 from joint 2) adds m(l1² + l2²) to α, m l2² to β, m l1 l2 to ε,
    // m l2 to e1 and m l1 to e2 (the expanded forms of (2.30) with lc2 → l2 for the point mass).
    const double m = u.payloadMass, l1 = lumped.length1, l2 = lumped.length2;
    lumped.alpha += m * (l1 * l1 + l2 * l2);
    lumped.beta += m * l2 * l2;
    lumped.epsilon += m * l1 * l2;
    lumped.e1 += m * l2;
    lumped.e2 += m * l1;
  }
  return std::make_unique<TwoLinkArm>(lumped, gravityOn_);
}

}  // namespace armlab
