#include "armlab/perturbation/disturbance.hpp"

#include <cmath>

#include "armlab/util/error.hpp"
#include "armlab/util/expression.hpp"

namespace armlab {

namespace {

class StagedSineDisturbance final : public Disturbance {
 public:
  StagedSineDisturbance(int dof, std::vector<StagedSineTerm> terms, std::vector<int> joints, std::string description)
      : dof_(dof), terms_(std::move(terms)), description_(std::move(description)) {
    require(dof > 0, "disturbance: the robot must have joints");
    for (const auto& term : terms_)
      require(std::isfinite(term.amplitude) && std::isfinite(term.frequency) && std::isfinite(term.phase) &&
                  std::isfinite(term.startTime),
              "disturbance: sine terms must be finite");
    active_.assign(dof, joints.empty());
    for (int j : joints) {
      require(j >= 0 && j < dof, "disturbance: joint index " + std::to_string(j + 1) + " out of range");
      active_[j] = true;
    }
  }
  std::string description() const override { return description_; }
  std::unique_ptr<Disturbance> clone() const override { return std::make_unique<StagedSineDisturbance>(*this); }
  void evaluate(double t, VectorRef torque) const override {
    double value = 0.0;
    for (const auto& term : terms_)
      if (t >= term.startTime) value += term.amplitude * std::sin(term.frequency * t + term.phase);
    for (int j = 0; j < dof_; ++j) torque[j] = active_[j] ? value : 0.0;
  }

 private:
  int dof_;
  std::vector<StagedSineTerm> terms_;
  std::vector<bool> active_;
  std::string description_;
};

class ExpressionDisturbance final : public Disturbance {
 public:
  explicit ExpressionDisturbance(const std::vector<std::string>& expressions) {
    require(!expressions.empty(), "disturbance: at least one expression is required");
    for (std::size_t j = 0; j < expressions.size(); ++j)
      joints_.emplace_back(expressions[j], "disturbance: joint " + std::to_string(j + 1));
  }
  std::string description() const override { return "expression disturbance"; }
  std::unique_ptr<Disturbance> clone() const override { return std::make_unique<ExpressionDisturbance>(*this); }
  void evaluate(double t, VectorRef torque) const override {
    for (std::size_t j = 0; j < joints_.size(); ++j) torque[static_cast<Eigen::Index>(j)] = joints_[j](t);
  }

 private:
  std::vector<TimeExpression> joints_;
};

}  // namespace

std::unique_ptr<Disturbance> makeStagedSineDisturbance(int dof, std::vector<StagedSineTerm> terms,
                                                       std::vector<int> joints, std::string description) {
  return std::make_unique<StagedSineDisturbance>(dof, std::move(terms), std::move(joints), std::move(description));
}

std::unique_ptr<Disturbance> makeThesisDisturbance459(int dof) {
  return makeStagedSineDisturbance(dof, {{5.0, 3.0, 0.0, 0.0}}, {}, "thesis (4.59): 5 sin 3t");
}

std::unique_ptr<Disturbance> makeStagedDisturbanceC11(int dof) {
  // §4.14, thesis C11: 3 sin t from 0 s, + 5 sin 3t from 2 s, + 4 sin 5t "three seconds later" (5 s).
  return makeStagedSineDisturbance(dof, {{3.0, 1.0, 0.0, 0.0}, {5.0, 3.0, 0.0, 2.0}, {4.0, 5.0, 0.0, 5.0}}, {},
                                   "staged (C11): 3 sin t, +5 sin 3t at 2 s, +4 sin 5t at 5 s");
}

std::unique_ptr<Disturbance> makeExpressionDisturbance(const std::vector<std::string>& expressions) {
  return std::make_unique<ExpressionDisturbance>(expressions);
}

double UniformNoise::sample(std::uint64_t k, std::uint64_t channel) const {
  if (amplitude_ == 0.0) return 0.0;
  const std::uint64_t bits = splitmix64(splitmix64(seed_ ^ (channel * 0xD1B54A32D192ED03ull)) + k);
  // Top 53 bits → [0, 1) exactly representable, then to [−a, a]: identical on every IEEE-754 platform.
  const double unit = static_cast<double>(bits >> 11) * 0x1.0p-53;
  return amplitude_ * (2.0 * unit - 1.0);
}

}  // namespace armlab
