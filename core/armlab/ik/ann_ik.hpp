#pragma once
// The ANN IK baseline of thesis §3.3.5 / Table 3.3: a multilayer perceptron trained offline on forward-kinematics
// samples (task coordinates → joints) with a fixed seed, then used open-loop along a Cartesian reference.
#include <cstdint>
#include <random>
#include <vector>

#include "armlab/ik/cartesian_trajectory.hpp"
#include "armlab/ik/closed_loop_ik.hpp"
#include "armlab/kinematics/kinematic_chain.hpp"

namespace armlab {

struct MlpTrainingOptions {
  std::vector<int> hiddenLayers = {32, 32};  ///< tanh units per hidden layer; the output layer is linear
  int epochs = 200;
  int batchSize = 32;
  double learningRate = 2e-3;  ///< Adam step (β1 = 0.9, β2 = 0.999)
  std::uint64_t seed = 1;      ///< weight initialisation and mini-batch shuffling
};

/// A fully connected tanh network with inputs and outputs normalised to [−1, 1] by the training data's range.
class MultilayerPerceptron {
 public:
  /// Throws InputError on a non-positive layer size.
  MultilayerPerceptron(int inputs, const std::vector<int>& hiddenLayers, int outputs, std::uint64_t seed);
  /// Trains on the columns of `inputs` (inputs × N) and `targets` (outputs × N) with Adam on the mean squared
  /// error; returns the final training RMS error in target units, averaged over outputs.
  /// Throws InputError on mismatched sizes, fewer than 2 samples or non-finite data.
  double train(ConstMatrixRef inputs, ConstMatrixRef targets, const MlpTrainingOptions& options);
  /// Output for one input column.
  Vector predict(ConstVectorRef input) const;
  int inputSize() const { return inputSize_; }
  int outputSize() const { return outputSize_; }

 private:
  int inputSize_, outputSize_;
  std::vector<Matrix> weights_;
  std::vector<Vector> biases_;
  Vector inputCentre_, inputHalfRange_, outputCentre_, outputHalfRange_;
  std::mt19937_64 random_;
};

struct AnnIkOptions {
  Vector jointLower, jointUpper;  ///< sampling box of the training configurations (n each)
  int samples = 4000;
  MlpTrainingOptions training;
};

/// An MLP from task coordinates `axes` to joints, trained on FK of configurations drawn uniformly from the box.
class AnnIk {
 public:
  /// Throws InputError on a box of the wrong size, lower > upper, or fewer than 10 samples.
  AnnIk(const KinematicChain& chain, const std::vector<TaskAxis>& axes, const AnnIkOptions& options);
  Vector solve(ConstVectorRef taskValue) const { return network_.predict(taskValue); }
  double trainingRms() const { return trainingRms_; }
  /// RMS task-space error of FK(solve(x)) − x on fresh samples from the box (seeded), per axis.
  Vector validationTaskRms(int samples, std::uint64_t seed) const;

 private:
  KinematicChain chain_;
  std::vector<TaskAxis> axes_;
  AnnIkOptions options_;
  MultilayerPerceptron network_;
  double trainingRms_ = 0;
};

/// Open-loop ANN IK along `reference`: q(t) = net(x_d(t)), error x_d − FK(q), metrics as for the closed-loop
/// methods (q̇ by finite differences of consecutive samples). Only duration, step, recordInterval, startTime and
/// convergenceTolerance of `options` are used.
ClosedLoopRun runAnnIk(const KinematicChain& chain, const CartesianTrajectory& reference, const AnnIk& network,
                       const ClosedLoopOptions& options);

}  // namespace armlab
