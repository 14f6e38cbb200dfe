#include "armlab/ik/ann_ik.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "armlab/util/error.hpp"

namespace armlab {

MultilayerPerceptron::MultilayerPerceptron(int inputs, const std::vector<int>& hiddenLayers, int outputs,
                                           std::uint64_t seed)
    : inputSize_(inputs), outputSize_(outputs), random_(seed) {
  require(inputs > 0 && outputs > 0, "MLP: input and output sizes must be positive");
  std::vector<int> sizes = {inputs};
  for (int units : hiddenLayers) {
    require(units > 0, "MLP: hidden layer sizes must be positive");
    sizes.push_back(units);
  }
  sizes.push_back(outputs);
  for (std::size_t l = 1; l < sizes.size(); ++l) {
    // Glorot-normal initialisation, fixed seed.
    std::normal_distribution<double> normal(0.0, std::sqrt(2.0 / (sizes[l - 1] + sizes[l])));
    Matrix w(sizes[l], sizes[l - 1]);
    for (Eigen::Index i = 0; i < w.size(); ++i) w.data()[i] = normal(random_);
    weights_.push_back(w);
    biases_.push_back(Vector::Zero(sizes[l]));
  }
  inputCentre_ = Vector::Zero(inputs);
  inputHalfRange_ = Vector::Ones(inputs);
  outputCentre_ = Vector::Zero(outputs);
  outputHalfRange_ = Vector::Ones(outputs);
}

double MultilayerPerceptron::train(ConstMatrixRef inputs, ConstMatrixRef targets, const MlpTrainingOptions& options) {
  require(inputs.rows() == inputSize_ && targets.rows() == outputSize_, "MLP training data has the wrong row count");
  require(inputs.cols() == targets.cols() && inputs.cols() >= 2, "MLP training needs ≥ 2 matching samples");
  require(inputs.allFinite() && targets.allFinite(), "MLP training data contains a non-finite value");
  require(options.epochs > 0 && options.batchSize > 0 && options.learningRate > 0,
          "MLP training: epochs, batch size and learning rate must be positive");
  const auto normalisation = [](ConstMatrixRef data, Vector& centre, Vector& halfRange) {
    const Vector low = data.rowwise().minCoeff(), high = data.rowwise().maxCoeff();
    centre = 0.5 * (low + high);
    halfRange = (0.5 * (high - low)).cwiseMax(1e-9);
  };
  normalisation(inputs, inputCentre_, inputHalfRange_);
  normalisation(targets, outputCentre_, outputHalfRange_);
  const Matrix x = inputHalfRange_.cwiseInverse().asDiagonal() * (inputs.colwise() - inputCentre_);
  const Matrix y = outputHalfRange_.cwiseInverse().asDiagonal() * (targets.colwise() - outputCentre_);

  const std::size_t layers = weights_.size();
  std::vector<Matrix> mW(layers), vW(layers), gradW(layers), activations(layers + 1);
  std::vector<Vector> mB(layers), vB(layers), gradB(layers);
  for (std::size_t l = 0; l < layers; ++l) {
    mW[l] = vW[l] = Matrix::Zero(weights_[l].rows(), weights_[l].cols());
    mB[l] = vB[l] = Vector::Zero(biases_[l].size());
  }
  const double beta1 = 0.9, beta2 = 0.999, epsilon = 1e-8;
  long adamStep = 0;
  const auto count = static_cast<int>(x.cols());
  std::vector<int> order(static_cast<std::size_t>(count));
  std::iota(order.begin(), order.end(), 0);
  Matrix batchX, batchY, delta;
  for (int epoch = 0; epoch < options.epochs; ++epoch) {
    std::shuffle(order.begin(), order.end(), random_);
    for (int start = 0; start < count; start += options.batchSize) {
      const int size = std::min(options.batchSize, count - start);
      batchX.resize(inputSize_, size);
      batchY.resize(outputSize_, size);
      for (int c = 0; c < size; ++c) {
        batchX.col(c) = x.col(order[static_cast<std::size_t>(start + c)]);
        batchY.col(c) = y.col(order[static_cast<std::size_t>(start + c)]);
      }
      activations[0] = batchX;
      for (std::size_t l = 0; l < layers; ++l) {
        activations[l + 1] = (weights_[l] * activations[l]).colwise() + biases_[l];
        if (l + 1 < layers) activations[l + 1] = activations[l + 1].array().tanh();
      }
      delta = (activations[layers] - batchY) * (2.0 / size);  // ∂ mean squared error / ∂ output
      for (std::size_t l = layers; l-- > 0;) {
        gradW[l] = delta * activations[l].transpose();
        gradB[l] = delta.rowwise().sum();
        if (l > 0) {
          delta = (weights_[l].transpose() * delta).array() * (1.0 - activations[l].array().square());
        }
      }
      ++adamStep;
      const double correction1 = 1.0 - std::pow(beta1, static_cast<double>(adamStep));
      const double correction2 = 1.0 - std::pow(beta2, static_cast<double>(adamStep));
      for (std::size_t l = 0; l < layers; ++l) {
        mW[l] = beta1 * mW[l] + (1 - beta1) * gradW[l];
        vW[l] = beta2 * vW[l] + (1 - beta2) * gradW[l].cwiseAbs2();
        mB[l] = beta1 * mB[l] + (1 - beta1) * gradB[l];
        vB[l] = beta2 * vB[l] + (1 - beta2) * gradB[l].cwiseAbs2();
        weights_[l].array() -= options.learningRate * (mW[l].array() / correction1) /
                               ((vW[l].array() / correction2).sqrt() + epsilon);
        biases_[l].array() -= options.learningRate * (mB[l].array() / correction1) /
                              ((vB[l].array() / correction2).sqrt() + epsilon);
      }
    }
  }
  double squared = 0;
  for (int c = 0; c < count; ++c) squared += (predict(inputs.col(c)) - targets.col(c)).squaredNorm();
  return std::sqrt(squared / (static_cast<double>(count) * outputSize_));
}

Vector MultilayerPerceptron::predict(ConstVectorRef input) const {
  Vector activation = inputHalfRange_.cwiseInverse().cwiseProduct(input - inputCentre_);
  for (std::size_t l = 0; l < weights_.size(); ++l) {
    Vector next = weights_[l] * activation + biases_[l];
    if (l + 1 < weights_.size()) next = next.array().tanh();
    activation = std::move(next);
  }
  return outputCentre_ + outputHalfRange_.cwiseProduct(activation);
}

namespace {

Vector taskValue(const KinematicChain& chain, const std::vector<TaskAxis>& axes, ConstVectorRef q, KinematicData& data) {
  Vector value(static_cast<Eigen::Index>(axes.size()));
  Matrix jacobian(static_cast<Eigen::Index>(axes.size()), chain.dof());
  taskCoordinates(chain, axes, q, data, value, jacobian);
  return value;
}

Vector sampleBox(const Vector& lower, const Vector& upper, std::mt19937_64& random) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Vector q(lower.size());
  for (Eigen::Index i = 0; i < q.size(); ++i) q[i] = lower[i] + (upper[i] - lower[i]) * unit(random);
  return q;
}

Vector wrappedDifference(const std::vector<TaskAxis>& axes, const Vector& desired, const Vector& actual) {
  Vector difference = desired - actual;
  for (std::size_t k = 0; k < axes.size(); ++k) {
    if (axes[k] == TaskAxis::yaw) {
      const auto i = static_cast<Eigen::Index>(k);
      difference[i] = std::remainder(difference[i], 2 * std::numbers::pi);
    }
  }
  return difference;
}

}  // namespace

AnnIk::AnnIk(const KinematicChain& chain, const std::vector<TaskAxis>& axes, const AnnIkOptions& options)
    : chain_(chain), axes_(axes), options_(options),
      network_(static_cast<int>(axes.size()), options.training.hiddenLayers, chain.dof(), options.training.seed) {
  require(!axes.empty(), "ANN IK: no task axes");
  require(options.jointLower.size() == chain.dof() && options.jointUpper.size() == chain.dof(),
          "ANN IK: the sampling box needs one lower and one upper value per joint");
  require(options.jointLower.allFinite() && options.jointUpper.allFinite() &&
              (options.jointLower.array() <= options.jointUpper.array()).all(),
          "ANN IK: the sampling box must be finite with lower ≤ upper");
  require(options.samples >= 10, "ANN IK: at least 10 training samples");
  std::mt19937_64 random(options.training.seed + 17);
  KinematicData data(chain);
  Matrix inputs(static_cast<Eigen::Index>(axes.size()), options.samples), targets(chain.dof(), options.samples);
  for (int c = 0; c < options.samples; ++c) {
    targets.col(c) = sampleBox(options.jointLower, options.jointUpper, random);
    inputs.col(c) = taskValue(chain, axes, targets.col(c), data);
  }
  trainingRms_ = network_.train(inputs, targets, options.training);
}

Vector AnnIk::validationTaskRms(int samples, std::uint64_t seed) const {
  require(samples > 0, "ANN IK validation needs samples");
  std::mt19937_64 random(seed);
  KinematicData data(chain_);
  Vector squared = Vector::Zero(static_cast<Eigen::Index>(axes_.size()));
  for (int k = 0; k < samples; ++k) {
    const Vector x = taskValue(chain_, axes_, sampleBox(options_.jointLower, options_.jointUpper, random), data);
    const Vector error = wrappedDifference(axes_, x, taskValue(chain_, axes_, solve(x), data));
    squared += error.cwiseAbs2();
  }
  return (squared / samples).cwiseSqrt();
}

ClosedLoopRun runAnnIk(const KinematicChain& chain, const CartesianTrajectory& reference, const AnnIk& network,
                       const ClosedLoopOptions& options) {
  require(std::isfinite(options.duration) && options.duration > 0, "ANN IK run: duration must be positive");
  require(std::isfinite(options.step) && options.step > 0 && options.step <= options.duration,
          "ANN IK run: step must be positive and at most the duration");
  require(options.recordInterval >= options.step, "ANN IK run: recordInterval must be at least the step");
  const std::vector<TaskAxis> axes = reference.axes();
  const auto m = static_cast<Eigen::Index>(axes.size());
  const int n = chain.dof();
  KinematicData data(chain);
  const auto steps = static_cast<long>(std::llround(options.duration / options.step));
  ClosedLoopRecorder recorder(axes, n, options.startTime, options.step,
                              std::lround(options.recordInterval / options.step), options.convergenceTolerance);
  Vector xd(m), xdDot(m), xdDdot(m), previousQ(n);
  for (long k = 0; k <= steps; ++k) {
    const double t = options.startTime + static_cast<double>(k) * options.step;
    reference.evaluate(t, xd, xdDot, xdDdot);
    const Vector q = network.solve(xd);
    const Vector x = taskValue(chain, axes, q, data);
    const Vector qDot = k > 0 ? Vector((q - previousQ) / options.step) : Vector(Vector::Zero(n));
    recorder.observe(k, k == steps, q, qDot, x, xd, wrappedDifference(axes, xd, x));
    previousQ = q;
  }
  return recorder.finish();
}

}  // namespace armlab
