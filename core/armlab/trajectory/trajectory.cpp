#include "armlab/trajectory/trajectory.hpp"

#include <cmath>
#include <numbers>

#include "armlab/util/error.hpp"
#include "armlab/util/expression.hpp"

namespace armlab {

namespace {

class SineSumTrajectory final : public Trajectory {
 public:
  SineSumTrajectory(std::vector<double> offsets, std::vector<std::vector<SineTerm>> terms, std::string description)
      : offsets_(std::move(offsets)), terms_(std::move(terms)), description_(std::move(description)) {
    require(!offsets_.empty() && offsets_.size() == terms_.size(),
            "trajectory: one offset and one term list per joint are required");
    for (const auto& joint : terms_)
      for (const auto& term : joint)
        require(std::isfinite(term.amplitude) && std::isfinite(term.frequency) && std::isfinite(term.phase),
                "trajectory: sine terms must be finite");
  }
  int dof() const override { return static_cast<int>(offsets_.size()); }
  std::string description() const override { return description_; }
  std::unique_ptr<Trajectory> clone() const override { return std::make_unique<SineSumTrajectory>(*this); }
  void evaluate(double t, TrajectorySample& sample) const override {
    for (int j = 0; j < dof(); ++j) {
      double q = offsets_[j], qd = 0.0, qdd = 0.0;
      for (const auto& term : terms_[j]) {
        const double angle = term.frequency * t + term.phase;
        const double s = std::sin(angle), c = std::cos(angle);
        q += term.amplitude * s;
        qd += term.amplitude * term.frequency * c;
        qdd -= term.amplitude * term.frequency * term.frequency * s;
      }
      sample.position[j] = q;
      sample.velocity[j] = qd;
      sample.acceleration[j] = qdd;
    }
  }

 private:
  std::vector<double> offsets_;
  std::vector<std::vector<SineTerm>> terms_;
  std::string description_;
};

class ExpressionTrajectory final : public Trajectory {
 public:
  explicit ExpressionTrajectory(const std::vector<std::string>& expressions) {
    require(!expressions.empty(), "trajectory: at least one expression is required");
    for (std::size_t j = 0; j < expressions.size(); ++j)
      joints_.emplace_back(expressions[j], "trajectory: joint " + std::to_string(j + 1));
  }
  int dof() const override { return static_cast<int>(joints_.size()); }
  std::string description() const override {
    std::string text = "expressions:";
    for (const auto& joint : joints_) text += " [" + joint.text() + "]";
    return text;
  }
  std::unique_ptr<Trajectory> clone() const override { return std::make_unique<ExpressionTrajectory>(*this); }
  void evaluate(double t, TrajectorySample& sample) const override {
    // 5-point central differences with h = 1e-3 s: truncation O(h⁴) and round-off ≈ ε/h² ≈ 2e-10 relative for
    // the acceleration (tests check both derivatives against analytic ones).
    constexpr double h = 1e-3;
    for (int j = 0; j < dof(); ++j) {
      const TimeExpression& f = joints_[j];
      const double fm2 = f(t - 2 * h), fm1 = f(t - h), f0 = f(t), fp1 = f(t + h), fp2 = f(t + 2 * h);
      sample.position[j] = f0;
      sample.velocity[j] = (fm2 - 8.0 * fm1 + 8.0 * fp1 - fp2) / (12.0 * h);
      sample.acceleration[j] = (-fm2 + 16.0 * fm1 - 30.0 * f0 + 16.0 * fp1 - fp2) / (12.0 * h * h);
    }
  }

 private:
  std::vector<TimeExpression> joints_;
};

}  // namespace

std::unique_ptr<Trajectory> makeSineSumTrajectory(const std::vector<double>& offsets,
                                                  const std::vector<std::vector<SineTerm>>& terms,
                                                  const std::string& description) {
  return std::make_unique<SineSumTrajectory>(offsets, terms, description);
}

std::unique_ptr<Trajectory> makeThesisTrajectory457() {
  constexpr double quarter = std::numbers::pi / 2.0;  // cos t = sin(t + π/2)
  return makeSineSumTrajectory({0.3, 0.3}, {{{0.1, 1.0, 0.0}}, {{0.1, 1.0, quarter}}},
                               "thesis (4.57): 0.3 + 0.1 sin t, 0.3 + 0.1 cos t");
}

std::unique_ptr<Trajectory> makeThesisTrajectory4103() {
  constexpr double quarter = std::numbers::pi / 2.0;
  return makeSineSumTrajectory({0.3, 0.4},
                               {{{0.1, 1.0, 0.0}, {0.3, 1.7, 0.0}, {0.2, 2.9, 0.0}},
                                {{0.1, 1.0, quarter}, {0.3, 2.9, quarter}, {0.2, 3.7, quarter}}},
                               "thesis (4.103)-(4.104)");
}

std::unique_ptr<Trajectory> makeThesisTrajectory525() {
  constexpr double twoPi = 2.0 * std::numbers::pi;
  return makeSineSumTrajectory({0.0, 0.0}, {{{1.0, twoPi, std::numbers::pi / 2.0}}, {{1.0, twoPi, 0.0}}},
                               "thesis (5.25)-(5.26): cos 2πt, sin 2πt");
}

std::unique_ptr<Trajectory> makeSetpointTrajectory(const Vector& setpoint) {
  require(setpoint.size() > 0 && setpoint.allFinite(), "trajectory: the set-point must be finite and non-empty");
  std::vector<double> offsets(setpoint.data(), setpoint.data() + setpoint.size());
  return makeSineSumTrajectory(offsets, std::vector<std::vector<SineTerm>>(offsets.size()), "set-point");
}

std::unique_ptr<Trajectory> makeExpressionTrajectory(const std::vector<std::string>& expressions) {
  return std::make_unique<ExpressionTrajectory>(expressions);
}

}  // namespace armlab
