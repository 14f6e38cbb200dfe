// Independent cross-check: the 2-link arm of (2.30), built from physical link parameters, against Orocos KDL's
// ChainDynParam (mass matrix, Coriolis vector, gravity) for a planar 2R chain in the x-y plane with gravity −y.
#include <gtest/gtest.h>

#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>

#include "armlab/model/two_link_arm.hpp"

namespace armlab {
namespace {

KDL::Chain planarChain(const TwoLinkPhysicalParameters& p) {
  KDL::Chain chain;
  for (int i = 0; i < 2; ++i) {
    // KDL expresses a segment's inertia in its tip frame (l along x from the joint), so the centre of mass sits at
    // lc − l; the rotational inertia is about the centre of mass, and only its z component matters in the plane.
    const KDL::RigidBodyInertia inertia(p.mass[i], KDL::Vector(p.centreOfMass[i] - p.length[i], 0, 0),
                                        KDL::RotationalInertia(0, 0, p.inertia[i], 0, 0, 0));
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ), KDL::Frame(KDL::Vector(p.length[i], 0, 0)), inertia));
  }
  return chain;
}

TEST(TwoLinkArmVersusKdl, MassCoriolisAndGravityAgree) {
  const auto physical = TwoLinkPhysicalParameters::thesisEquivalent();
  const TwoLinkArm arm(physical);
  const KDL::Chain chain = planarChain(physical);
  KDL::ChainDynParam kdl(chain, KDL::Vector(0, -physical.g, 0));
  KDL::JntArray q(2), qd(2), coriolisKdl(2), gravityKdl(2);
  KDL::JntSpaceInertiaMatrix massKdl(2);
  Matrix mass(2, 2), coriolis(2, 2);
  Vector gravity(2);
  for (int i = 0; i < 9; ++i) {
    for (int j = 0; j < 9; ++j) {
      q(0) = -2.0 + 0.5 * i;
      q(1) = -2.2 + 0.55 * j;
      qd(0) = 0.7 - 0.3 * j;
      qd(1) = -1.1 + 0.4 * i;
      ASSERT_GE(kdl.JntToMass(q, massKdl), 0);
      ASSERT_GE(kdl.JntToCoriolis(q, qd, coriolisKdl), 0);
      ASSERT_GE(kdl.JntToGravity(q, gravityKdl), 0);
      const Vector qv = Eigen::Vector2d(q(0), q(1)), qdv = Eigen::Vector2d(qd(0), qd(1));
      arm.massMatrix(qv, mass);
      arm.coriolisMatrix(qv, qdv, coriolis);
      arm.gravity(qv, gravity);
      const Vector coriolisTorque = coriolis * qdv;
      for (int r = 0; r < 2; ++r) {
        for (int c = 0; c < 2; ++c) EXPECT_NEAR(mass(r, c), massKdl(r, c), 1e-10);
        EXPECT_NEAR(coriolisTorque[r], coriolisKdl(r), 1e-10);
        EXPECT_NEAR(gravity[r], gravityKdl(r), 1e-10);
      }
    }
  }
}

}  // namespace
}  // namespace armlab
