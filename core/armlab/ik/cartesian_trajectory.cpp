#include "armlab/ik/cartesian_trajectory.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "armlab/util/error.hpp"

namespace armlab {

const char* toString(TaskAxis axis) {
  switch (axis) {
    case TaskAxis::x: return "x";
    case TaskAxis::y: return "y";
    case TaskAxis::z: return "z";
    case TaskAxis::yaw: return "yaw";
  }
  return "?";
}

namespace {

class SetpointTrajectory final : public CartesianTrajectory {
 public:
  SetpointTrajectory(std::vector<TaskAxis> axes, Vector point) : axes_(std::move(axes)), point_(std::move(point)) {}
  std::vector<TaskAxis> axes() const override { return axes_; }
  std::string description() const override { return "constant Cartesian set-point"; }
  void evaluate(double, VectorRef position, VectorRef velocity, VectorRef acceleration) const override {
    position = point_;
    velocity.setZero();
    acceleration.setZero();
  }
  std::unique_ptr<CartesianTrajectory> clone() const override { return std::make_unique<SetpointTrajectory>(*this); }

 private:
  std::vector<TaskAxis> axes_;
  Vector point_;
};

class ScaraThesisTrajectory final : public CartesianTrajectory {
 public:
  ScaraThesisTrajectory(const ScaraParameters& parameters, const ScaraTrajectoryConstants& constants, std::string text)
      : parameters_(parameters), k_(constants), text_(std::move(text)) {}
  std::vector<TaskAxis> axes() const override { return {TaskAxis::x, TaskAxis::y, TaskAxis::z, TaskAxis::yaw}; }
  std::string description() const override { return text_; }

  void evaluate(double t, VectorRef position, VectorRef velocity, VectorRef acceleration) const override {
    // a = θ1_d (link-1 angle), b = θ1_d + θ2_d (link-2 absolute angle), with exact derivatives.
    const double w = k_.frequency, A = k_.amplitude, c = k_.cosineAmplitude;
    const double a = k_.link1Offset + A * std::sin(w * t);
    const double da = A * w * std::cos(w * t);
    const double dda = -A * w * w * std::sin(w * t);
    const double b = k_.absoluteOffset + A * std::sin(w * t) + c * std::cos(t);
    const double db = da - c * std::sin(t);
    const double ddb = dda - c * std::cos(t);
    const double l1 = parameters_.l11, l2 = parameters_.l2;
    position << l1 * std::cos(a) + l2 * std::cos(b), l1 * std::sin(a) + l2 * std::sin(b), k_.zStart + k_.zRate * t, b;
    velocity << -l1 * std::sin(a) * da - l2 * std::sin(b) * db, l1 * std::cos(a) * da + l2 * std::cos(b) * db, k_.zRate,
        db;
    acceleration << -l1 * (std::cos(a) * da * da + std::sin(a) * dda) - l2 * (std::cos(b) * db * db + std::sin(b) * ddb),
        l1 * (-std::sin(a) * da * da + std::cos(a) * dda) + l2 * (-std::sin(b) * db * db + std::cos(b) * ddb), 0.0,
        ddb;
  }

  std::optional<Vector> referenceJoints(double t) const override {
    const double a = k_.link1Offset + k_.amplitude * std::sin(k_.frequency * t);
    const double b = k_.absoluteOffset + k_.amplitude * std::sin(k_.frequency * t) + k_.cosineAmplitude * std::cos(t);
    Vector q(4);
    // thesis E10: Z = L12 + d3 − L4, so d3 = z − L12 + L4.
    q << a, b - a, k_.zStart + k_.zRate * t - parameters_.l12 + parameters_.l4, 0.0;
    return q;
  }

  std::unique_ptr<CartesianTrajectory> clone() const override {
    return std::make_unique<ScaraThesisTrajectory>(*this);
  }

 private:
  ScaraParameters parameters_;
  ScaraTrajectoryConstants k_;
  std::string text_;
};

/// from + (to − from) s(t), s = (1 − cos(2πt/T))/2 on [0, T], 0 outside: out to `to` at T/2, back at T, then held.
class CartesianLineTrajectory final : public CartesianTrajectory {
 public:
  CartesianLineTrajectory(std::vector<TaskAxis> axes, Vector from, Vector to, double period)
      : axes_(std::move(axes)), from_(std::move(from)), to_(std::move(to)), period_(period) {}
  std::vector<TaskAxis> axes() const override { return axes_; }
  std::string description() const override { return "Cartesian line out and back (one pass of " + formatted(period_) + " s)"; }
  void evaluate(double t, VectorRef position, VectorRef velocity, VectorRef acceleration) const override {
    // One pass, then held at `from`: the time to converge after the pass is then the recovery time.
    const double omega = 2 * std::numbers::pi / period_;
    const bool moving = t >= 0 && t <= period_;
    const double s = moving ? 0.5 * (1 - std::cos(omega * t)) : 0.0;
    const double ds = moving ? 0.5 * omega * std::sin(omega * t) : 0.0;
    const double dds = moving ? 0.5 * omega * omega * std::cos(omega * t) : 0.0;
    position = from_ + s * (to_ - from_);
    velocity = ds * (to_ - from_);
    acceleration = dds * (to_ - from_);
  }
  std::unique_ptr<CartesianTrajectory> clone() const override {
    return std::make_unique<CartesianLineTrajectory>(*this);
  }

 private:
  static std::string formatted(double value) {
    std::ostringstream out;
    out << value;
    return out.str();
  }
  std::vector<TaskAxis> axes_;
  Vector from_, to_;
  double period_;
};

}  // namespace

std::unique_ptr<CartesianTrajectory> makeCartesianLine(const std::vector<TaskAxis>& axes, const Vector& from,
                                                       const Vector& to, double period) {
  require(!axes.empty(), "Cartesian line: no task axes");
  require(static_cast<int>(axes.size()) == from.size() && from.size() == to.size(),
          "Cartesian line: 'from' and 'to' need one value per task axis (" + std::to_string(axes.size()) + ")");
  require(from.allFinite() && to.allFinite(), "Cartesian line contains a non-finite value");
  require(std::isfinite(period) && period > 0, "Cartesian line: period must be positive");
  return std::make_unique<CartesianLineTrajectory>(axes, from, to, period);
}

std::unique_ptr<CartesianTrajectory> makeCartesianSetpoint(const std::vector<TaskAxis>& axes, const Vector& point) {
  require(!axes.empty(), "Cartesian set-point: no task axes");
  require(static_cast<int>(axes.size()) == point.size(),
          "Cartesian set-point: " + std::to_string(point.size()) + " values for " + std::to_string(axes.size()) +
              " task axes");
  require(point.allFinite(), "Cartesian set-point contains a non-finite value");
  return std::make_unique<SetpointTrajectory>(axes, point);
}

ScaraTrajectoryConstants scaraConstants349() { return {}; }

ScaraTrajectoryConstants scaraConstants356() {
  ScaraTrajectoryConstants constants;
  constants.cosineAmplitude = -std::numbers::pi / 6;  // (3.57): θ2_d = (π/6)(1 − cos t), zero at t = 2kπ (E12)
  constants.zRate = 1.1;                              // (3.58)
  return constants;
}

std::unique_ptr<CartesianTrajectory> makeScaraTrajectory(const ScaraTrajectoryConstants& constants,
                                                         const std::string& label, const ScaraParameters& parameters) {
  for (double value : {constants.link1Offset, constants.absoluteOffset, constants.amplitude, constants.frequency,
                       constants.cosineAmplitude, constants.zStart, constants.zRate})
    require(std::isfinite(value), "SCARA trajectory: every constant must be finite");
  return std::make_unique<ScaraThesisTrajectory>(parameters, constants, label);
}

std::unique_ptr<CartesianTrajectory> makeScaraTrajectory349(const ScaraParameters& parameters) {
  return makeScaraTrajectory(scaraConstants349(), "SCARA nonsingular, thesis (3.49)-(3.51)", parameters);
}

std::unique_ptr<CartesianTrajectory> makeScaraTrajectory356(const ScaraParameters& parameters) {
  return makeScaraTrajectory(scaraConstants356(), "SCARA singular pass, thesis (3.56)-(3.58) (E12: t = 2k pi)",
                             parameters);
}

}  // namespace armlab
