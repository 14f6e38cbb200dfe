// ANN IK baseline (thesis §3.3.5, Table 3.3): the MLP and its use as IK, kept small so it trains in a moment.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "armlab/ik/ann_ik.hpp"
#include "armlab/kinematics/models.hpp"
#include "armlab/util/error.hpp"

namespace armlab {
namespace {

MlpTrainingOptions smallTraining() {
  MlpTrainingOptions options;
  options.hiddenLayers = {16};
  options.epochs = 150;
  options.batchSize = 32;
  options.learningRate = 5e-3;
  options.seed = 3;
  return options;
}

TEST(MultilayerPerceptron, LearnsASmoothFunction) {
  Matrix inputs(1, 400), targets(1, 400);
  for (int c = 0; c < 400; ++c) {
    inputs(0, c) = -2.0 + 4.0 * c / 399.0;
    targets(0, c) = std::sin(inputs(0, c));
  }
  MultilayerPerceptron network(1, {16}, 1, 3);
  MlpTrainingOptions options = smallTraining();
  options.epochs = 500;
  const double rms = network.train(inputs, targets, options);
  EXPECT_LT(rms, 0.02);
  EXPECT_NEAR(network.predict((Vector(1) << 0.7).finished())[0], std::sin(0.7), 0.05);
}

TEST(MultilayerPerceptron, TrainingIsDeterministicForAFixedSeed) {
  Matrix inputs = Matrix::Random(2, 100), targets(1, 100);
  targets.row(0) = inputs.row(0).cwiseProduct(inputs.row(1));
  MultilayerPerceptron a(2, {8}, 1, 5), b(2, {8}, 1, 5);
  MlpTrainingOptions options = smallTraining();
  options.epochs = 20;
  a.train(inputs, targets, options);
  b.train(inputs, targets, options);
  const Vector probe = (Vector(2) << 0.3, -0.4).finished();
  EXPECT_EQ(a.predict(probe)[0], b.predict(probe)[0]);
}

TEST(AnnIk, PlanarArmInAnElbowUpBoxIsAccurateToAFewMillimetres) {
  // One IK branch (q2 ∈ [0.3, 2.0]) makes the map a function. The bound is what a 2-16-2 net trained for 150
  // epochs on 1500 samples achieves here (measured about 2–4 mm RMS); a broken trainer misses it by far.
  const KinematicChain chain = makePlanarTwoLink();
  AnnIkOptions options;
  options.jointLower = (Vector(2) << 0.2, 0.3).finished();
  options.jointUpper = (Vector(2) << 1.2, 2.0).finished();
  options.samples = 1500;
  options.training = smallTraining();
  const AnnIk network(chain, {TaskAxis::x, TaskAxis::y}, options);
  const Vector rms = network.validationTaskRms(500, 77);
  EXPECT_LT(rms.maxCoeff(), 0.02);
  EXPECT_GT(rms.maxCoeff(), 1e-6);  // an open-loop approximation, not an exact solver
}

TEST(AnnIk, RejectsBadInput) {
  const KinematicChain chain = makePlanarTwoLink();
  AnnIkOptions options;
  options.jointLower = Vector::Zero(3);
  options.jointUpper = Vector::Ones(3);
  EXPECT_THROW(AnnIk(chain, {TaskAxis::x, TaskAxis::y}, options), InputError);
  options.jointLower = Vector::Ones(2);
  options.jointUpper = Vector::Zero(2);
  EXPECT_THROW(AnnIk(chain, {TaskAxis::x, TaskAxis::y}, options), InputError);
  EXPECT_THROW(MultilayerPerceptron(0, {4}, 1, 1), InputError);
  MultilayerPerceptron network(2, {4}, 1, 1);
  EXPECT_THROW(network.train(Matrix::Zero(3, 10), Matrix::Zero(1, 10), MlpTrainingOptions{}), InputError);
}

}  // namespace
}  // namespace armlab
