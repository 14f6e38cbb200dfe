#pragma once
// A joint-space desired trajectory: a pure function of time with position, velocity and acceleration
// (KDL trajectory.hpp Pos/Vel/Acc, style.md §3).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "armlab/util/types.hpp"

namespace armlab {

struct TrajectorySample {
  explicit TrajectorySample(int dof = 0) : position(Vector::Zero(dof)), velocity(Vector::Zero(dof)),
                                           acceleration(Vector::Zero(dof)) {}
  Vector position;      ///< q_d (rad or m), n
  Vector velocity;      ///< q̇_d, n
  Vector acceleration;  ///< q̈_d, n
};

/// Samples a trajectory on the uniform grid t_k = k·spacing for one caller that walks the grid forward, as a
/// fixed-step integrator does (RK4 visits t, t + h/2, t + h). Stateful: one per simulator, used from one thread.
class TrajectoryGridSampler {
 public:
  virtual ~TrajectoryGridSampler() = default;
  /// Fills `sample` (sized to dof) at t_k = k·spacing. Any k is allowed; a k a little ahead of the last one (the
  /// next, or the one after, as a sampled-mode simulator asks) is the fast case.
  virtual void sample(std::int64_t k, TrajectorySample& sample) = 0;
};

class Trajectory {
 public:
  virtual ~Trajectory() = default;
  virtual int dof() const = 0;
  /// Short description, e.g. "thesis (4.103)–(4.104)".
  virtual std::string description() const = 0;
  /// Fills `sample` (already sized to dof()) at time t (s). Must be thread-compatible: const, no shared state.
  virtual void evaluate(double t, TrajectorySample& sample) const = 0;
  virtual std::unique_ptr<Trajectory> clone() const = 0;
  /// A sampler on the grid k·spacing (spacing > 0). This trajectory must outlive it. The default evaluates at
  /// k·spacing and remembers the last two samples; sums of sines advance their phases by rotation instead.
  virtual std::unique_ptr<TrajectoryGridSampler> gridSampler(double spacing) const;
};

/// q_d = 0.3 + 0.1 sin t, 0.3 + 0.1 cos t  — eq. (4.57), §4.6.
std::unique_ptr<Trajectory> makeThesisTrajectory457();
/// eq. (4.103)–(4.104), §4.14 (the workbench's default).
std::unique_ptr<Trajectory> makeThesisTrajectory4103();
/// q_d = cos 2πt, sin 2πt — eq. (5.25)–(5.26), §5.5.
std::unique_ptr<Trajectory> makeThesisTrajectory525();
/// Constant set-point.
std::unique_ptr<Trajectory> makeSetpointTrajectory(const Vector& setpoint);
/// One sum of sinusoids per joint: q_i(t) = offset_i + Σ_k a_ik sin(ω_ik t + φ_ik); exact derivatives.
struct SineTerm { double amplitude = 0, frequency = 0, phase = 0; };
std::unique_ptr<Trajectory> makeSineSumTrajectory(const std::vector<double>& offsets,
                                                  const std::vector<std::vector<SineTerm>>& terms,
                                                  const std::string& description);
/// User-typed expressions of t per joint (muparser). Velocity and acceleration come from 5-point central
/// differences of the parsed expression (tested against analytic derivatives). Each instance owns its parser, so
/// evaluate() is not re-entrant: clone per thread (the simulator does).
/// Throws InputError naming the joint and the parser's message on a malformed expression.
std::unique_ptr<Trajectory> makeExpressionTrajectory(const std::vector<std::string>& expressions);

}  // namespace armlab
