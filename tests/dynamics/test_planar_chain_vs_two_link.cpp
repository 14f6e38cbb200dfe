// The thesis 2-link arm rebuilt as a DH chain must reproduce the closed form (2.30) of TwoLinkArm — M, N (Christoffel
// form, thesis E1), G (thesis E2), F (C2) and U — and the same perturbations (C1 per link and overall, C2, payload).
#include <gtest/gtest.h>

#include "armlab/model/robot_library.hpp"
#include "armlab/model/two_link_arm.hpp"

namespace armlab {
namespace {

void expectSameTerms(const DynamicsModel& closedForm, const DynamicsModel& chain, double tolerance) {
  DynamicsData expected(2), actual(2);
  for (int i = 0; i < 11; ++i) {
    for (int j = 0; j < 11; ++j) {
      const Vector q = Eigen::Vector2d(-3.0 + 0.6 * i, -3.1 + 0.62 * j);
      const Vector qd = Eigen::Vector2d(1.7 - 0.35 * j, -2.0 + 0.4 * i);  // includes q̇_i = 0 (sgn(0) = 0)
      closedForm.computeTerms(q, qd, expected);
      chain.computeTerms(q, qd, actual);
      EXPECT_LT((expected.mass - actual.mass).cwiseAbs().maxCoeff(), tolerance) << "q = " << q.transpose();
      EXPECT_LT((expected.coriolis - actual.coriolis).cwiseAbs().maxCoeff(), tolerance) << "q = " << q.transpose();
      EXPECT_LT((expected.gravity - actual.gravity).cwiseAbs().maxCoeff(), tolerance) << "q = " << q.transpose();
      EXPECT_LT((expected.friction - actual.friction).cwiseAbs().maxCoeff(), tolerance) << "q = " << q.transpose();
      EXPECT_NEAR(closedForm.potentialEnergy(q), chain.potentialEnergy(q), tolerance);
    }
  }
}

TEST(PlanarTwoLinkChain, ReproducesTwoLinkArmExactly) {
  const TwoLinkArm arm(TwoLinkPhysicalParameters::thesisEquivalent());
  expectSameTerms(arm, makePlanarTwoLinkChain(), 1e-10);
  // The lumped Table 2.2 arm, too: thesisEquivalent() maps back onto it.
  expectSameTerms(TwoLinkArm(TwoLinkLumpedParameters{}), makePlanarTwoLinkChain(), 1e-10);
  const TwoLinkArm horizontal(TwoLinkPhysicalParameters::thesisEquivalent(), false);  // C13
  expectSameTerms(horizontal, makePlanarTwoLinkChain(TwoLinkPhysicalParameters::thesisEquivalent(), false), 1e-10);
  const auto named = makeDynamicRobot("planar_2link_chain");
  expectSameTerms(arm, *named, 1e-10);
}

TEST(PlanarTwoLinkChain, PerturbationsMatchTwoLinkArm) {
  const TwoLinkArm arm(TwoLinkPhysicalParameters::thesisEquivalent());
  const auto chain = makePlanarTwoLinkChain();
  std::vector<ModelUncertainty> cases(5);
  cases[0].massPercent = 10.0;
  cases[1].linkMassPercent = {20.0, -30.0};
  cases[2].viscousPercent = 50.0;
  cases[2].coulombPercent = -20.0;
  cases[3].payloadMass = 2.0;
  cases[4].massPercent = 15.0;
  cases[4].linkMassPercent = {0.0, 10.0};
  cases[4].payloadMass = 0.5;
  cases[4].viscousPercent = -100.0;
  for (const auto& u : cases) expectSameTerms(*arm.perturbed(u), *chain.perturbed(u), 1e-10);
}

TEST(PlanarTwoLinkChain, OtherPhysicalParametersStillMatch) {
  TwoLinkPhysicalParameters p;
  p.mass[0] = 3.0;
  p.mass[1] = 1.5;
  p.length[0] = 0.7;
  p.length[1] = 0.4;
  p.centreOfMass[0] = 0.2;
  p.centreOfMass[1] = 0.3;
  p.inertia[0] = 0.12;
  p.inertia[1] = 0.05;
  p.viscous[0] = 0.4;
  p.coulomb[1] = 0.0;
  p.g = 9.81;
  expectSameTerms(TwoLinkArm(p), makePlanarTwoLinkChain(p), 1e-10);
}

}  // namespace
}  // namespace armlab
