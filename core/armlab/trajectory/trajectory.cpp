#include "armlab/trajectory/trajectory.hpp"

#include <cmath>
#include <cstring>
#include <limits>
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
  std::unique_ptr<TrajectoryGridSampler> gridSampler(double spacing) const override;
  const std::vector<double>& offsets() const { return offsets_; }
  const std::vector<std::vector<SineTerm>>& terms() const { return terms_; }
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

// A sum of sines on a uniform grid: the phase θ_k = ω k Δ + φ of each term advances by the rotation
// (sin, cos)(θ + ωΔ) = (s cos ωΔ + c sin ωΔ, c cos ωΔ − s sin ωΔ): a few multiplications instead of a sin and a cos,
// which made the trajectory a third of an RK4 step (three half-step points per step, six terms for (4.103)).
// Rounding grows by about one ulp per rotation, so the phase is recomputed exactly at every multiple of kExactEvery
// and on a jump back or more than kExactEvery ahead: samples agree with evaluate(k·Δ) to a few ulps of the angle ωt
// (< 4e-13 over 100 s, tested). A sample depends only on k (and on the last jump), not on which points in between
// were asked for: a short step ahead rotates through the points it skips.
//
// `Lanes` joints are worked on side by side, each in its own lane of a `Real` (double, or two doubles in one SSE
// register): with two, joint 2g and 2g + 1 are lanes 0 and 1 of group g, their i-th terms side by side. A lane
// performs exactly the scalar operations, in the same order (IEEE arithmetic is per lane), so both forms give the
// same samples bit for bit (tests/core/test_trajectory.cpp); the paired form does (4.103)'s two joints in half the
// arithmetic instructions (issue 16: the sampler was 12 % of a CTC run). It needs the paired joints to have the
// same number of terms; otherwise one joint per group. `Terms` > 0 says every group has that many terms, fixed at
// compile time so that the loop over them unrolls (the thesis trajectories have one or three per joint); 0, any.
using PairOfDoubles = double __attribute__((vector_size(2 * sizeof(double))));
inline double laneOf(double x, int) { return x; }
inline double laneOf(PairOfDoubles x, int i) { return x[i]; }
inline void setLane(double& x, int, double value) { x = value; }
inline void setLane(PairOfDoubles& x, int i, double value) { x[i] = value; }

template <typename Real, int Lanes, int Terms>
class SineSumGridSampler final : public TrajectoryGridSampler {
 public:
  static constexpr std::int64_t kExactEvery = 64;

  SineSumGridSampler(const SineSumTrajectory& trajectory, double spacing) : spacing_(spacing) {
    const auto& terms = trajectory.terms();
    for (std::size_t first = 0; first < terms.size(); first += Lanes) {
      Real offset{};
      for (int lane = 0; lane < Lanes; ++lane) setLane(offset, lane, trajectory.offsets()[first + lane]);
      offsets_.push_back(offset);
      for (std::size_t i = 0; i < terms[first].size(); ++i) {
        Phase phase;
        for (int lane = 0; lane < Lanes; ++lane) {
          const SineTerm& term = terms[first + lane][i];
          setLane(phase.amplitude, lane, term.amplitude);
          setLane(phase.frequency, lane, term.frequency);
          setLane(phase.phase, lane, term.phase);
          setLane(phase.velocityScale, lane, term.amplitude * term.frequency);
          setLane(phase.accelerationScale, lane, term.amplitude * term.frequency * term.frequency);
          setLane(phase.stepCos, lane, std::cos(term.frequency * spacing));
          setLane(phase.stepSin, lane, std::sin(term.frequency * spacing));
          setLane(phase.sin, lane, 0.0);
          setLane(phase.cos, lane, 1.0);
        }
        phases_.push_back(phase);
      }
      groupEnd_.push_back(phases_.size());
    }
  }

  void sample(std::int64_t k, TrajectorySample& sample) override {
    if (k != current_) {
      if (k == current_ + 1 && floorModulo(k, kExactEvery) != 0) {  // the next point: RK4's walk
        current_ = k;
        accumulate<true>(sample);  // the rotation and the sums in one pass over the phases
        return;
      }
      if (k > current_ && k <= current_ + kExactEvery) {  // (not k − current_: current_ starts at INT64_MIN)
        // A short walk forward: the phases a walk through every point in between would hold, bit for bit. The
        // sampled-mode simulator asks for the step points 2k only and so gets the every-stage run's samples (two
        // rotations instead of 12 libm calls for (4.103)); the points skipped cost a rotation each.
        std::int64_t from = current_;
        const std::int64_t lastExact = k - floorModulo(k, kExactEvery);
        if (lastExact > current_) {
          setExact(lastExact);
          from = lastExact;
        }
        current_ = k;
        if (from == k) {  // k is the exact point itself
          accumulate<false>(sample);
          return;
        }
        for (std::int64_t i = from + 1; i < k; ++i) rotateOnce();
        accumulate<true>(sample);  // the last rotation with the sums
        return;
      }
      setExact(k);
      current_ = k;
    }
    accumulate<false>(sample);
  }

 private:
  // The sample from the phases, after advancing each by one rotation first if `rotate` (the same operations as
  // rotateOnce() then a separate sum, in one pass: the sums read sin and cos from registers).
  template <bool rotate>
  void accumulate(TrajectorySample& sample) {
    // Per group, accumulated in locals: the stores into the sample cannot then alias the phases being read.
    Phase* phase = phases_.data();
    double* position = sample.position.data();
    double* velocity = sample.velocity.data();
    double* acceleration = sample.acceleration.data();
    for (std::size_t g = 0, groups = offsets_.size(); g < groups; ++g) {
      Real q = offsets_[g], qd{}, qdd{};
      const Phase* end = Terms > 0 ? phase + Terms : phases_.data() + groupEnd_[g];
      for (int i = 0; Terms > 0 ? i < Terms : phase != end; ++i, ++phase) {
        Real sin = phase->sin, cos = phase->cos;
        if constexpr (rotate) {
          rotateByOneStep(*phase, sin, cos);
          phase->sin = sin;
          phase->cos = cos;
        }
        q += phase->amplitude * sin;
        qd += phase->velocityScale * cos;
        qdd -= phase->accelerationScale * sin;
      }
      std::memcpy(position + Lanes * g, &q, sizeof(Real));
      std::memcpy(velocity + Lanes * g, &qd, sizeof(Real));
      std::memcpy(acceleration + Lanes * g, &qdd, sizeof(Real));
    }
  }

  // k mod m in [0, m), also for k < 0 (a grid may be asked for points before its origin).
  static std::int64_t floorModulo(std::int64_t k, std::int64_t m) {
    const std::int64_t r = k % m;
    return r < 0 ? r + m : r;
  }
  void rotateOnce() {
    for (Phase& p : phases_) rotateByOneStep(p, p.sin, p.cos);
  }
  void setExact(std::int64_t k) {
    for (Phase& p : phases_) {
      for (int lane = 0; lane < Lanes; ++lane) {
        const double angle =
            laneOf(p.frequency, lane) * (static_cast<double>(k) * spacing_) + laneOf(p.phase, lane);
        setLane(p.sin, lane, std::sin(angle));
        setLane(p.cos, lane, std::cos(angle));
      }
    }
  }
  // The fields a sample reads, side by side (one or two cache lines per term, or per pair of terms).
  struct Phase {
    Real sin, cos;
    Real stepCos, stepSin;
    Real amplitude, velocityScale, accelerationScale;
    Real frequency, phase;
  };
  // (sin, cos) of the angle one grid step on: the angle-sum formulas with the phase's step sine and cosine. Both
  // are computed from the values passed before either is written (they may be the phase's own fields).
  [[gnu::always_inline]] static void rotateByOneStep(const Phase& p, Real& sin, Real& cos) {
    const Real s = sin * p.stepCos + cos * p.stepSin;
    const Real c = cos * p.stepCos - sin * p.stepSin;
    sin = s;
    cos = c;
  }
  double spacing_;
  std::vector<Real> offsets_;          // per group
  std::vector<Phase> phases_;          // group by group
  std::vector<std::size_t> groupEnd_;  // one past group g's last phase
  std::int64_t current_ = std::numeric_limits<std::int64_t>::min();
};

std::unique_ptr<TrajectoryGridSampler> SineSumTrajectory::gridSampler(double spacing) const {
  require(std::isfinite(spacing) && spacing > 0.0, "trajectory: the grid spacing must be > 0");
  bool paired = terms_.size() % 2 == 0;
  for (std::size_t j = 0; paired && j < terms_.size(); j += 2) paired = terms_[j].size() == terms_[j + 1].size();
  bool sameCount = true;
  for (const auto& joint : terms_) sameCount = sameCount && joint.size() == terms_.front().size();
  const std::size_t count = sameCount && !terms_.empty() ? terms_.front().size() : 0;
  if (paired && count == 3) return std::make_unique<SineSumGridSampler<PairOfDoubles, 2, 3>>(*this, spacing);
  if (paired && count == 1) return std::make_unique<SineSumGridSampler<PairOfDoubles, 2, 1>>(*this, spacing);
  if (paired) return std::make_unique<SineSumGridSampler<PairOfDoubles, 2, 0>>(*this, spacing);
  return std::make_unique<SineSumGridSampler<double, 1, 0>>(*this, spacing);
}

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

// Any trajectory: evaluate at k·spacing, remembering the last two samples (RK4's t + h/2 is asked for twice and
// its t + h starts the next step, so this saves three of every five evaluations).
class EvaluatingGridSampler final : public TrajectoryGridSampler {
 public:
  EvaluatingGridSampler(const Trajectory& trajectory, double spacing) : trajectory_(trajectory), spacing_(spacing) {
    for (Slot& slot : slots_) slot.sample = TrajectorySample(trajectory.dof());
  }
  void sample(std::int64_t k, TrajectorySample& sample) override {
    for (const Slot& slot : slots_) {
      if (slot.k == k) {
        sample = slot.sample;
        return;
      }
    }
    Slot& slot = slots_[next_];
    next_ ^= 1;
    trajectory_.evaluate(static_cast<double>(k) * spacing_, slot.sample);
    slot.k = k;
    sample = slot.sample;
  }

 private:
  struct Slot {
    std::int64_t k = std::numeric_limits<std::int64_t>::min();
    TrajectorySample sample;
  };
  const Trajectory& trajectory_;
  double spacing_;
  Slot slots_[2];
  int next_ = 0;
};

}  // namespace

std::unique_ptr<TrajectoryGridSampler> Trajectory::gridSampler(double spacing) const {
  require(std::isfinite(spacing) && spacing > 0.0, "trajectory: the grid spacing must be > 0");
  return std::make_unique<EvaluatingGridSampler>(*this, spacing);
}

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
