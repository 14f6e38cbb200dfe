// Measurement noise and disturbances: reproducible bit for bit (C12), staged schedule (C11), (4.59).
#include <gtest/gtest.h>

#include <cmath>

#include "armlab/perturbation/disturbance.hpp"
#include "armlab/util/error.hpp"
#include "support.hpp"

namespace armlab {
namespace {

TEST(UniformNoise, SplitMix64MatchesTheReferenceSequence) {
  // Reference outputs of SplitMix64 (Steele, Lea & Flood 2014; Vigna's splitmix64.c) seeded with 0: the generator
  // advances its state by the golden gamma and mixes, which is splitmix64(state) here.
  EXPECT_EQ(UniformNoise::splitmix64(0), 0xE220A8397B1DCDAFull);
  EXPECT_EQ(UniformNoise::splitmix64(0x9E3779B97F4A7C15ull), 0x6E789E6AA1B965F4ull);
}

TEST(UniformNoise, BoundedCentredAndSeedDependent) {
  const UniformNoise noise(42, 0.015);
  double sum = 0.0, maxAbs = 0.0;
  const int samples = 100000;
  for (int k = 0; k < samples; ++k) {
    const double x = noise.sample(static_cast<std::uint64_t>(k), 0);
    sum += x;
    maxAbs = std::max(maxAbs, std::abs(x));
  }
  EXPECT_LE(maxAbs, 0.015);
  EXPECT_GT(maxAbs, 0.0149);
  EXPECT_NEAR(sum / samples, 0.0, 0.015 * 4.0 / std::sqrt(3.0 * samples));  // 4σ of the mean
  EXPECT_EQ(noise.sample(17, 1), UniformNoise(42, 0.015).sample(17, 1));
  EXPECT_NE(noise.sample(17, 1), UniformNoise(43, 0.015).sample(17, 1));
  EXPECT_NE(noise.sample(17, 0), noise.sample(17, 1));
}

TEST(UniformNoise, NoisyRunsAreReproducibleAndSeedDependent) {
  auto run = [](std::uint64_t seed) {
    auto setup = testing::twoLinkSetup("ctc", makeThesisTrajectory457(), {}, false);
    setup.positionNoise = UniformNoise(seed, 0.015);
    setup.config.duration = 1.0;
    Simulator simulator(std::move(setup));
    simulator.run();
    return simulator.recording().column(simulator.recording().torqueColumn(0)).values;
  };
  EXPECT_EQ(run(7), run(7));
  EXPECT_NE(run(7), run(8));
}

TEST(Disturbance, StagedScheduleOfC11) {
  const auto d = makeStagedDisturbanceC11(2);
  Vector tau(2);
  d->evaluate(1.0, tau);
  EXPECT_DOUBLE_EQ(tau[0], 3 * std::sin(1.0));
  d->evaluate(3.0, tau);
  EXPECT_DOUBLE_EQ(tau[1], 3 * std::sin(3.0) + 5 * std::sin(9.0));
  d->evaluate(6.0, tau);
  EXPECT_DOUBLE_EQ(tau[0], 3 * std::sin(6.0) + 5 * std::sin(18.0) + 4 * std::sin(30.0));
}

TEST(Disturbance, ThesisDisturbance459AndExpressions) {
  Vector tau(2);
  makeThesisDisturbance459(2)->evaluate(0.5, tau);
  EXPECT_DOUBLE_EQ(tau[0], 5 * std::sin(1.5));
  EXPECT_DOUBLE_EQ(tau[1], 5 * std::sin(1.5));
  makeExpressionDisturbance({"t > 1 ? 2 : 0", "-t"})->evaluate(2.0, tau);
  EXPECT_DOUBLE_EQ(tau[0], 2.0);
  EXPECT_DOUBLE_EQ(tau[1], -2.0);
  EXPECT_THROW(makeExpressionDisturbance({"2 +"}), InputError);
}

TEST(Disturbance, EntersTheDynamicsOnTheLeftOfEq220) {
  // A constant disturbance τ_d on a gravity-free, frictionless arm at rest under zero torque accelerates it by
  // −M⁻¹τ_d (with Coulomb friction p = 1 N·m the 1 N·m disturbance would not even break it loose).
  TwoLinkLumpedParameters frictionless;
  frictionless.viscous[0] = frictionless.viscous[1] = frictionless.coulomb[0] = frictionless.coulomb[1] = 0.0;
  auto setup =
      testing::twoLinkSetup("pid", makeSetpointTrajectory(Eigen::Vector2d::Zero()), {}, false, frictionless);
  for (const char* g : {"kp", "kd", "ki"}) setup.controller->parameters().setGroup(g, 0.0);
  setup.disturbance = makeExpressionDisturbance({"1", "0"});
  setup.config.step = 1e-4;
  setup.config.duration = 1e-3;
  Simulator simulator(std::move(setup));
  simulator.run();
  const TwoLinkArm arm(frictionless, false);
  Matrix mass(2, 2);
  arm.massMatrix(Vector::Zero(2), mass);
  const Vector expected = -mass.inverse() * Eigen::Vector2d(1.0, 0.0) * 1e-3;
  EXPECT_NEAR(simulator.velocity()[0], expected[0], 2e-5 * std::abs(expected[0]) + 1e-9);
  EXPECT_NEAR(simulator.velocity()[1], expected[1], 2e-5 * std::abs(expected[1]) + 1e-9);
}

}  // namespace
}  // namespace armlab
