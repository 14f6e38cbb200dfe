#include "armlab/ik/adaptive_damping.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include "armlab/ik/closed_loop_ik.hpp"
#include "armlab/util/error.hpp"

namespace armlab {

double manipulabilityMeasure(const Matrix& jacobian) {
  // det of the smaller Gram matrix; LU rounds an exactly singular one to ±1e-17 or so, which must not reach sqrt.
  const Matrix gram = jacobian.rows() <= jacobian.cols() ? Matrix(jacobian * jacobian.transpose())
                                                         : Matrix(jacobian.transpose() * jacobian);
  const double determinant = gram.rows() == 0 ? 0.0 : gram.partialPivLu().determinant();
  return std::isfinite(determinant) ? std::sqrt(std::max(determinant, 0.0)) : 0.0;
}

double nakamuraDamping(double manipulability, double lambda0, double threshold) {
  return manipulability < threshold ? lambda0 * (1.0 - manipulability / threshold) : 0.0;
}

std::vector<std::vector<int>> FuzzyDampingRule::ruleTable() {
  // Z = 0, S = 1, M = 2, L = 3; rows w/w0 = S, M, L; columns ‖e‖/e0 = S, M, L (adaptive_damping.hpp).
  return {{2, 3, 3}, {0, 1, 2}, {0, 0, 1}};
}

namespace {

FuzzyPdInference dampingRuleBase() {
  const std::vector<TriangularMembership> sets = {{0.0, 0.0, 0.5}, {0.0, 0.5, 1.0}, {0.5, 1.0, 1.0}};
  return FuzzyPdInference(sets, sets, {0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0}, FuzzyDampingRule::ruleTable());
}

std::string text(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

}  // namespace

FuzzyDampingRule::FuzzyDampingRule(double lambdaMin, double lambdaMax, double manipulabilityThreshold,
                                   double errorScale)
    : lambdaMin_(lambdaMin), lambdaMax_(lambdaMax), threshold_(manipulabilityThreshold), errorScale_(errorScale),
      rules_(dampingRuleBase()) {
  require(std::isfinite(lambdaMin) && lambdaMin >= 0, "fuzzy damping: lambda_min = " + text(lambdaMin) + " must be ≥ 0");
  require(std::isfinite(lambdaMax) && lambdaMax > 0 && lambdaMax >= lambdaMin,
          "fuzzy damping: lambda_max = " + text(lambdaMax) + " must be positive and ≥ lambda_min");
  require(std::isfinite(manipulabilityThreshold) && manipulabilityThreshold > 0,
          "fuzzy damping: manipulability_threshold = " + text(manipulabilityThreshold) + " must be positive");
  require(std::isfinite(errorScale) && errorScale > 0,
          "fuzzy damping: error_scale = " + text(errorScale) + " must be positive");
}

double FuzzyDampingRule::damping(double manipulability, double errorNorm) const {
  // Inputs clipped to the universe [0, 1]; a NaN (never produced by manipulabilityMeasure) would fire nothing and
  // give F = 0, so λ = λmin stays inside the bounds even then.
  const auto unit = [](double value) { return std::isnan(value) ? 0.0 : std::clamp(value, 0.0, 1.0); };
  const double level = rules_.evaluate(unit(manipulability / threshold_), unit(errorNorm / errorScale_));
  return std::clamp(lambdaMin_ + (lambdaMax_ - lambdaMin_) * level, lambdaMin_, lambdaMax_);
}

double defaultManipulabilityThreshold(const KinematicChain& chain, const std::vector<TaskAxis>& axes) {
  std::mt19937_64 random(20261220);
  KinematicData data(chain);
  const auto m = static_cast<Eigen::Index>(axes.size());
  Vector values(m);
  Matrix jacobian(m, chain.dof());
  double largest = 0;
  for (int sample = 0; sample < 2000; ++sample) {
    const Vector q = sampleConfiguration(chain, random, true);
    taskCoordinates(chain, axes, q, data, values, jacobian);
    largest = std::max(largest, manipulabilityMeasure(jacobian));
  }
  require(largest > 0, "manipulability threshold: the task Jacobian of " + chain.name() + " is singular everywhere");
  return 0.1 * largest;
}

}  // namespace armlab
